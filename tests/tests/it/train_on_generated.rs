//! End to end on generated data: the trainer reads a dataset written by `sneak-gen`,
//! fits it (training loss and angle error fall), and evaluates the held-out room in every
//! bucket.
//!
//! What this test does **not** claim: that 6 epochs on 2 training rooms localise footsteps in an
//! unseen room better than chance. Measured on this data (2026-12-12), held-out MAE at this
//! budget ranged from 42° to 120° with the data seed, the training seed and the room count
//! (3 rooms × 1.5 min: 42°, 107° old data, 82°, 120° new; 6 rooms × 0.75 min: 108°, 116°;
//! 18 epochs swung 65–131° between epochs): the models fit their training rooms and fall back
//! on those rooms' label priors elsewhere. An earlier version asserted < 70° and passed on the
//! lucky 42° draw. Held-out localisation needs the budgets of `docs/sim2real.md`.

use sneak_gen::config::GenConfig;
use sneak_gen::generate::generate;
use sneak_train::config::ExperimentConfig;
use sneak_train::training::{self, TrainOptions};

#[test]
fn trainer_fits_generated_data_and_evaluates_a_held_out_room() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("synth");
    // The `tiny` preset with 3 rooms and 1.5 min of walking per room: 1260 clips.
    let gen_cfg = GenConfig {
        rooms: 3,
        minutes: 1.5,
        empty_fraction: 0.25,
        emptycond_s: 23.0,
        ..GenConfig::default()
    };
    generate(&gen_cfg, &sneak_tests::opts(&data)).unwrap();

    // The transfer recipe (train/configs/transfer.toml). Until 2026-12-16 this test trained
    // `small` on `logmag-ipd`; on the realistic rooms of issue 11 that network no longer fits
    // its training angles at this budget (371 → 361 px in 6 epochs; docs/train.md says why).
    let recipe =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml");
    let mut cfg = ExperimentConfig::load(&recipe).unwrap();
    cfg.data.data_dir = data;
    cfg.data.test_rooms = vec![gen_cfg.room_name(2)];
    cfg.optim.batch_size = 16;
    cfg.optim.epochs = 8;
    cfg.optim.eval_every_epoch = false;
    cfg.out = tmp.path().join("run");
    let _serial = crate::one_training_at_a_time();
    let s = training::train(
        &cfg,
        &TrainOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    let r = s.test.expect("test report");
    eprintln!("{}", r.to_markdown());

    // It fits: the epoch-mean training loss and angle error fall well below epoch 1's (6 epochs:
    // loss 1.49 → 1.15, angle 342 → 213 px; presence, a third of the loss, falls slowest).
    let rows: Vec<sneak_train::plot::EpochRow> =
        csv::Reader::from_path(cfg.out.join("metrics.csv"))
            .unwrap()
            .deserialize()
            .collect::<Result<_, _>>()
            .unwrap();
    assert_eq!(rows.len(), 8);
    let (first, last) = (&rows[0], &rows[7]);
    eprintln!(
        "train loss {:.3} -> {:.3}, angle {:.0} -> {:.0} px",
        first.train_loss, last.train_loss, first.train_angle_px, last.train_angle_px
    );
    assert!(
        last.train_loss < 0.85 * first.train_loss,
        "loss {} -> {}",
        first.train_loss,
        last.train_loss
    );
    assert!(
        last.train_angle_px < 0.75 * first.train_angle_px,
        "angle {} -> {}",
        first.train_angle_px,
        last.train_angle_px
    );

    // Every bucket of the held-out room is evaluated; direction error is finite and reported.
    let names: Vec<&str> = r.buckets.keys().map(String::as_str).collect();
    for b in [
        "empty_dynamic",
        "empty_static",
        "loud_static",
        "sneaky_dynamic",
        "normal_dynamic",
    ] {
        assert!(names.contains(&b), "bucket {b} missing from {names:?}");
    }
    let mae = r.overall.mae_deg.unwrap();
    assert!(mae.is_finite() && (0.0..=180.0).contains(&mae), "{mae}");
    eprintln!("held-out MAE {mae:.1}° (not asserted: see the module doc)");
}
