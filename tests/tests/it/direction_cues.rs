//! The generated audio carries the labelled direction: in absorbing rooms with loud steps, a
//! classical SRP-PHAT over the four mics (no learning, `sneak-train baselines`) recovers the
//! azimuth written in `data.csv`. This checks the generator's labels, mic layout
//! (`meta/layout.json`) and rendered audio against each other; a mirrored or rotated azimuth
//! convention, wrong mic positions or a lost direct path would all fail it.
//!
//! Measured (2026-12-12), this config (2 rooms × 0.5 min, normal + loud, static, PNR 10–25 dB,
//! absorbing materials, room 1 evaluated): SRP-PHAT 16.6° at seed 1 (9.4°, 24.2°, 13.5° at seeds
//! 2–4), uniform guessing 90–96°. Since issue 11 the robot's powered-on noise and the rooms'
//! directional sources are switched off here: with them SRP-PHAT scores 79.9° (it locks onto the
//! fans), which is the point of those sources, not a label error. With 4 such rooms: 11.0–17.1° per bucket. In the default,
//! reverberant rooms the same baseline scores 59–87° (docs/train.md).

use sneak_gen::config::GenConfig;
use sneak_gen::generate::generate;
use sneak_train::baselines;
use sneak_train::config::DataConfig;
use std::path::Path;

const CONFIG: &str = r#"
rooms = 2
minutes = 0.5
empty_fraction = 0.25
emptycond_s = 23.0
styles = ["normal", "loud"]
robot_states = ["static"]
[noise.pnr_db]
normal = [10.0, 20.0]
loud = [15.0, 25.0]
# The switched-on robot's fans and the rooms' directional sources are what SRP-PHAT would
# hear instead (docs/realism.md); this test is about the person's direct path.
[noise.powered]
enabled = false
[noise.sources]
count = [0, 0]
[scene]
wall_materials = ["curtains", "velvet_curtains"]
ceiling_materials = ["acoustic_tile", "perforated_gypsum_ceiling"]
floor_materials = ["carpet", "carpet_thick"]
furniture_count = [0, 0]
"#;

#[test]
fn srp_phat_recovers_the_labelled_azimuth_in_absorbing_generated_rooms() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("synth");
    let cfg = GenConfig::from_toml_str(CONFIG, Path::new("direction_cues.toml")).unwrap();
    generate(&cfg, &sneak_tests::opts(&data)).unwrap();
    let d = DataConfig {
        data_dir: data,
        test_rooms: vec![cfg.room_name(1)],
        subsample: 1,
        ..Default::default()
    };
    let reports = baselines::run(&d, 1).unwrap();
    let mae = |prefix: &str| {
        let r = reports
            .iter()
            .find(|r| r.name.starts_with(prefix))
            .unwrap_or_else(|| {
                panic!(
                    "no {prefix} baseline in {:?}",
                    reports.iter().map(|r| &r.name).collect::<Vec<_>>()
                )
            });
        r.overall.mae_deg.unwrap()
    };
    let (srp, uniform) = (mae("SRP-PHAT"), mae("Uniform"));
    eprintln!("SRP-PHAT {srp:.1}°, uniform {uniform:.1}°");
    assert!(
        uniform > 60.0,
        "uniform guessing should be near 90°: {uniform}"
    );
    assert!(
        srp < 30.0,
        "SRP-PHAT {srp:.1}° on absorbing rooms: audio and labels disagree"
    );
}
