//! Bad input to `sneak-gen generate` fails with an error that names the file or key, before
//! any dataset file exists.

use std::path::Path;
use std::process::Command;

fn sneak_gen(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-gen"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn write_wav(path: &Path, channels: u16, frames: usize) {
    let spec = hound::WavSpec {
        channels,
        sample_rate: 48_000,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for i in 0..frames * channels as usize {
        w.write_sample(((i * 7919) % 2000) as i16 - 1000).unwrap();
    }
    w.finalize().unwrap();
}

#[test]
fn unknown_config_keys_are_named() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("my.toml");
    std::fs::write(&cfg, "rooms = 2\n[noise]\npnr = 3\n").unwrap();
    let out = tmp.path().join("out");
    let (ok, err) = sneak_gen(&[
        "generate",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(!ok);
    assert!(err.contains("my.toml") && err.contains("pnr"), "{err}");
    assert!(!out.exists(), "nothing may be written for a bad config");
}

#[test]
fn noise_folder_problems_name_the_file_and_write_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let run = |dir: &Path| {
        sneak_gen(&[
            "generate",
            "--preset",
            "tiny",
            "--noise-dir",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "-q",
        ])
    };

    let missing = tmp.path().join("no-such-folder");
    let (ok, err) = run(&missing);
    assert!(!ok && err.contains("no-such-folder"), "{err}");

    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let (ok, err) = run(&empty);
    assert!(!ok && err.contains("no .wav files"), "{err}");

    let stereo = tmp.path().join("stereo");
    std::fs::create_dir(&stereo).unwrap();
    write_wav(&stereo.join("hall.wav"), 2, 48_000);
    let (ok, err) = run(&stereo);
    assert!(
        !ok && err.contains("hall.wav") && err.contains("2 channels"),
        "{err}"
    );

    let corrupt = tmp.path().join("corrupt");
    std::fs::create_dir(&corrupt).unwrap();
    std::fs::write(corrupt.join("broken.wav"), b"RIFF\x10\x00\x00\x00WAVEjunk").unwrap();
    let (ok, err) = run(&corrupt);
    assert!(!ok && err.contains("broken.wav"), "{err}");
    assert!(!out.exists(), "nothing may be written for bad noise input");
}

#[test]
fn an_unwritable_output_folder_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a-file");
    std::fs::write(&file, b"not a folder").unwrap();
    let out = file.join("dataset");
    let (ok, err) = sneak_gen(&[
        "generate",
        "--preset",
        "tiny",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(!ok);
    assert!(err.contains("a-file"), "{err}");
}

#[test]
fn a_non_empty_foreign_folder_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("thesis.tex"), b"precious").unwrap();
    let (ok, err) = sneak_gen(&[
        "generate",
        "--preset",
        "tiny",
        "--out",
        tmp.path().to_str().unwrap(),
        "-q",
    ]);
    assert!(!ok && err.contains("not empty"), "{err}");
    assert_eq!(
        std::fs::read(tmp.path().join("thesis.tex")).unwrap(),
        b"precious"
    );
}

/// All files under `dir`, relative, sorted.
fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    out.sort();
    out
}

fn manifest_hash(out: &Path) -> String {
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    m["dataset_sha256"].as_str().unwrap().to_owned()
}

/// A disk that fills up part-way, simulated portably with a file-size limit (RLIMIT_FSIZE,
/// with SIGXFSZ ignored so that writes fail with EFBIG as they fail with ENOSPC on a full
/// disk): 1-s clips (0.7 MB) fit, the 23-s background recordings (4 MB) do not. The run
/// must fail naming the file, leave no partial file and no manifest, and `--resume` with
/// space again must finish the same dataset as an undisturbed run.
#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_part_way_names_the_file_and_resume_finishes_the_same_dataset() {
    let tmp = tempfile::tempdir().unwrap();
    let clean = tmp.path().join("clean");
    let out = tmp.path().join("out");
    let args = |o: &Path| -> Vec<String> {
        [
            "generate",
            "--preset",
            "tiny",
            "--rooms",
            "1",
            "--threads",
            "1",
            "--out",
            o.to_str().unwrap(),
            "-q",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let (ok, err) = sneak_gen(&args(&clean).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "{err}");
    // `ulimit -f 2000` is 1 MB (512-byte blocks, dash) or 2 MB (1 KiB blocks, bash).
    let limited = Command::new("/bin/sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 2000 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_sneak-gen"))
        .args(args(&out))
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&limited.stderr);
    assert!(!limited.status.success(), "the limited run must fail");
    assert!(
        err.contains(out.to_str().unwrap()) && err.contains(".wav"),
        "{err}"
    );
    let left = files_under(&out);
    assert!(
        left.iter().all(|f| !f.contains("partial")),
        "partial files left: {left:?}"
    );
    assert!(
        !out.join("manifest.json").exists(),
        "a failed run must not look finished"
    );
    assert!(
        left.iter().any(|f| f.ends_with("audio.wav")),
        "clips written before the disk filled: {left:?}"
    );
    let mut resume = args(&out);
    resume.push("--resume".into());
    let (ok, err) = sneak_gen(&resume.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "{err}");
    assert_eq!(manifest_hash(&out), manifest_hash(&clean));
    assert_eq!(files_under(&out), files_under(&clean));
}
