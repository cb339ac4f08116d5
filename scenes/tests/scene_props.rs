//! Property tests over random seeds (proptest): every sampled scene is valid, its mics lie in
//! the room and outside every occluder at any time, and it survives a TOML round trip.

use proptest::prelude::*;
use sneak_scenes::{MotionKind, Scene, SceneConfig};

/// CI settings: a fixed seed (`PROPTEST_RNG_SEED` overrides it), 256 cases unless
/// `PROPTEST_CASES` is set, failing cases saved beside this file (commit them: they replay first).
fn ci_config() -> ProptestConfig {
    let mut c = ProptestConfig::default();
    if matches!(c.rng_seed, proptest::test_runner::RngSeed::Random) {
        c.rng_seed = proptest::test_runner::RngSeed::Fixed(20_261_216);
    }
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = 256;
    }
    c.failure_persistence = Some(Box::new(
        proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
    ));
    c
}

proptest! {
    #![proptest_config(ci_config())]

    #[test]
    fn sampled_scenes_are_valid_and_round_trip(seed in any::<u64>(), dynamic in any::<bool>(), t_s in 0.0f64..40.0) {
        let mut cfg = SceneConfig::default();
        cfg.motion.kind = if dynamic { MotionKind::Dynamic } else { MotionKind::Static };
        cfg.motion.duration_s = 40.0;
        let scene = Scene::sample(&cfg, seed).unwrap();
        scene.validate().unwrap();
        let room = scene.sim_room_at(t_s);
        room.validate().unwrap();
        for (i, m) in scene.sim_mics_at(t_s).iter().enumerate() {
            prop_assert!(room.check_point("mic", m.position).is_ok(), "mic {} at {:?}", i, m.position);
        }
        let back = Scene::from_toml_str(&scene.to_toml_string().unwrap(), "rt").unwrap();
        prop_assert_eq!(back, scene);
    }
}
