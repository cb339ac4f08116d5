//! `sneak-gen rir` on the anchor case file: prints its cost estimate, refuses a source on a
//! mic (naming both) and a case over its work budget, and writes nothing when it refuses.

use std::path::{Path, PathBuf};
use std::process::Command;

fn anchor() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/examples/anchor.toml");
    std::fs::read_to_string(p).expect("sim/examples/anchor.toml")
}

fn run_rir(case: &str) -> (bool, String, String, PathBuf, tempfile::TempDir) {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = tmp.path().join("case.toml");
    std::fs::write(&cfg, case).unwrap();
    let wav = tmp.path().join("rir.wav");
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-gen"))
        .args([
            "rir",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            wav.to_str().unwrap(),
        ])
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        wav,
        tmp,
    )
}

#[test]
fn the_anchor_case_prints_its_estimate_and_writes_the_wav() {
    let case = anchor().replace("length_s = 0.5", "length_s = 0.1");
    let (ok, stdout, stderr, wav, _tmp) = run_rir(&case);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("estimate:") && stdout.contains("work units"),
        "{stdout}"
    );
    assert!(wav.exists());
}

#[test]
fn a_source_on_a_mic_is_refused_naming_the_source_and_the_mic() {
    let case = anchor().replace("position = [1.5, 4.0, 1.2]", "position = [3.1, 2.6, 1.0]");
    assert_ne!(case, anchor());
    let (ok, _, stderr, wav, _tmp) = run_rir(&case);
    assert!(!ok);
    assert!(
        stderr.contains("case.toml")
            && stderr.contains("source.position_m")
            && stderr.contains("mics[0].position_m"),
        "{stderr}"
    );
    assert!(!wav.exists() && !wav.with_extension("wav.tmp").exists());
}

#[test]
fn a_case_over_its_work_budget_is_refused_before_any_work() {
    let case = format!("work_budget = 1e6\n{}", anchor());
    let (ok, _, stderr, wav, _tmp) = run_rir(&case);
    assert!(!ok);
    assert!(
        stderr.contains("estimated work") && stderr.contains("1000000"),
        "{stderr}"
    );
    assert!(!wav.exists());
}
