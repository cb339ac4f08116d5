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
