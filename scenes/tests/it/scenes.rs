//! Scene sampling: determinism, serialisation round trips, and the dynamic robot's path
//! staying in free space, over many seeds.

use sneak_scenes::error::InvalidValue;
use sneak_scenes::{
    Furniture, FurnitureKind, MicLayout, MotionKind, Scene, SceneConfig, SceneError,
    StretchGeometry,
};

fn dynamic_cfg() -> SceneConfig {
    let mut cfg = SceneConfig::default();
    cfg.motion.kind = MotionKind::Dynamic;
    cfg.motion.duration_s = 30.0;
    cfg
}

#[test]
fn same_seed_same_scene_and_serialisation_round_trips() {
    let cfg = dynamic_cfg();
    for seed in [0u64, 1, 42, u64::MAX] {
        let a = Scene::sample(&cfg, seed).unwrap();
        let b = Scene::sample(&cfg, seed).unwrap();
        assert_eq!(a, b);
        assert_eq!(
            format!("{a:?}"),
            format!("{b:?}"),
            "bit-identical debug output"
        );
        let toml = a.to_toml_string().unwrap();
        assert_eq!(
            Scene::from_toml_str(&toml, "rt.toml").unwrap(),
            a,
            "TOML round trip, seed {seed}"
        );
        let json = a.to_json_string().unwrap();
        assert_eq!(
            Scene::from_json_str(&json, "rt.json").unwrap(),
            a,
            "JSON round trip, seed {seed}"
        );
    }
    assert_ne!(
        Scene::sample(&cfg, 1).unwrap(),
        Scene::sample(&cfg, 2).unwrap()
    );
}

#[test]
fn config_round_trips_and_rejects_unknown_fields() {
    let cfg = SceneConfig::default();
    let text = toml::to_string(&cfg).unwrap();
    assert_eq!(SceneConfig::from_toml_str(&text, "cfg.toml").unwrap(), cfg);
    assert!(matches!(
        SceneConfig::from_toml_str("room_size = 3\n", "cfg.toml"),
        Err(SceneError::Parse { .. })
    ));
    let partial =
        SceneConfig::from_toml_str("length_m = [4.0, 5.0]\n[motion]\nkind = \"dynamic\"\n", "p")
            .unwrap();
    assert_eq!(partial.motion.kind, MotionKind::Dynamic);
    assert!(matches!(
        SceneConfig::from_toml_str("length_m = [5.0, 4.0]\n", "bad.toml"),
        Err(SceneError::InvalidValue(InvalidValue {
            field: "length_m",
            ..
        }))
    ));
}

#[test]
fn furniture_filling_the_room_is_no_free_space() {
    let mut scene = Scene::sample(&SceneConfig::default(), 3).unwrap();
    let [lx, ly, _] = scene.room.size_m;
    // Two overlapping beds that cover the floor wall to wall.
    scene.room.furniture = vec![
        Furniture {
            kind: FurnitureKind::Bed,
            center_m: [lx / 2.0, ly / 2.0],
            size_m: [lx, ly, 0.5],
            yaw_rad: 0.0,
        },
        Furniture {
            kind: FurnitureKind::Sofa,
            center_m: [lx / 2.0, ly / 2.0],
            size_m: [lx / 2.0, ly / 2.0, 0.8],
            yaw_rad: 0.0,
        },
    ];
    match scene.validate() {
        Err(SceneError::NoFreeSpace {
            who: "person",
            furniture: 2,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    let msg = scene.validate().unwrap_err().to_string();
    assert!(msg.contains("no free space"), "{msg}");
}

#[test]
fn every_preset_has_mics_outside_the_robot() {
    let g = StretchGeometry::RE1;
    for name in MicLayout::preset_names() {
        for m in MicLayout::preset(name).unwrap().mics {
            assert!(g.part_containing(m.position_m).is_none(), "{name}");
        }
    }
}

/// The robot's dynamic path never leaves the free space (footprint ≥ clearance from walls
/// and furniture, at any heading), over 1000 seeds, sampled every 0.1 s, and its speeds are
/// the configured ones.
#[test]
fn dynamic_robot_stays_in_free_space_over_1000_seeds() {
    let cfg = dynamic_cfg();
    let mut moved = 0;
    for seed in 0..1000u64 {
        let scene = Scene::sample(&cfg, seed).unwrap();
        let plan = scene.floor_plan();
        let end = scene.motion.end_s();
        if end > 0.0 {
            moved += 1;
        }
        let mut t = 0.0;
        while t <= cfg.motion.duration_s + 1.0 {
            let pose = scene.robot_pose_at(t);
            let fp = scene.robot.footprint(pose);
            let tol = 1e-4;
            for c in fp.corners() {
                assert!(
                    plan.wall_distance_m(c) >= cfg.motion.clearance_m - tol,
                    "seed {seed} t {t}: wall"
                );
            }
            for (i, f) in scene.room.furniture.iter().enumerate() {
                let d = f.footprint().distance_to_rect_m(&fp);
                assert!(
                    d >= cfg.motion.clearance_m - tol,
                    "seed {seed} t {t}: furniture {i} at {d} m"
                );
            }
            let (v, w) = scene.robot_speed_at(t);
            assert!(
                v == 0.0 || (v - cfg.motion.speed_m_s).abs() < 1e-9,
                "seed {seed}: v {v}"
            );
            assert!(
                w == 0.0 || (w.abs() - cfg.motion.turn_rate_rad_s).abs() < 1e-9,
                "seed {seed}: w {w}"
            );
            assert!(v == 0.0 || w == 0.0, "drive or turn, not both");
            t += 0.1;
        }
    }
    assert!(moved > 950, "only {moved} of 1000 robots moved");
}

#[test]
fn a_user_layout_file_replaces_presets_and_errors_name_the_file() {
    let dir = std::env::temp_dir().join(format!("sneak-scenes-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("my.toml");
    std::fs::write(
        &good,
        MicLayout::preset_toml("front2")
            .unwrap()
            .replace("front2", "mine"),
    )
    .unwrap();
    let l = MicLayout::load(good.to_str().unwrap(), &StretchGeometry::RE1).unwrap();
    assert_eq!((l.name.as_str(), l.len()), ("mine", 2));
    let cfg = SceneConfig {
        layout: good.display().to_string(),
        ..SceneConfig::default()
    };
    assert_eq!(Scene::sample(&cfg, 5).unwrap().layout, l);

    let bad = dir.join("inside.toml");
    std::fs::write(&bad, "name = \"x\"\n[[mics]]\nposition_m = [-0.05, 0.09, 0.5]\npattern = \"omni\"\nlook_azimuth_deg = 0\n").unwrap();
    let err = MicLayout::load(bad.to_str().unwrap(), &StretchGeometry::RE1).unwrap_err();
    assert!(
        matches!(
            err,
            SceneError::MicInsideRobot {
                index: 0,
                part: "mast",
                ..
            }
        ),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("inside.toml") && msg.contains("mic 0") && msg.contains("mast"),
        "{msg}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A layout's pattern names and the simulator's named patterns are one table.
#[test]
fn every_pattern_is_the_simulators_pattern_of_the_same_name() {
    use sneak_scenes::Pattern;
    for p in [
        Pattern::Omni,
        Pattern::Subcardioid,
        Pattern::Cardioid,
        Pattern::Supercardioid,
        Pattern::Hypercardioid,
        Pattern::Figure8,
    ] {
        assert_eq!(
            sneak_sim::Directivity::from_name(p.name()),
            Some(p.to_sim()),
            "{p:?}"
        );
        assert_eq!(p.omni_weight(), p.to_sim().p);
    }
    assert_eq!(sneak_sim::Directivity::from_name("shotgun"), None);
}
