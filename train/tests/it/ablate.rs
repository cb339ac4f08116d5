//! End-to-end `sneak-train ablate` on a tiny budget: two layouts (a preset and a custom layout
//! file), paired datasets, one short training run each, baselines, and the three outputs.

use std::path::Path;
use std::process::Command;

#[test]
fn ablate_two_layouts_writes_table_json_and_chart() {
    let tmp = tempfile::tempdir().unwrap();
    // A custom layout file beside a preset: the front pair, as a user's own TOML.
    let custom = tmp.path().join("my-front2.toml");
    let preset = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/layouts/front2.toml");
    std::fs::copy(&preset, &custom).unwrap();
    let out = tmp.path().join("ab");
    let t0 = std::time::Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_sneak-train"))
        .args(["ablate", "--layouts"])
        .arg(format!("stretch4,{}", custom.display()))
        .args([
            "--factors",
            "aug",
            "--budget",
            "rooms=2,minutes=0.15,epochs=1,steps=2,batch=4",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "ablate failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    eprintln!("ablate took {:.1} s", t0.elapsed().as_secs_f64());

    // JSON: the rows asked for, in order, with the model's report and the baselines.
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ablation.json")).unwrap()).unwrap();
    let rows = j["rows"].as_array().unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["variant"]["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["stretch4", "my-front2", "stretch4-no-aug"]);
    let mics: Vec<u64> = rows.iter().map(|r| r["mics"].as_u64().unwrap()).collect();
    assert_eq!(mics, [4, 2, 4]);
    assert_eq!(rows[2]["variant"]["empty_aug"], false);
    assert_eq!(j["test_rooms"][0], "synth-01");
    for r in rows {
        assert!(
            r["model"]["overall"]["mae_deg"]
                .as_f64()
                .is_some_and(|v| (0.0..=180.0).contains(&v)),
            "{r}"
        );
        assert!(r["model"]["overall"]["presence_acc"].as_f64().is_some());
        assert!(r["test_clips"].as_u64().unwrap() > 0 && r["train_clips"].as_u64().unwrap() > 0);
        let b: Vec<&str> = r["baselines"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["name"].as_str().unwrap())
            .collect();
        assert_eq!(
            b,
            [
                "Uniform 360°",
                "Constant front (oracle pair)",
                "GCC-PHAT (oracle pair)",
                "SRP-PHAT (all mics)"
            ]
        );
        for bl in r["baselines"].as_array().unwrap() {
            assert!(bl["overall"]["mae_deg"].as_f64().is_some(), "{bl}");
        }
    }
    // Paired datasets: the custom-layout dataset has the reference's clips and draws.
    assert!(rows[0]["pairing"].is_null());
    assert_eq!(
        rows[1]["pairing"]["differing_columns"]
            .as_array()
            .unwrap()
            .len(),
        0,
        "{}",
        rows[1]["pairing"]
    );
    assert!(rows[1]["pairing"]["clips"].as_u64().unwrap() > 0);

    // Markdown: one summary line per row, the baseline columns, and per-row tables.
    let md = std::fs::read_to_string(out.join("ablation.md")).unwrap();
    for n in &names {
        assert!(md.contains(&format!("| {n} |")), "{md}");
    }
    assert!(
        md.contains("GCC-PHAT") && md.contains("SRP-PHAT") && md.contains("### my-front2"),
        "{md}"
    );
    assert!(stdout.contains("ablation.png"));

    // Chart: a real PNG of the expected size.
    let png = std::fs::read(out.join("ablation.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let (w, h) = (
        u32::from_be_bytes(png[16..20].try_into().unwrap()),
        u32::from_be_bytes(png[20..24].try_into().unwrap()),
    );
    assert_eq!((w, h), (700, 480));

    // Rerunning reuses the datasets and the finished runs.
    let meta = std::fs::metadata(out.join("data/stretch4/manifest.json"))
        .unwrap()
        .modified()
        .unwrap();
    let o2 = Command::new(env!("CARGO_BIN_EXE_sneak-train"))
        .args(["ablate", "--layouts"])
        .arg(format!("stretch4,{}", custom.display()))
        .args([
            "--factors",
            "aug",
            "--budget",
            "rooms=2,minutes=0.15,epochs=1,steps=2,batch=4",
            "--quiet",
            "--no-baselines",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        o2.status.success(),
        "{}",
        String::from_utf8_lossy(&o2.stderr)
    );
    assert_eq!(
        std::fs::metadata(out.join("data/stretch4/manifest.json"))
            .unwrap()
            .modified()
            .unwrap(),
        meta
    );
    let j2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("ablation.json")).unwrap()).unwrap();
    assert_eq!(j2["rows"][0]["train_s"], 0.0);
    let mae = |v: &serde_json::Value| {
        v["rows"][0]["model"]["overall"]["mae_deg"]
            .as_f64()
            .unwrap()
    };
    assert!(
        (mae(&j2) - mae(&j)).abs() < 1e-3,
        "{} vs {}",
        mae(&j2),
        mae(&j)
    );
}
