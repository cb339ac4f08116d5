//! The transfer recipe (`train/configs/transfer.toml`: GCC-PHAT features, the `compact` network,
//! layout-symmetry augmentation), trained on the other generated rooms, localises people in a
//! room it never saw, for each of three data seeds: on quiet rooms below 50° (chance 90°), on
//! default (realistic) rooms below 60° and below SRP-PHAT on the same room; and a run that
//! symmetrizes its predictions is equivariant: permuting a clip's channels by a layout symmetry
//! turns the predicted angle by the symmetry's angle.
//!
//! The quiet rooms keep the default geometry, materials, walks and labels but turn the room and
//! robot noise far down, so they check that the recipe learns the direction cue at all and
//! transfers it across rooms. There SRP-PHAT is strong and three training rooms are few, so the
//! comparison with SRP-PHAT is printed, not asserted. The default rooms' robot fans and
//! directional room sources make them as hard as the recordings for the classical methods
//! (docs/realism.md); there the recipe is asserted below SRP-PHAT. Measured figures:
//! docs/transfer.md.

use sneak_gen::config::GenConfig;
use sneak_gen::generate::generate;
use sneak_train::config::ExperimentConfig;
use sneak_train::predict::{PredictOptions, predict_file};
use sneak_train::symmetry::find_symmetries;
use sneak_train::training::{self, TrainOptions};
use std::path::{Path, PathBuf};

const QUIET_ROOMS: &str = r#"
rooms = 4
minutes = 0.5
emptycond_s = 23.0
[noise]
ego_db = [-40.0, -30.0]
powered_db = [-40.0, -30.0]
[noise.pnr_db]
still = [30.0, 40.0]
sneaky = [30.0, 40.0]
normal = [30.0, 40.0]
loud = [30.0, 40.0]
[noise.sources]
count = [0, 0]
"#;

fn recipe() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml")
}

/// The embedded defaults (fans, driving noise, directional room sources, PNR as calibrated in
/// docs/realism.md) on a small set: 5 rooms × 0.5 min.
const DEFAULT_ROOMS: &str = r#"
rooms = 5
minutes = 0.5
emptycond_s = 23.0
"#;

/// Trains the recipe on all rooms but the last of the `toml` config with data seed `seed`,
/// holding out the last; returns (recipe MAE, SRP-PHAT MAE) on it, the run and data folders.
fn train_and_compare(tmp: &Path, toml: &str, seed: u64) -> (f64, f64, PathBuf, PathBuf) {
    let mut gen_cfg = GenConfig::from_toml_str(toml, Path::new("rooms.toml")).unwrap();
    gen_cfg.seed = seed;
    let tag = format!("{}-{seed}", gen_cfg.rooms);
    let data = tmp.join(format!("data-{tag}"));
    generate(&gen_cfg, &sneak_tests::opts(&data)).unwrap();

    let mut cfg = ExperimentConfig::load(&recipe()).unwrap();
    cfg.data.data_dir = data.clone();
    cfg.data.test_rooms = vec![gen_cfg.room_name(gen_cfg.rooms - 1)];
    cfg.model.symmetrize = true;
    cfg.optim.epochs = 20;
    cfg.optim.eval_every_epoch = false;
    cfg.out = tmp.join(format!("run-{tag}"));
    let _serial = crate::one_training_at_a_time();
    let s = training::train(
        &cfg,
        &TrainOptions {
            quiet: true,
            ..Default::default()
        },
    )
    .unwrap();
    let recipe_mae = s.test.expect("a test report").overall.mae_deg.unwrap();
    let mut bcfg = cfg.data.clone();
    bcfg.subsample = 1;
    let reports = sneak_train::baselines::run(&bcfg, 0).unwrap();
    let srp = reports
        .iter()
        .find(|r| r.name.starts_with("SRP"))
        .expect("an SRP-PHAT report");
    let srp_mae = srp.overall.mae_deg.unwrap();
    eprintln!("data seed {seed}: recipe {recipe_mae:.1} deg, SRP-PHAT {srp_mae:.1} deg");
    (recipe_mae, srp_mae, cfg.out, data)
}

#[test]
fn the_recipe_localises_in_an_unseen_room_for_three_data_seeds_and_is_equivariant() {
    let tmp = tempfile::tempdir().unwrap();
    let mut first = None;
    for seed in [1, 2, 3] {
        let (recipe, srp, run, data) = train_and_compare(tmp.path(), QUIET_ROOMS, seed);
        // Chance is 90°; constant front on these rooms 38–50°.
        assert!(
            recipe < 50.0,
            "data seed {seed}: recipe {recipe:.1} deg (SRP-PHAT {srp:.1} deg)"
        );
        first.get_or_insert((run, data));
    }

    // Equivariance of the symmetrized run, on one held-out clip and its 8 permutations.
    let (run, data) = first.unwrap();
    let layout = sneak_train::layout::Layout::load(&run.join("layout.json")).unwrap();
    let rows = sneak_train::data::read_csv(&data, 1.7).unwrap();
    let clip = rows
        .iter()
        .find(|c| c.person && c.path.contains("synth-03") && c.path.contains("loud"))
        .expect("a loud clip of the held-out room");
    let audio = sneak_train::data::read_clip(&data, &clip.path).unwrap();
    let empty =
        sneak_train::audio::read_wav(&data.join("empty").join(format!("{}.wav", clip.emptycond)))
            .unwrap();
    // A clip and its room's empty recording, both with their channels permuted: the same scene
    // turned by the symmetry, background included.
    let predict = |sym: &sneak_train::symmetry::Symmetry, name: &str| -> f64 {
        let write = |a: &sneak_train::audio::Audio, file: String| {
            let p = tmp.path().join(file);
            let moved = sneak_train::audio::Audio {
                channels: sym.permute(&a.channels),
                sample_rate: a.sample_rate,
            };
            sneak_train::audio::write_wav(&p, &moved).unwrap();
            p
        };
        let wav = write(&audio, format!("{name}.wav"));
        let opts = PredictOptions {
            hop_s: 1.0,
            empty: Some(write(&empty, format!("{name}-empty.wav"))),
            ..Default::default()
        };
        predict_file(&run, &wav, &opts).unwrap().windows[0].theta_deg
    };
    let syms = find_symmetries(&layout);
    assert_eq!(syms.len(), 8, "stretch4 has the symmetries of a square");
    let base = predict(&syms[0], "clip");
    for (i, sym) in syms.iter().enumerate() {
        let moved = predict(sym, &format!("clip-{i}"));
        let want = sym.transform.map_azimuth(base.to_radians()).to_degrees();
        let err = sneak_train::loss::wrap_deg(moved.to_radians(), want.to_radians());
        assert!(
            err < 10.0,
            "{sym:?}: {moved:.1} deg, expected {want:.1} deg"
        );
    }
}

/// The issue's bar, on rooms as hard as the recordings for the classical methods: the recipe's
/// held-out MAE below SRP-PHAT's on the same room, for each of three fixed data seeds.
#[test]
fn on_default_rooms_the_recipe_beats_srp_phat_for_three_data_seeds() {
    let tmp = tempfile::tempdir().unwrap();
    for seed in [1, 2, 3] {
        let (recipe, srp, _, _) = train_and_compare(tmp.path(), DEFAULT_ROOMS, seed);
        assert!(
            recipe < srp && recipe < 60.0,
            "data seed {seed}: recipe {recipe:.1} deg, SRP-PHAT {srp:.1} deg (chance 90)"
        );
    }
}
