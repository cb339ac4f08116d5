//! Generated rooms have the recorded dataset's label statistics — people all around
//! the robot in every room, at a median distance of about 1.7 m (Yang et al. 2024, Fig. 3b).
//!
//! Short default-config datasets of 4 rooms for seeds 1–3 (scenes depend only on seed and room
//! index; 0.5 min of person recordings per room, every style and robot state): every room's
//! person-clip azimuths must fall in all four quadrants, and the person-clip depth median over
//! the 12 rooms must lie in [1.5, 1.9] m (one 4-room draw alone moves ±0.2 m with the seed,
//! see docs/realism.md). With the earlier placement (one robot
//! pose per room, waypoints anywhere on the floor) the same check fails: the depth median
//! comes out far above 1.9 m, which the second test shows.

use sneak_gen::config::GenConfig;
use sneak_gen::generate::generate;
use sneak_gen::inspect::inspect;
use sneak_gen::placement::{PosePer, WaypointRule};

fn small(seed: u64) -> GenConfig {
    GenConfig {
        seed,
        rooms: 4,
        minutes: 0.5,
        empty_fraction: 0.1,
        emptycond_s: 23.0,
        ..GenConfig::default()
    }
}

#[test]
fn every_room_has_people_all_around_at_the_recorded_distances() {
    // A 4-room draw's median moves ±0.2 m with the seed (1.5–1.95 m over seeds 1–4): pool three
    // seeds' rooms so that the bound tests the placement, not one draw.
    let mut depths = Vec::new();
    for seed in 1..=3 {
        let tmp = tempfile::tempdir().unwrap();
        let cfg = small(seed);
        generate(&cfg, &sneak_tests::opts(tmp.path())).unwrap();
        let ins = inspect(tmp.path()).unwrap();
        let spreads = ins.room_spreads();
        assert_eq!(spreads.len(), cfg.rooms, "{spreads:?}");
        for r in &spreads {
            assert!(
                r.quadrants.iter().all(|&n| n > 0),
                "seed {seed}, room {} misses a quadrant: {:?}",
                r.room,
                r.quadrants
            );
        }
        eprintln!("seed {seed}: depth median {:.2} m", ins.depth_median_m());
        depths.extend(ins.depths_m);
    }
    depths.sort_by(f64::total_cmp);
    let median = depths[depths.len() / 2];
    assert!(
        (1.5..=1.9).contains(&median),
        "person-clip depth median {median:.2} m (12 rooms) outside [1.5, 1.9]"
    );
}

#[test]
fn the_old_placement_puts_people_too_far() {
    let tmp = tempfile::tempdir().unwrap();
    let mut cfg = small(1);
    cfg.placement.robot_pose = PosePer::Room;
    cfg.placement.waypoints = WaypointRule::Room;
    // Only the labels matter here: no noise sources, one style, static robot.
    cfg.styles = vec![sneak_footsteps::Style::Normal];
    cfg.robot_states = vec![sneak_gen::dataset::RobotState::Static];
    generate(&cfg, &sneak_tests::opts(tmp.path())).unwrap();
    let median = inspect(tmp.path()).unwrap().depth_median_m();
    assert!(median > 1.9, "old placement's depth median {median:.2} m");
}
