//! Issue 5: the `small` model trained for a bounded number of steps on a tiny dataset written by
//! `sneak-gen` localises footsteps in a held-out synthetic room far better than chance (90°).

use sneak_gen::config::GenConfig;
use sneak_gen::generate::{GenerateOptions, generate};
use sneak_train::config::ExperimentConfig;
use sneak_train::features::FeatureKind;
use sneak_train::model::ModelKind;
use sneak_train::training::{self, TrainOptions};

#[test]
fn small_model_beats_chance_on_a_held_out_generated_room() {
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
    generate(
        &gen_cfg,
        &GenerateOptions {
            out: data.clone(),
            shard: 0,
            num_shards: 1,
            resume: false,
            progress: false,
        },
    )
    .unwrap();

    let mut cfg = ExperimentConfig::default();
    cfg.data.data_dir = data;
    cfg.data.test_rooms = vec![gen_cfg.room_name(2)];
    cfg.data.subsample = 1;
    cfg.features.kind = FeatureKind::LogmagIpd;
    cfg.model.kind = ModelKind::Small;
    cfg.optim.batch_size = 16;
    cfg.optim.lr = 1e-3;
    cfg.optim.grad_clip = Some(1.0);
    cfg.optim.epochs = 6;
    cfg.optim.eval_every_epoch = false;
    cfg.out = tmp.path().join("run");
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
    let mae = r.overall.mae_deg.unwrap();
    assert!(
        mae < 70.0,
        "held-out MAE {mae:.1}° is not clearly below the 90° of chance"
    );
}
