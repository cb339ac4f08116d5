//! Properties of planned walks over 1000 seeds (each case is a 10 s walk, so the whole file
//! runs in seconds with `--release`): no path crosses a wall, furniture or the robot; the
//! distance to the robot stays in range; speeds, cadence and step lengths stay inside the
//! configured ranges; footsteps alternate beside the path; same seed → identical walk.

use sneak_footsteps::error::InvalidValue;
use sneak_footsteps::{Foot, Style, Walk, WalkConfig, WalkError, plan_walk};
use sneak_scenes::{Furniture, FurnitureKind, MotionKind, Scene, SceneConfig};

const DURATION_S: f64 = 10.0;
const TOL_M: f64 = 1e-4;

fn scene_for(seed: u64) -> Scene {
    let mut cfg = SceneConfig::default();
    cfg.motion.kind = if seed.is_multiple_of(2) {
        MotionKind::Dynamic
    } else {
        MotionKind::Static
    };
    cfg.motion.duration_s = DURATION_S + 2.0;
    Scene::sample(&cfg, seed).unwrap()
}

fn check_walk(scene: &Scene, walk: &Walk, cfg: &WalkConfig, seed: u64) {
    let plan = scene.floor_plan();
    let gait = cfg.gaits.get(walk.style);
    let samples = &walk.trajectory.samples;
    assert!(
        walk.trajectory.end_s() >= DURATION_S,
        "seed {seed}: walk too short"
    );
    // Static obstacles: every body segment keeps the clearance from walls and furniture.
    for w in samples.windows(2) {
        assert!(w[1].t_s > w[0].t_s, "seed {seed}: knots not increasing");
        let (a, b) = (w[0].position_m, w[1].position_m);
        assert!(
            plan.segment_free(a, b, cfg.clearance_m - TOL_M),
            "seed {seed}: segment {a:?}->{b:?} at t={} crosses a wall or furniture",
            w[0].t_s
        );
        if w[0].moving {
            let dt = w[1].t_s - w[0].t_s;
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            let eps = 1e-9;
            let (v, c) = (len / dt, 1.0 / dt);
            assert!(
                v >= gait.speed_m_s[0] - eps && v <= gait.speed_m_s[1] + eps,
                "seed {seed}: speed {v}"
            );
            assert!(
                c >= gait.cadence_hz[0] - eps && c <= gait.cadence_hz[1] + eps,
                "seed {seed}: cadence {c}"
            );
            assert!(
                len >= gait.step_length_m[0] - eps && len <= gait.step_length_m[1] + eps,
                "seed {seed}: step {len}"
            );
        } else {
            assert_eq!(
                w[0].position_m, w[1].position_m,
                "seed {seed}: standing but moved"
            );
        }
    }
    // The robot, at its pose at every instant (5 ms grid, finer than the planner's checks).
    let mut t = 0.0;
    while t <= walk.trajectory.end_s() {
        let p = walk.position_at(t);
        let pose = scene.robot_pose_at(t);
        let d = pose.distance_to(p);
        assert!(
            d >= cfg.distance_m[0] - TOL_M && d <= cfg.distance_m[1] + TOL_M,
            "seed {seed}: t={t} distance {d}"
        );
        let gap = scene.robot.footprint(pose).distance_to_point_m(p);
        assert!(
            gap >= cfg.clearance_m - TOL_M,
            "seed {seed}: t={t} body {gap} m from the robot"
        );
        t += 0.005;
    }
    // Footsteps: alternate, on the floor, beside the path, in time order, outside furniture.
    for (i, f) in walk.footsteps.iter().enumerate() {
        assert_eq!(f.index, i as u64);
        assert_eq!(f.position_m[2], 0.0);
        assert!(
            plan.clearance_m([f.position_m[0], f.position_m[1]]) > 0.0,
            "seed {seed}: foot in furniture"
        );
        let body = walk.position_at(f.onset_s);
        let off = (f.position_m[0] - body[0]).hypot(f.position_m[1] - body[1]);
        assert!(
            (off - walk.step_width_m / 2.0).abs() < 1e-9,
            "seed {seed}: lateral offset {off}"
        );
        // Left foot lies to the left of the heading.
        let cross = f.heading_rad.cos() * (f.position_m[1] - body[1])
            - f.heading_rad.sin() * (f.position_m[0] - body[0]);
        assert_eq!(cross > 0.0, f.foot == Foot::Left, "seed {seed}: foot side");
        if i > 0 {
            let prev = &walk.footsteps[i - 1];
            assert_ne!(prev.foot, f.foot, "seed {seed}: feet do not alternate");
            assert!(f.onset_s > prev.onset_s);
        }
    }
}

#[test]
fn walks_respect_obstacles_robot_and_gait_over_1000_seeds() {
    let cfg = WalkConfig::default();
    let mut steps = [0usize; 4];
    for seed in 0..1000u64 {
        let scene = scene_for(seed);
        let style = Style::ALL[(seed % 4) as usize];
        let walk = plan_walk(&scene, style, DURATION_S, &cfg, seed, 0)
            .unwrap_or_else(|e| panic!("seed {seed} {style}: {e}"));
        check_walk(&scene, &walk, &cfg, seed);
        steps[(seed % 4) as usize] += walk.footsteps.len();
    }
    // Per 10 s: still takes a few steps, sneaky fewer than normal/loud.
    let per_walk = steps.map(|s| s as f64 / 250.0);
    assert!(
        per_walk[0] < per_walk[1] && per_walk[1] < per_walk[2],
        "{per_walk:?}"
    );
    assert!(per_walk[0] >= 1.0, "{per_walk:?}");
}

#[test]
fn same_seed_same_walk() {
    let cfg = WalkConfig::default();
    for seed in [3u64, 4, 99] {
        let scene = scene_for(seed);
        for style in Style::ALL {
            let a = plan_walk(&scene, style, DURATION_S, &cfg, seed, 1).unwrap();
            let b = plan_walk(&scene, style, DURATION_S, &cfg, seed, 1).unwrap();
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
            let c = plan_walk(&scene, style, DURATION_S, &cfg, seed, 2).unwrap();
            assert_ne!(a, c, "another walker walks elsewhere");
        }
    }
}

#[test]
fn still_style_stands_about_five_seconds_between_short_bouts() {
    let cfg = WalkConfig::default();
    let scene = scene_for(1); // static robot
    let walk = plan_walk(&scene, Style::Still, 60.0, &cfg, 1, 0).unwrap();
    let standing: f64 = walk
        .trajectory
        .samples
        .windows(2)
        .filter(|w| !w[0].moving)
        .map(|w| w[1].t_s - w[0].t_s)
        .sum();
    assert!(standing > 0.7 * 60.0, "stood {standing} s of 60");
    assert!(
        (6..=30).contains(&walk.footsteps.len()),
        "{} steps",
        walk.footsteps.len()
    );
}

#[test]
fn no_free_space_is_a_typed_error() {
    let mut scene = scene_for(1);
    let [lx, ly, _] = scene.room.size_m;
    scene.room.furniture = vec![Furniture {
        kind: FurnitureKind::Bed,
        center_m: [lx / 2.0, ly / 2.0],
        size_m: [lx, ly, 0.5],
        yaw_rad: 0.0,
    }];
    match plan_walk(&scene, Style::Normal, 5.0, &WalkConfig::default(), 0, 0) {
        Err(WalkError::NoFreeSpace { furniture: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
    let mut bad = WalkConfig::default();
    bad.gaits.normal.speed_m_s = [3.0, 4.0];
    assert!(matches!(
        plan_walk(&scene_for(1), Style::Normal, 5.0, &bad, 0, 0),
        Err(WalkError::InvalidValue(InvalidValue {
            field: "speed_m_s",
            ..
        }))
    ));
}

/// Minute-long walks around a driving robot in small, cluttered rooms still plan.
#[test]
fn long_walks_in_small_cluttered_rooms_plan() {
    let mut cfg = SceneConfig {
        length_m: [3.5, 4.5],
        width_m: [3.0, 4.0],
        furniture_count: [3, 6],
        ..SceneConfig::default()
    };
    cfg.motion.kind = MotionKind::Dynamic;
    cfg.motion.duration_s = 61.0;
    let wcfg = WalkConfig::default();
    let t0 = std::time::Instant::now();
    let mut failed = Vec::new();
    for seed in 0..100u64 {
        let scene = Scene::sample(&cfg, seed).unwrap();
        let style = Style::ALL[(seed % 4) as usize];
        match plan_walk(&scene, style, 60.0, &wcfg, seed, 0) {
            Ok(walk) => {
                assert!(walk.trajectory.end_s() >= 60.0);
                check_walk(&scene, &walk, &wcfg, seed);
            }
            Err(e) => failed.push(format!("seed {seed} {style}: {e}")),
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
    eprintln!("100 one-minute walks in {:?}", t0.elapsed());
}

/// The default walk config with walkers in stride at t = 0.
fn in_stride() -> WalkConfig {
    WalkConfig {
        in_stride: true,
        ..WalkConfig::default()
    }
}

/// Footfalls in `[0, 1)` and `[1, 2)` s and the first one's onset (in periods) over `seeds`
/// normal walks of 3 s.
fn first_seconds(cfg: &WalkConfig, seeds: u64) -> (usize, usize, Vec<f64>) {
    let (mut first, mut second, mut onsets) = (0, 0, Vec::new());
    for seed in 0..seeds {
        let scene = scene_for(seed);
        let walk = plan_walk(&scene, Style::Normal, 3.0, cfg, seed, 0).unwrap();
        first += walk.footsteps_between(0.0, 1.0).len();
        second += walk.footsteps_between(1.0, 2.0).len();
        // (A walker boxed in at the start may stand through all 3 s.)
        if let Some(f) = walk.footsteps.first() {
            onsets.push(f.onset_s * walk.cadence_hz);
        }
    }
    (first, second, onsets)
}

#[test]
fn walkers_are_in_stride_from_the_first_second() {
    // In stride: the first footfall anywhere in the first period, and the first second holds
    // as many footfalls as the next.
    let (first, second, onsets) = first_seconds(&in_stride(), 200);
    assert!(onsets.len() > 190, "{} of 200 walks stepped", onsets.len());
    assert!(onsets.iter().all(|&p| p > 0.0), "{onsets:?}");
    let late = onsets.iter().filter(|&&p| p > 1.2).count();
    assert!(
        late <= 4,
        "{late} of 200 first footfalls after 1.2 periods: {onsets:?}"
    );
    let early = onsets.iter().filter(|&&p| p < 0.5).count();
    assert!(
        (70..=130).contains(&early),
        "{early} of 200 first footfalls in the first half period"
    );
    let ratio = first as f64 / second as f64;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "footfalls in [0, 1) s / [1, 2) s = {first}/{second}"
    );
    // Standing at t = 0 (the default): the first footfall a full period in, the first second
    // short of steps.
    let (first, second, onsets) = first_seconds(&WalkConfig::default(), 200);
    assert!(onsets.iter().all(|&p| p > 0.8), "{onsets:?}");
    assert!(
        (first as f64) < 0.75 * second as f64,
        "standing start: {first}/{second} footfalls"
    );
}

/// Over 100 normal walks starting at 40–44° round the robot: those at that bearing at t = 0,
/// and those whose first footfall falls in the first half period.
fn starts_at_bearing(cfg: &WalkConfig) -> (usize, usize) {
    use sneak_footsteps::{AroundRobot, Waypoints, plan_walk_with};
    let around = Waypoints::Around(AroundRobot {
        start_azimuth_deg: Some([40.0, 44.0]),
        ..AroundRobot::default()
    });
    let (mut in_sector, mut early) = (0, 0);
    for seed in 0..100 {
        let scene = scene_for(seed);
        let walk = plan_walk_with(&scene, Style::Normal, 2.5, cfg, &around, seed, 0).unwrap();
        let az = scene
            .robot_pose_at(0.0)
            .azimuth_of(walk.position_at(0.0))
            .to_degrees()
            .rem_euclid(360.0);
        in_sector += usize::from((39.99..44.01).contains(&az));
        early += usize::from(
            walk.footsteps
                .first()
                .is_some_and(|f| f.onset_s * walk.cadence_hz < 0.5),
        );
    }
    (in_sector, early)
}

#[test]
fn a_walk_in_stride_passes_its_start_at_time_zero() {
    // The start point is where the walker is at t = 0 (a generator stratifies starts by it):
    // as many walks are at their start bearing then as when they start from standing (a
    // sector against a wall or furniture moves the start elsewhere in both).
    let (stride, early) = starts_at_bearing(&in_stride());
    let (stand, stand_early) = starts_at_bearing(&WalkConfig::default());
    assert!(
        stride + 3 >= stand,
        "{stride} in stride, {stand} standing of 100 at their start bearing"
    );
    assert!(
        (30..=70).contains(&early),
        "{early} of 100 first footfalls in the first half period"
    );
    assert_eq!(stand_early, 0, "standing starts step a full period in");
}
