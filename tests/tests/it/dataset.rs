//! A generated dataset is in the Robot Kidnapper layout, its labels follow from its geometry,
//! and it is the same bytes at 1 and 2 threads, sharded and merged, or killed and resumed.

use sneak_gen::generate::{GenerateOptions, generate, merge};
use sneak_tests::{assert_same_tree, opts, tiny_config};
use std::path::{Path, PathBuf};

fn gen_with_threads(cfg: &sneak_gen::config::GenConfig, out: &Path, threads: usize) {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| generate(cfg, &opts(out)))
        .unwrap();
}

#[test]
fn layout_labels_and_bit_identical_reruns() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tiny_config(11);
    let one = tmp.path().join("one");
    let two = tmp.path().join("two");
    gen_with_threads(&cfg, &one, 1);
    gen_with_threads(&cfg, &two, 2);
    assert_same_tree(&one, &two);

    // data.csv: exactly the original columns.
    let mut rdr = csv::Reader::from_path(one.join("data.csv")).unwrap();
    let headers: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        headers,
        [
            "path",
            "person",
            "centerpoint_x",
            "depth",
            "emptycond",
            "classes"
        ]
    );
    let rows: Vec<csv::StringRecord> = rdr.records().map(Result::unwrap).collect();
    assert!(rows.len() > 50, "only {} clips", rows.len());
    let mut people = 0;
    for row in &rows {
        let path = &row[0];
        let fields: Vec<&str> = path.split('_').collect();
        let person: u8 = row[1].parse().unwrap();
        assert_eq!(fields.len(), if person == 1 { 7 } else { 6 }, "{path}");
        assert!(!fields[1].contains('_'));
        people += person as usize;
        // Every clip: 4 channels, 44.1 kHz, 44100 float32 frames.
        let r = hound::WavReader::open(one.join(path).join("audio.wav")).unwrap();
        let spec = r.spec();
        assert_eq!(
            (spec.channels, spec.sample_rate, spec.bits_per_sample),
            (4, 44_100, 32),
            "{path}"
        );
        assert_eq!(spec.sample_format, hound::SampleFormat::Float);
        assert_eq!(r.duration(), 44_100, "{path}");
        // Background profile exists for every row.
        assert!(
            one.join("empty").join(format!("{}.wav", &row[4])).is_file(),
            "{}",
            &row[4]
        );
    }
    assert!(people > 0 && people < rows.len());

    // Labels re-derived from the stored poses (meta/clips.csv) match centerpoint_x and depth.
    let mut meta = csv::Reader::from_path(one.join("meta").join("clips.csv")).unwrap();
    let h = meta.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (cp, px, py, rx, ry, ryaw) = (
        col("path"),
        col("person_x_m"),
        col("person_y_m"),
        col("robot_x_m"),
        col("robot_y_m"),
        col("robot_yaw_rad"),
    );
    let by_path: std::collections::HashMap<String, csv::StringRecord> =
        rows.iter().map(|r| (r[0].to_string(), r.clone())).collect();
    let mut checked = 0;
    for m in meta.records().map(Result::unwrap) {
        let row = &by_path[&m[cp]];
        if &row[1] != "1" {
            assert_eq!((&row[2], &row[3]), ("-1", "-1"));
            continue;
        }
        let f = |i: usize| m[i].parse::<f64>().unwrap();
        let (dx, dy) = (f(px) - f(rx), f(py) - f(ry));
        let theta = (dy.atan2(dx) - f(ryaw)).rem_euclid(std::f64::consts::TAU);
        let x = 1440.0 * theta / std::f64::consts::TAU;
        let got_x: f64 = row[2].parse().unwrap();
        let wrap = (got_x - x).abs().min(1440.0 - (got_x - x).abs());
        assert!(wrap < 1e-6, "{}: centerpoint_x {got_x} vs {x}", &m[cp]);
        assert!((0.0..1440.0).contains(&got_x));
        let depth: f64 = row[3].parse().unwrap();
        assert!((depth - dx.hypot(dy)).abs() < 1e-9, "{}: depth", &m[cp]);
        checked += 1;
    }
    assert_eq!(checked, people);

    // The empty dataset folder: empty_aug.csv lists >= 22 s recordings that exist.
    let mut aug = csv::Reader::from_path(one.join("empty").join("empty_aug.csv")).unwrap();
    assert_eq!(
        aug.headers().unwrap().iter().collect::<Vec<_>>(),
        ["path", "length"]
    );
    for r in aug.records().map(Result::unwrap) {
        assert!(r[1].parse::<f64>().unwrap() >= 22.0);
        assert!(one.join("empty").join(&r[0]).is_file());
    }
}

/// Room events and real capsules (off by default) keep the contract: the same bytes at 1 and
/// 2 threads, and not the bytes of the same seed without them.
#[test]
fn room_events_and_real_capsules_are_bit_identical_across_thread_counts() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = tiny_config(14);
    let mut cfg = plain.clone();
    cfg.noise.events.rate_per_min = sneak_gen::range::Span::new(10.0, 10.0);
    cfg.scene.capsules.enabled = true;
    let (one, two, off) = (
        tmp.path().join("one"),
        tmp.path().join("two"),
        tmp.path().join("off"),
    );
    gen_with_threads(&cfg, &one, 1);
    gen_with_threads(&cfg, &two, 2);
    assert_same_tree(&one, &two);
    gen_with_threads(&plain, &off, 2);
    let sha = |d: &Path| {
        let m = std::fs::read_to_string(d.join("manifest.json")).unwrap();
        m.lines()
            .find(|l| l.contains("\"dataset_sha256\""))
            .unwrap()
            .to_string()
    };
    assert_ne!(sha(&one), sha(&off), "the factors change the audio");
}

#[test]
fn two_shards_merged_equal_one_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tiny_config(12);
    let whole = tmp.path().join("whole");
    generate(&cfg, &opts(&whole)).unwrap();
    let shards: Vec<PathBuf> = (0..2).map(|i| tmp.path().join(format!("s{i}"))).collect();
    for (i, dir) in shards.iter().enumerate() {
        let o = GenerateOptions {
            shard: i,
            num_shards: 2,
            ..opts(dir)
        };
        let s = generate(&cfg, &o).unwrap();
        assert!(
            s.manifest.is_none(),
            "a shard alone is not a finished dataset"
        );
        assert!(!dir.join("data.csv").exists());
    }
    let merged = tmp.path().join("merged");
    merge(&merged, &shards).unwrap();
    assert_same_tree(&whole, &merged);
}

#[test]
fn a_killed_run_resumed_equals_an_uninterrupted_one() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tiny_config(13);
    let whole = tmp.path().join("whole");
    generate(&cfg, &opts(&whole)).unwrap();

    // The state a kill leaves: some recordings complete, one half-written (clips but no
    // marker, a stray temporary file), no tables and no manifest yet.
    let killed = tmp.path().join("killed");
    generate(&cfg, &opts(&killed)).unwrap();
    std::fs::remove_file(killed.join("manifest.json")).unwrap();
    std::fs::remove_file(killed.join("data.csv")).unwrap();
    let mut markers: Vec<_> = std::fs::read_dir(killed.join("meta/recordings"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    markers.sort();
    for m in &markers[markers.len() / 2..] {
        std::fs::remove_file(m).unwrap();
    }
    let some_clip = std::fs::read_dir(&killed)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .find(|p| p.join("audio.wav").is_file())
        .unwrap();
    std::fs::write(some_clip.join(".audio.wav.partial"), b"half a file").unwrap();

    // Without --resume the folder is refused, and nothing is touched.
    let err = generate(&cfg, &opts(&killed)).unwrap_err().to_string();
    assert!(err.contains("--resume"), "{err}");
    assert!(!killed.join("manifest.json").exists());
    let o = GenerateOptions {
        resume: true,
        ..opts(&killed)
    };
    let s = generate(&cfg, &o).unwrap();
    assert!(s.skipped > 0 && s.rendered > 0);
    assert_same_tree(&whole, &killed);
}

/// The README's main command (`sneak-gen generate --out DIR`, the embedded defaults) writes the
/// dataset whose `dataset_sha256` the README gives: the bytes do not depend on the machine, the
/// build or the folder, and an intended change of them updates the README with it.
#[test]
fn the_default_dataset_is_the_one_the_readme_names() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"))
            .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let cfg = sneak_gen::config::GenConfig::default();
    let summary = generate(&cfg, &opts(&tmp.path().join("synth"))).unwrap();
    let hash = summary
        .manifest
        .expect("an unsharded run's manifest")
        .dataset_sha256;
    assert!(
        readme.contains(&format!("`{hash}`")),
        "README.md does not name the default dataset's dataset_sha256 {hash}"
    );
}
