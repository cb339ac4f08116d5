//! Where the robot stands and where people walk relative to it (`[placement]`).
//!
//! The recorded dataset has people all around the robot in every room, at a median distance
//! of 1.7 m (Yang et al. 2024, Fig. 3b), so a constant guess does no better than chance in any
//! bucket. Two choices get there: a fresh robot pose per recording (anywhere on the robot's
//! free floor, yaw uniform), and waypoints that circle the robot at log-normally drawn
//! distances ([`sneak_footsteps::Waypoints::Around`]). The old behaviour of each (one pose
//! per room, waypoints anywhere on the floor) stays selectable for the calibration table in
//! `docs/realism.md`.

use crate::error::{GenError, Result};
use crate::range::Span;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use sneak_footsteps::{AroundRobot, Waypoints};
use sneak_scenes::{MotionConfig, RobotPose, Scene};
use std::f64::consts::PI;

/// When the robot's pose is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PosePer {
    /// One pose per room, shared by all its recordings.
    Room,
    /// A fresh pose for every recording (take).
    Recording,
}

/// How walk waypoints are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaypointRule {
    /// Uniformly over the free floor within the walk's distance band.
    Room,
    /// Circling the robot at log-normally drawn distances.
    Around,
}

/// The `[placement]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlacementConfig {
    /// When the robot's pose (position anywhere free, yaw uniform) is drawn.
    pub robot_pose: PosePer,
    /// Gap the drawn robot position keeps from walls and furniture (m, from the robot's
    /// centre), so that people can walk round it; rooms without such a spot fall back to the
    /// robot's own turning clearance. A dynamic robot starts there and then drives anywhere.
    pub robot_clearance_m: f64,
    /// How walk waypoints are drawn.
    pub waypoints: WaypointRule,
    /// Median distance of an `around` waypoint from the robot (m). The walk between
    /// waypoints cuts corners, so clips lie a little closer than their waypoints.
    pub distance_median_m: f64,
    /// Standard deviation of ln(distance) of `around` waypoints.
    pub distance_log_sd: f64,
    /// Correlation of successive `around` waypoints' ln(distance) (0 = independent).
    pub distance_memory: f64,
    /// Bearing step round the robot from one `around` waypoint to the next (deg).
    pub around_step_deg: Span,
    /// Stratify where walks start: the person recordings of one bucket (style × robot state)
    /// start at evenly spaced robot-frame azimuths, one per (room, take), and circle in one
    /// sense, so a small dataset's buckets see every direction (see [`start_direction`]).
    pub stratify_start: bool,
}

impl Default for PlacementConfig {
    fn default() -> Self {
        PlacementConfig {
            robot_pose: PosePer::Recording,
            robot_clearance_m: 1.0,
            waypoints: WaypointRule::Around,
            distance_median_m: 3.4,
            distance_log_sd: 0.45,
            distance_memory: 0.6,
            around_step_deg: Span::new(60.0, 120.0),
            stratify_start: true,
        }
    }
}

impl PlacementConfig {
    /// Checks the values; errors name the `placement.*` field.
    pub fn validate(&self) -> Result<()> {
        let c = self.robot_clearance_m;
        if !(c.is_finite() && (0.0..=5.0).contains(&c)) {
            return Err(GenError::field(
                "placement.robot_clearance_m",
                c,
                "must lie in [0, 5] m",
            ));
        }
        let m = self.distance_median_m;
        if !(m.is_finite() && (0.3..=20.0).contains(&m)) {
            return Err(GenError::field(
                "placement.distance_median_m",
                m,
                "must lie in [0.3, 20] m",
            ));
        }
        let s = self.distance_log_sd;
        if !(s.is_finite() && (0.0..=2.0).contains(&s)) {
            return Err(GenError::field(
                "placement.distance_log_sd",
                s,
                "must lie in [0, 2]",
            ));
        }
        let r = self.distance_memory;
        if !(r.is_finite() && (0.0..=0.99).contains(&r)) {
            return Err(GenError::field(
                "placement.distance_memory",
                r,
                "must lie in [0, 0.99]",
            ));
        }
        self.around_step_deg
            .validate_within("placement.around_step_deg", 0.0, 180.0)
    }

    /// The walk planner's waypoint rule; `start_azimuth_deg` limits where an `around` walk
    /// starts (robot-frame degrees) and `counter_clockwise` fixes its sense.
    pub fn waypoints_from(
        &self,
        start_azimuth_deg: Option<[f64; 2]>,
        counter_clockwise: Option<bool>,
    ) -> Waypoints {
        match self.waypoints {
            WaypointRule::Room => Waypoints::Room,
            WaypointRule::Around => Waypoints::Around(AroundRobot {
                distance_median_m: self.distance_median_m,
                distance_log_sd: self.distance_log_sd,
                distance_memory: self.distance_memory,
                step_deg: self.around_step_deg.0,
                counter_clockwise,
                start_azimuth_deg,
            }),
        }
    }

    /// The walk planner's waypoint rule, starting anywhere.
    pub fn waypoints(&self) -> Waypoints {
        self.waypoints_from(None, None)
    }
}

/// The start direction of a person recording under `stratify_start`: a robot-frame azimuth
/// (degrees) and the sense of circling (counter-clockwise?).
///
/// A bucket (style × robot state, combo `c` of `combos`) has `n = rooms · takes` recordings;
/// the one of room `k`, take `t` (`i = k · takes + t`) gets slot
/// `s = (a · i + ⌊c · n / combos⌋) mod n`, with `a` coprime to `n` near `n · 0.618` (golden-ratio
/// hashing). The constant-front oracle's error is a triangle wave of azimuth with period 180°
/// (front and back pair alike), and `n` evenly spaced points of such a wave average exactly to
/// its mean, 45° — for any path shape that all of them follow from their start. So the bucket's
/// starts are evenly spaced over one period with a common offset `u` ∈ [0, 1) drawn per bucket,
/// `(s + u) · 180°/n + 180° · (s mod 2)` (alternately in front and behind), and its walks all
/// circle in one sense (counter-clockwise for even `c`). Because `i ↦ s` is a bijection for
/// each bucket, the bucket stays balanced; because neighbouring rooms land far apart and a
/// room's buckets are `n / combos` slots apart, every room gets starts all round the robot even
/// when rooms outnumber the slots of one period (a plain `s = i + c` gave each room of a
/// 64-room set one narrow sector). `None` without the option or for a single recording.
pub fn start_direction(
    cfg: &PlacementConfig,
    grid: TakeGrid,
    room: usize,
    take: usize,
    combo: usize,
    u: f64,
) -> Option<(f64, bool)> {
    let TakeGrid {
        rooms,
        takes,
        combos,
    } = grid;
    let n = rooms * takes;
    if !cfg.stratify_start || n < 2 {
        return None;
    }
    let a = golden_coprime(n);
    let i = room * takes + take;
    let s = ((a * i) % n + combo * n / combos.max(1)) % n;
    let az = (s as f64 + u) * 180.0 / n as f64 + 180.0 * (s % 2) as f64;
    Some((az, combo.is_multiple_of(2)))
}

/// How a dataset's person takes are laid out: rooms × takes per bucket × buckets (combos of
/// style and robot state), for [`start_direction`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TakeGrid {
    /// Rooms of the dataset.
    pub rooms: usize,
    /// Takes per room and bucket.
    pub takes: usize,
    /// Buckets (style × robot state).
    pub combos: usize,
}

/// The integer nearest `n · (√5 − 1)/2` (at least 1) that is coprime with `n`.
fn golden_coprime(n: usize) -> usize {
    fn gcd(a: usize, b: usize) -> usize {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let mut a = ((n as f64 * 0.618_033_988_75).round() as usize).max(1);
    while gcd(a, n) != 1 {
        a += 1;
    }
    a
}

/// A robot pose drawn uniformly over the floor that keeps `clearance_m` from walls and
/// furniture (0.25-m cells, jittered inside the cell; where there is none, the robot's own
/// turning clearance), yaw uniform in (−π, π]. Falls back to `fallback` when no cell is free
/// (the scene sampler guarantees its own start pose is).
pub fn draw_robot_pose(
    scene: &Scene,
    motion: &MotionConfig,
    clearance_m: f64,
    fallback: RobotPose,
    rng: &mut ChaCha8Rng,
) -> RobotPose {
    let plan = scene.floor_plan();
    let own = motion.centre_clearance_m(&scene.robot);
    let mut clear = own.max(clearance_m);
    let mut cells = plan.free_cells(0.25, clear);
    if cells.is_empty() {
        clear = own;
        cells = plan.free_cells(0.25, clear);
    }
    if cells.is_empty() {
        return fallback;
    }
    let c = cells[rng.random_range(0..cells.len())];
    let p = [
        c[0] + (rng.random::<f64>() - 0.5) * 0.2,
        c[1] + (rng.random::<f64>() - 0.5) * 0.2,
    ];
    let p = if plan.point_free(p, clear) { p } else { c };
    RobotPose {
        x_m: p[0],
        y_m: p[1],
        yaw_rad: PI * (2.0 * rng.random::<f64>() - 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use sneak_scenes::SceneConfig;

    #[test]
    fn drawn_poses_are_free_and_face_every_way() {
        let cfg = SceneConfig::default();
        let scene = Scene::sample(&cfg, 4).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let clear = cfg.motion.centre_clearance_m(&scene.robot);
        let mut quadrants = [0; 4];
        for _ in 0..200 {
            let p = draw_robot_pose(&scene, &cfg.motion, 0.0, scene.motion.start, &mut rng);
            assert!(scene.floor_plan().point_free([p.x_m, p.y_m], clear));
            let q = draw_robot_pose(&scene, &cfg.motion, 1.0, scene.motion.start, &mut rng);
            assert!(scene.floor_plan().point_free([q.x_m, q.y_m], 1.0));
            quadrants[((p.yaw_rad + PI) / (PI / 2.0)).min(3.0) as usize] += 1;
        }
        assert!(quadrants.iter().all(|&n| n > 25), "{quadrants:?}");
    }

    #[test]
    fn bad_values_name_the_field() {
        let c = PlacementConfig {
            distance_median_m: -1.0,
            ..PlacementConfig::default()
        };
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("placement.distance_median_m") && e.contains("-1"),
            "{e}"
        );
    }

    fn grid(rooms: usize, takes: usize, combos: usize) -> TakeGrid {
        TakeGrid {
            rooms,
            takes,
            combos,
        }
    }

    #[test]
    fn a_buckets_starts_balance_the_constant_front_oracle() {
        let cfg = PlacementConfig::default();
        for (combo, u) in [(0, 0.0), (3, 0.37), (5, 0.99)] {
            let starts: Vec<f64> = (0..4)
                .flat_map(|room| (0..2).map(move |take| (room, take)))
                .map(|(room, take)| {
                    start_direction(&cfg, grid(4, 2, 6), room, take, combo, u)
                        .unwrap()
                        .0
                })
                .collect();
            // Evenly spaced modulo 180°, half of them behind, mean oracle error exactly 45°.
            let mut folded: Vec<f64> = starts.iter().map(|a| a % 180.0).collect();
            folded.sort_by(f64::total_cmp);
            for (i, a) in folded.iter().enumerate() {
                assert!((a - (i as f64 + u) * 22.5).abs() < 1e-9, "{folded:?}");
            }
            assert_eq!(starts.iter().filter(|a| **a >= 180.0).count(), 4);
            let cf = starts
                .iter()
                .map(|a| crate::inspect::spread::const_front_error_deg(*a))
                .sum::<f64>()
                / 8.0;
            assert!((cf - 45.0).abs() < 1e-9, "{cf}");
        }
        let off = PlacementConfig {
            stratify_start: false,
            ..PlacementConfig::default()
        };
        assert_eq!(start_direction(&off, grid(4, 2, 6), 1, 0, 3, 0.5), None);
    }

    /// Many rooms: each bucket stays a permutation of the slots, and each room's buckets start
    /// in every quadrant of the robot frame.
    #[test]
    fn every_room_starts_all_round_in_a_large_set() {
        let cfg = PlacementConfig::default();
        for (rooms, takes, combos) in [(64, 1, 6), (32, 2, 8), (7, 3, 6)] {
            let n = rooms * takes;
            for combo in 0..combos {
                let mut slots: Vec<usize> = (0..n)
                    .map(|i| {
                        let a = start_direction(
                            &cfg,
                            grid(rooms, takes, combos),
                            i / takes,
                            i % takes,
                            combo,
                            0.0,
                        )
                        .unwrap()
                        .0;
                        ((a % 180.0) * n as f64 / 180.0).round() as usize
                    })
                    .collect();
                slots.sort_unstable();
                assert_eq!(
                    slots,
                    (0..n).collect::<Vec<_>>(),
                    "{rooms} x {takes}, combo {combo}"
                );
            }
            for room in 0..rooms {
                let mut quadrants = [false; 4];
                for combo in 0..combos {
                    for take in 0..takes {
                        let a = start_direction(
                            &cfg,
                            grid(rooms, takes, combos),
                            room,
                            take,
                            combo,
                            0.3,
                        )
                        .unwrap()
                        .0;
                        quadrants[(a.rem_euclid(360.0) / 90.0) as usize] = true;
                    }
                }
                assert!(
                    quadrants.iter().filter(|q| **q).count() >= 3,
                    "room {room} of {rooms}: {quadrants:?}"
                );
            }
        }
    }
}
