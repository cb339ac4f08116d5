//! `compare` on made-up run folders and the fixture dataset.

use super::*;
use crate::config::ExperimentConfig;
use crate::plot;
use crate::plot::EpochRow;

/// A run folder with an eval report (MAE `base`…), a 3-epoch metrics.csv and a config.
fn run(dir: &Path, base: f64, room: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let mut r = crate::plot::testing::report("x", base);
    r.test_rooms = vec![room.into()];
    std::fs::write(dir.join("eval.json"), serde_json::to_string(&r).unwrap()).unwrap();
    let rows: Vec<EpochRow> = (1..=3)
        .map(|e| EpochRow {
            epoch: e,
            step: e,
            train_loss: 1.0,
            train_angle_px: 1.0,
            train_far: 1.0,
            train_presence: 1.0,
            test_loss: 1.0,
            test_mae_deg: [80.0, base, base + 10.0][e - 1],
            test_presence_acc: 1.0,
            seconds: 1.0,
            data_wait_s: 0.0,
            samples_per_s: 1.0,
        })
        .collect();
    plot::write_csv(&dir.join("metrics.csv"), &rows).unwrap();
    let mut c = ExperimentConfig::default();
    c.data.subsample = 1;
    c.save_json(&dir.join("config.json")).unwrap();
    dir.into()
}

#[test]
fn runs_and_baselines_side_by_side_in_png_and_table() {
    let t = tempfile::tempdir().unwrap();
    let data = t.path().join("data");
    let fx = crate::fixture::FixtureConfig {
        per_bucket: 2,
        empty_per_robot: 2,
        ..Default::default()
    };
    crate::fixture::write_fixture(&data, &fx).unwrap();
    let runs = vec![
        run(&t.path().join("a/run"), 30.0, "room-c"),
        run(&t.path().join("b/run"), 40.0, "room-c"),
    ];
    let c = compare(&CompareOptions {
        runs: runs.clone(),
        baselines: Some(data),
        ..Default::default()
    })
    .unwrap();
    let names: Vec<&str> = c.series.iter().map(|s| s.name.as_str()).collect();
    let a = runs[0].display().to_string();
    assert_eq!(names[0], a, "clashing folder names show the path");
    assert_eq!(
        names[2..],
        [
            "Constant front (oracle pair)",
            "GCC-PHAT (oracle pair)",
            "SRP-PHAT (all mics)"
        ]
    );
    assert!(
        c.series[2..]
            .iter()
            .all(|s| s.report.test_rooms == ["room-c"] && s.report.overall.mae_deg.is_some())
    );
    // The runs' made-up reports hold 80 clips, the fixture's room-c fewer: said, not hidden.
    assert!(
        c.notes.iter().any(|n| n.contains("clip counts differ")),
        "{:?}",
        c.notes
    );
    let md = c.to_markdown();
    // The baselines score all six buckets; a run's missing ones are dashes, not zeros.
    assert!(md.contains("| sneaky static | sneaky dynamic | normal static | normal dynamic | loud static | loud dynamic | overall | clips (with a person) | best epoch (MAE °) |"), "{md}");
    assert!(
        md.contains(&format!(
            "| {a} | run | room-c | 35.0 | – | 40.0 | – | – | 30.0 | 37.0 | 80 (20) | 2 (30.0) |"
        )),
        "{md}"
    );
    let png = t.path().join("cmp.png");
    let md_path = c.write(&png).unwrap();
    assert_eq!(std::fs::read_to_string(md_path).unwrap(), md);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let err = c.write(&t.path().join("cmp.svg")).unwrap_err().to_string();
    assert!(err.contains("cmp.svg") && err.contains(".png"), "{err}");
}

#[test]
fn missing_reports_and_mixed_rooms_are_explained() {
    let t = tempfile::tempdir().unwrap();
    let bare = t.path().join("bare");
    std::fs::create_dir_all(&bare).unwrap();
    let err = compare(&CompareOptions {
        runs: vec![bare.clone()],
        ..Default::default()
    })
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("eval.json is missing") && err.contains("--test-room"),
        "{err}"
    );
    let runs = vec![
        run(&t.path().join("x"), 30.0, "room-a"),
        run(&t.path().join("y"), 40.0, "room-b"),
    ];
    let c = compare(&CompareOptions {
        runs: runs.clone(),
        ..Default::default()
    })
    .unwrap();
    assert!(c.notes[0].contains("x: room-a; y: room-b"), "{:?}", c.notes);
    assert_eq!(
        c.title(),
        "2 runs (held-out rooms or clips differ: see the table)"
    );
    let err = compare(&CompareOptions {
        runs,
        baselines: Some(t.path().join("data")),
        ..Default::default()
    })
    .unwrap_err()
    .to_string();
    assert!(err.contains("--test-room"), "{err}");
}
