//! `sneak-train finetune` without `--config` keeps the init run's own settings (data, loss),
//! takes its data folder and held-out rooms from the flags, and applies the fine-tuning
//! defaults (the init's lr × 0.5 and its epochs, at most 20); with `--config` the file's settings are the
//! base. On a target without `meta/layout.json` (as a recorded dataset) it takes the init run's
//! rig, and at its defaults the fine-tuned model beats its init on the target's held-out room.
//! `interpolate` between the init and the fine-tuned run gives each of them at its ends.

use sneak_train::config::ExperimentConfig;
use sneak_train::fixture::{FixtureConfig, write_fixture};
use std::path::Path;

use crate::sneak_train;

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
    assert!((f.optim.lr - 1e-3).abs() < 1e-12, "lr {}", f.optim.lr);
    assert_eq!(
        f.optim.epochs,
        p.optim.epochs.min(sneak_train::finetune::MAX_EPOCHS),
        "the init run's epochs"
    );
    assert_eq!(f.optim.batch_size, 4);

    // `interpolate` at its ends is each run (same report on the same clips), and refuses an
    // alpha outside [0, 1] naming it.
    let report = |run: &Path, name: &str| {
        let json = tmp.path().join(name);
        let csv = tmp.path().join(format!("{name}.csv"));
        sneak_train(&[
            "eval",
            "--run",
            run.to_str().unwrap(),
            "--data",
            d,
            "--test-room",
            "room-b",
            "--json",
            json.to_str().unwrap(),
            "--predictions",
            csv.to_str().unwrap(),
        ]);
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("name");
        // One predictions row per evaluated clip, each of the held-out room.
        let rows = std::fs::read_to_string(csv).unwrap();
        let rows: Vec<&str> = rows.lines().skip(1).collect();
        assert_eq!(rows.len() as u64, v["overall"]["n"].as_u64().unwrap());
        assert!(rows.iter().all(|r| r.contains("_room-b_")), "{rows:?}");
        v
    };
    for (alpha, end) in [("0", &pre), ("1", &ft)] {
        let mix = tmp.path().join(format!("mix-{alpha}"));
        sneak_train(&[
            "interpolate",
            "--from",
            pre_s,
            "--to",
            ft.to_str().unwrap(),
            "--alpha",
            alpha,
            "--out",
            mix.to_str().unwrap(),
        ]);
        assert_eq!(
            report(&mix, &format!("mix-{alpha}.json")),
            report(end, &format!("end-{alpha}.json")),
            "alpha {alpha}"
        );
    }
    let bad = tmp.path().join("mix-bad");
    let (code, err) = crate::sneak_train_status(&[
        "interpolate",
        "--from",
        pre_s,
        "--to",
        pre_s,
        "--alpha",
        "1.5",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("alpha 1.5"), "{err}");
    assert!(!bad.join("model.bpk").exists());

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

#[test]
fn finetuning_a_target_without_a_layout_beats_its_init() {
    let tmp = tempfile::tempdir().unwrap();
    let (source, target) = (tmp.path().join("source"), tmp.path().join("target"));
    let fixture = |rooms: &[&str], seed| FixtureConfig {
        rooms: rooms.iter().map(|r| r.to_string()).collect(),
        per_bucket: 6,
        empty_per_robot: 4,
        seed,
        ..Default::default()
    };
    write_fixture(&source, &fixture(&["room-a", "room-b", "room-c"], 7)).unwrap();
    write_fixture(&target, &fixture(&["tgt-a", "tgt-b", "tgt-c"], 11)).unwrap();
    // A recorded dataset has no layout file: the rig comes from the init run.
    std::fs::remove_file(target.join("meta").join("layout.json")).unwrap();
    let recipe = tmp.path().join("recipe.toml");
    std::fs::write(
        &recipe,
        "[data]\nsubsample = 1\nempty_aug = false\nsymmetry_aug = true\n\
         [features]\nkind = \"gcc-phat\"\n[model]\nkind = \"compact\"\ncompact_width = 32\n\
         [loss]\nangle = \"vector\"\nreg_w = 1.0\n\
         [optim]\nlr = 1e-3\nbatch_size = 8\nepochs = 3\nlr_schedule = \"cosine\"\n",
    )
    .unwrap();
    let (pre, ft) = (tmp.path().join("pre"), tmp.path().join("ft"));
    let q = ["--no-epoch-eval", "--quiet", "--seed", "1"];
    let mut a = vec!["pretrain", "--config", recipe.to_str().unwrap()];
    a.extend(["--data", source.to_str().unwrap(), "--test-room", "room-c"]);
    a.extend(["--out", pre.to_str().unwrap()]);
    a.extend(q);
    sneak_train(&a);
    // Fine-tuning at its defaults (no lr, epochs or rehearsal flags).
    let mut a = vec!["finetune", "--init", pre.to_str().unwrap()];
    a.extend(["--data", target.to_str().unwrap(), "--test-room", "tgt-c"]);
    a.extend(["--out", ft.to_str().unwrap()]);
    a.extend(q);
    sneak_train(&a);
    let layout = |run: &Path| std::fs::read_to_string(run.join("layout.json")).unwrap();
    assert_eq!(
        layout(&ft),
        layout(&pre),
        "the fine-tuned run keeps the init's rig"
    );
    let c = config(&ft);
    assert_eq!(c.finetune.rehearsal, 0.5);
    assert!(c.finetune.keep_better);
    let on_target = |run: &Path| {
        let d = sneak_train::config::DataConfig {
            data_dir: target.clone(),
            test_rooms: vec!["tgt-c".into()],
            ..Default::default()
        };
        let r = sneak_train::eval::evaluate(run, &d, 16, false).unwrap();
        r.overall.mae_deg.unwrap()
    };
    let (init_mae, ft_mae) = (on_target(&pre), on_target(&ft));
    assert!(
        ft_mae < init_mae,
        "fine-tuned {ft_mae:.1} deg vs its init {init_mae:.1} deg on the target's held-out room"
    );
}
