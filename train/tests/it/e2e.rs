//! End to end: the `small` model trained for a bounded number of steps on a tiny dataset beats
//! the 90° of chance on a held-out room by a wide margin; resume continues a run.
//!
//! By default the dataset is the generated fixture. Point it at another dataset in the same
//! layout with `SNEAK_TRAIN_E2E_DATA=DIR SNEAK_TRAIN_E2E_TEST_ROOM=ROOM` (optional
//! `SNEAK_TRAIN_E2E_EPOCHS`, `SNEAK_TRAIN_E2E_MAX_MAE`).

use sneak_train::config::ExperimentConfig;
use sneak_train::features::FeatureKind;
use sneak_train::fixture::{FixtureConfig, write_fixture};
use sneak_train::model::ModelKind;
use sneak_train::training::{self, TrainOptions};
use std::path::PathBuf;

fn env<T: std::str::FromStr>(k: &str, d: T) -> T {
    std::env::var(k)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(d)
}

#[test]
fn small_model_learns_direction_on_held_out_room() {
    let tmp = tempfile::tempdir().unwrap();
    let (data, room) = match std::env::var("SNEAK_TRAIN_E2E_DATA") {
        Ok(d) => (
            PathBuf::from(d),
            std::env::var("SNEAK_TRAIN_E2E_TEST_ROOM").expect("set SNEAK_TRAIN_E2E_TEST_ROOM too"),
        ),
        Err(_) => {
            let d = tmp.path().join("data");
            write_fixture(
                &d,
                &FixtureConfig {
                    per_bucket: 8,
                    empty_per_robot: 4,
                    ..Default::default()
                },
            )
            .unwrap();
            (d, "room-c".to_string())
        }
    };
    let mut cfg = ExperimentConfig::default();
    cfg.data.data_dir = data;
    cfg.data.test_rooms = vec![room];
    cfg.data.subsample = 1;
    cfg.features.kind = FeatureKind::LogmagIpd;
    cfg.model.kind = ModelKind::Small;
    cfg.optim.batch_size = 16;
    cfg.optim.lr = 1e-3;
    cfg.optim.grad_clip = Some(1.0);
    cfg.optim.epochs = env("SNEAK_TRAIN_E2E_EPOCHS", 20);
    cfg.optim.eval_every_epoch = false;
    cfg.out = tmp.path().join("run");
    let opts = TrainOptions {
        quiet: false,
        ..Default::default()
    };
    // Train half, "kill", resume for the rest.
    let full = cfg.optim.epochs;
    cfg.optim.epochs = full / 2;
    let first = training::train(&cfg, &opts).unwrap();
    assert_eq!(first.epochs, full / 2);
    cfg.optim.epochs = full;
    let s = training::train(
        &cfg,
        &TrainOptions {
            resume: true,
            ..opts.clone()
        },
    )
    .unwrap();
    assert_eq!(s.epochs, full);
    assert_eq!(s.steps, 2 * first.steps);
    let r = s.test.expect("test report");
    let mae = r.overall.mae_deg.unwrap();
    eprintln!("{}", r.to_markdown());
    let max: f64 = env("SNEAK_TRAIN_E2E_MAX_MAE", 60.0);
    assert!(mae < max, "held-out MAE {mae:.1}° not below {max}°");
    assert!(cfg.out.join("curves.png").is_file() && cfg.out.join("metrics.csv").is_file());
    // The saved run evaluates to the same figure.
    let e = sneak_train::eval::evaluate(&cfg.out, &cfg.data, 16, false).unwrap();
    assert!((e.overall.mae_deg.unwrap() - mae).abs() < 1e-6);
    // Sliding-window prediction over a 2-s recording: 1 + (2 − 1)/0.25 = 5 windows.
    let rows = sneak_train::data::read_csv(&cfg.data.data_dir, 1.7).unwrap();
    let a = sneak_train::data::read_clip(&cfg.data.data_dir, &rows[0].path).unwrap();
    let b = sneak_train::data::read_clip(&cfg.data.data_dir, &rows[1].path).unwrap();
    let two = sneak_train::audio::Audio {
        channels: a
            .channels
            .iter()
            .zip(&b.channels)
            .map(|(x, y)| [x.as_slice(), y.as_slice()].concat())
            .collect(),
        sample_rate: 44100,
    };
    let wav = tmp.path().join("two.wav");
    sneak_train::audio::write_wav(&wav, &two).unwrap();
    let p = sneak_train::predict::predict_file(&cfg.out, &wav, &Default::default()).unwrap();
    assert_eq!(p.windows.len(), 5);
    assert!(
        p.windows
            .iter()
            .all(|w| (0.0..360.0).contains(&w.theta_deg) && (0.0..=1.0).contains(&w.presence_prob))
    );

    // A corrupt checkpoint is a named error, never a silent restart from scratch.
    let ckpt = cfg.out.join("checkpoint");
    let state = std::fs::read(ckpt.join("state.json")).unwrap();
    std::fs::write(ckpt.join("state.json"), &state[..state.len() / 2]).unwrap();
    cfg.optim.epochs = full + 1;
    let resume = TrainOptions {
        resume: true,
        ..opts
    };
    let e = training::train(&cfg, &resume).unwrap_err().to_string();
    assert!(e.contains("state.json") && e.contains("start over"), "{e}");
    std::fs::write(ckpt.join("state.json"), &state).unwrap();
    let weights = std::fs::read(ckpt.join("model.bpk")).unwrap();
    std::fs::write(ckpt.join("model.bpk"), &weights[..weights.len() / 3]).unwrap();
    let e = training::train(&cfg, &resume).unwrap_err().to_string();
    assert!(e.contains("model.bpk"), "{e}");
    let model = cfg.out.join("model.bpk");
    std::fs::write(&model, b"not a record").unwrap();
    let e = sneak_train::eval::evaluate(&cfg.out, &cfg.data, 16, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("model.bpk"), "{e}");
}

/// A run with a calibration room keeps it out of training, sets its near/far threshold there
/// (reported in the summary and `summary.json`), and its saved network is evaluated on that
/// room like any other.
#[test]
fn a_calibration_room_sets_the_saved_near_far_threshold() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    write_fixture(&data, &FixtureConfig::default()).unwrap();
    let mut cfg = ExperimentConfig::default();
    cfg.data.data_dir = data.clone();
    cfg.data.test_rooms = vec!["room-b".into()];
    cfg.data.calibration_rooms = vec!["room-c".into()];
    cfg.features.kind = FeatureKind::LogmagIpd;
    cfg.model.kind = ModelKind::Small;
    cfg.optim.batch_size = 8;
    cfg.optim.epochs = 1;
    cfg.optim.eval_every_epoch = false;
    cfg.out = tmp.path().join("run");
    let quiet = TrainOptions {
        quiet: true,
        ..Default::default()
    };
    let s = training::train(&cfg, &quiet).unwrap();
    let t = s.far_threshold_logit.expect("a threshold from room-c");
    assert!(t.is_finite(), "{t}");
    let written = std::fs::read_to_string(cfg.out.join("summary.json")).unwrap();
    assert!(written.contains("far_threshold_logit"), "{written}");
    let d = sneak_train::config::DataConfig {
        data_dir: data,
        test_rooms: vec!["room-c".into()],
        ..Default::default()
    };
    let r = sneak_train::eval::evaluate(&cfg.out, &d, 8, false).unwrap();
    assert!(r.overall.near_far_acc.is_some());
}
