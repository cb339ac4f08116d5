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
            prop_assert!(room.check_point("mic", m.position_m).is_ok(), "mic {} at {:?}", i, m.position_m);
        }
        let back = Scene::from_toml_str(&scene.to_toml_string().unwrap(), "rt").unwrap();
        prop_assert_eq!(back, scene);
    }
}

proptest! {
    #![proptest_config(ci_config())]

    /// Every drawn room rings for the drawn time: its mid-frequency Sabine T60 lies in
    /// `rt60_s` (within the 2-band approximation of the solve) unless its bare materials are
    /// already deader, in which case no furnishing is added.
    #[test]
    fn sampled_rooms_reach_the_drawn_reverberation_time(seed in any::<u64>()) {
        let cfg = SceneConfig::default();
        let scene = Scene::sample(&cfg, seed).unwrap();
        let t = scene.room.sabine_rt60_mid_s(sneak_sim::SPEED_OF_SOUND_M_S);
        let [lo, hi] = cfg.rt60_s;
        if scene.room.furnishing == [0.0; 7] {
            prop_assert!(t <= hi, "bare room at {} s kept although above {} s", t, hi);
        } else {
            prop_assert!(t >= 0.9 * lo && t <= 1.1 * hi, "T60 {} s outside {:?}", t, cfg.rt60_s);
        }
        let bare = Scene::sample(&SceneConfig { rt60_s: [0.0, 0.0], ..cfg.clone() }, seed).unwrap();
        prop_assert_eq!(bare.room.furnishing, [0.0; 7]);
        // The target has its own stream: size, materials and furniture are drawn as without it.
        prop_assert_eq!(bare.room.size_m, scene.room.size_m);
        prop_assert_eq!(bare.room.furniture, scene.room.furniture);
    }
}
