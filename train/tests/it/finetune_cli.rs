//! `sneak-train finetune` without `--config` keeps the init run's own settings (data, loss),
//! takes its data folder and held-out rooms from the flags, and applies the fine-tuning lr
//! default (÷ 10); with `--config` the file's settings are the base.

use sneak_train::config::ExperimentConfig;
use sneak_train::fixture::{FixtureConfig, write_fixture};
use std::path::Path;
use std::process::Command;

fn sneak_train(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-train"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "sneak-train {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn config(run: &Path) -> ExperimentConfig {
    ExperimentConfig::load(&run.join("config.json")).unwrap()
}

#[test]
fn finetune_inherits_the_init_runs_settings_unless_given_a_config() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_fixture(
        &data,
        &FixtureConfig {
            per_bucket: 2,
            empty_per_robot: 2,
            ..Default::default()
        },
    )
    .unwrap();
    let recipe = tmp.path().join("recipe.toml");
    std::fs::write(
        &recipe,
        "[data]\nsubsample = 1\n[features]\nkind = \"logmag-ipd\"\n[model]\nkind = \"small\"\n\
         [loss]\nangle = \"vector\"\nreg_w = 1.0\n[optim]\nlr = 2e-3\nbatch_size = 4\n",
    )
    .unwrap();
    let (d, pre, ft, plain) = (
        data.to_str().unwrap(),
        tmp.path().join("pre"),
        tmp.path().join("ft"),
        tmp.path().join("ft-plain"),
    );
    let common = [
        "--epochs",
        "1",
        "--max-steps",
        "1",
        "--no-epoch-eval",
        "--quiet",
    ];
    let pre_s = pre.to_str().unwrap();
    let mut a = vec![
        "pretrain",
        "--config",
        recipe.to_str().unwrap(),
        "--data",
        d,
    ];
    a.extend(["--test-room", "room-c", "--out", pre_s]);
    a.extend(common);
    sneak_train(&a);

    let mut a = vec![
        "finetune",
        "--init",
        pre_s,
        "--data",
        d,
        "--test-room",
        "room-b",
    ];
    a.extend(["--out", ft.to_str().unwrap()]);
    a.extend(common);
    sneak_train(&a);
    let (p, f) = (config(&pre), config(&ft));
    assert_eq!(f.loss, p.loss, "the recipe's loss is kept");
    assert_eq!(f.data.subsample, 1);
    assert_eq!(f.data.test_rooms, vec!["room-b".to_string()]);
    assert!((f.optim.lr - 2e-4).abs() < 1e-12, "lr {}", f.optim.lr);
    assert_eq!(f.optim.batch_size, 4);

    // A config file replaces the init run's settings: an empty one gives the defaults.
    let empty = tmp.path().join("empty.toml");
    std::fs::write(&empty, "").unwrap();
    let mut a = vec![
        "finetune",
        "--init",
        pre_s,
        "--config",
        empty.to_str().unwrap(),
    ];
    a.extend([
        "--data",
        d,
        "--test-room",
        "room-b",
        "--batch",
        "4",
        "--out",
        plain.to_str().unwrap(),
    ]);
    a.extend(common);
    sneak_train(&a);
    assert_eq!(config(&plain).loss, ExperimentConfig::default().loss);
}
