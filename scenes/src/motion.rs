//! Robot motion: standing still, or driven along a random room-covering path.
//!
//! The dynamic robot is a differential drive that alternates turning in place (at
//! `turn_rate_rad_s`) and driving straight (at `speed_m_s`), like the teleoperated robot of the
//! Robot Kidnapper dataset (about 0.25 m/s and 0.17 rad/s, "aiming to uniformly cover the
//! room"). Legs run at constant speed; the ramps of a real drive (< 0.2 s) are ignored.
//! Free space for the robot's centre is the floor minus every obstacle inflated by the
//! turning radius plus `clearance_m`, so both turning in place and driving are safe.

use crate::error::{Result, SceneError, check_range};
use crate::geometry::FloorPlan;
use crate::robot::{RobotPose, StretchGeometry};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Whether the robot moves during a recording (the dataset's `static` / `dynamic`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MotionKind {
    /// The robot is switched on but does not move.
    #[default]
    Static,
    /// The robot drives around the room.
    Dynamic,
}

impl MotionKind {
    /// `static` or `dynamic`.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Static => "static",
            MotionKind::Dynamic => "dynamic",
        }
    }
}

impl std::str::FromStr for MotionKind {
    type Err = SceneError;
    fn from_str(s: &str) -> Result<Self> {
        match s.trim().to_ascii_lowercase().as_str() {
            "static" => Ok(MotionKind::Static),
            "dynamic" => Ok(MotionKind::Dynamic),
            _ => Err(SceneError::InvalidValue(crate::error::InvalidValue {
                context: "robot motion".into(),
                field: "kind",
                value: s.to_string(),
                expected: "static or dynamic",
            })),
        }
    }
}

/// Settings of the robot's motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotionConfig {
    /// Static or dynamic.
    pub kind: MotionKind,
    /// How long to plan for, seconds; after that the robot holds its last pose.
    pub duration_s: f64,
    /// Translational speed while driving, m/s (dataset: about 0.25).
    pub speed_m_s: f64,
    /// Rotational speed while turning in place, rad/s (dataset: about 0.17).
    pub turn_rate_rad_s: f64,
    /// Minimum gap between the robot's footprint (at any heading) and walls/furniture, m.
    pub clearance_m: f64,
    /// Shortest and longest straight leg, metres.
    pub leg_m: [f64; 2],
    /// Size of the coverage grid cells the planner tries to visit evenly, metres.
    pub coverage_cell_m: f64,
}

impl Default for MotionConfig {
    fn default() -> Self {
        MotionConfig {
            kind: MotionKind::Static,
            duration_s: 60.0,
            speed_m_s: 0.25,
            turn_rate_rad_s: 0.17,
            clearance_m: 0.15,
            leg_m: [0.5, 3.0],
            coverage_cell_m: 0.5,
        }
    }
}

impl MotionConfig {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        let c = "scene config, motion";
        check_range(c, "duration_s", self.duration_s, 0.0, 1.0e6, "0..1e6 s")?;
        check_range(c, "speed_m_s", self.speed_m_s, 0.01, 2.0, "0.01..2 m/s")?;
        check_range(
            c,
            "turn_rate_rad_s",
            self.turn_rate_rad_s,
            0.01,
            3.0,
            "0.01..3 rad/s",
        )?;
        check_range(c, "clearance_m", self.clearance_m, 0.0, 2.0, "0..2 m")?;
        crate::error::check_span(c, "leg_m", self.leg_m, 0.05, 50.0, "ordered, 0.05..50 m")?;
        check_range(
            c,
            "coverage_cell_m",
            self.coverage_cell_m,
            0.1,
            5.0,
            "0.1..5 m",
        )?;
        Ok(())
    }

    /// Clearance the robot's centre needs from walls and obstacle footprints, metres.
    pub fn centre_clearance_m(&self, robot: &StretchGeometry) -> f64 {
        robot.turning_radius_m() + self.clearance_m
    }
}

/// One constant-velocity piece of the robot's motion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionLeg {
    /// Start time, seconds.
    pub t0_s: f64,
    /// End time, seconds (> `t0_s`).
    pub t1_s: f64,
    /// Pose at `t0_s`.
    pub from: RobotPose,
    /// Pose at `t1_s` (same position for a turn, same yaw for a drive).
    pub to: RobotPose,
}

/// A leg's (linear speed m/s, signed angular speed rad/s).
fn leg_speed(l: &MotionLeg) -> (f64, f64) {
    let dt = l.t1_s - l.t0_s;
    let d = (l.to.x_m - l.from.x_m).hypot(l.to.y_m - l.from.y_m);
    (d / dt, (l.to.yaw_rad - l.from.yaw_rad) / dt)
}

/// The robot's pose over time: a start pose and consecutive constant-velocity legs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotMotion {
    /// Static or dynamic.
    pub kind: MotionKind,
    /// Pose at t = 0 (and forever, if static).
    pub start: RobotPose,
    /// Legs in time order, contiguous from t = 0; empty when static.
    pub legs: Vec<MotionLeg>,
}

impl RobotMotion {
    /// A robot that stands at `pose`.
    pub fn stationary(pose: RobotPose) -> RobotMotion {
        RobotMotion {
            kind: MotionKind::Static,
            start: pose,
            legs: Vec::new(),
        }
    }

    /// Plans `cfg.duration_s` of driving from `start` through free space, visiting the
    /// least-visited coverage cells first. `start` must be in the robot's free space.
    pub fn plan_dynamic<R: rand::Rng>(
        plan: &FloorPlan,
        robot: &StretchGeometry,
        start: RobotPose,
        cfg: &MotionConfig,
        rng: &mut R,
    ) -> Result<RobotMotion> {
        cfg.validate()?;
        let clear = cfg.centre_clearance_m(robot);
        if !plan.point_free([start.x_m, start.y_m], clear) {
            return Err(SceneError::RobotPoseBlocked {
                pose: start,
                clearance_m: clear,
            });
        }
        let cell = cfg.coverage_cell_m;
        let cells = plan.free_cells(cell, clear);
        let mut visits = vec![0u32; cells.len()];
        let mut legs = Vec::new();
        let (mut pose, mut t) = (start, 0.0);
        let mut failures = 0;
        while t < cfg.duration_s && failures < 8 && !cells.is_empty() {
            let Some(target) = choose_target(plan, pose, &cells, &visits, cfg, clear, rng) else {
                failures += 1;
                continue;
            };
            failures = 0;
            let heading = (target[1] - pose.y_m).atan2(target[0] - pose.x_m);
            let dyaw = wrap_pi(heading - pose.yaw_rad);
            if dyaw.abs() > 1e-9 {
                let t1 = t + dyaw.abs() / cfg.turn_rate_rad_s;
                let to = RobotPose {
                    yaw_rad: pose.yaw_rad + dyaw,
                    ..pose
                };
                legs.push(MotionLeg {
                    t0_s: t,
                    t1_s: t1,
                    from: pose,
                    to,
                });
                pose = to;
                t = t1;
            }
            let len = (target[0] - pose.x_m).hypot(target[1] - pose.y_m);
            let t1 = t + len / cfg.speed_m_s;
            let to = RobotPose {
                x_m: target[0],
                y_m: target[1],
                yaw_rad: pose.yaw_rad,
            };
            legs.push(MotionLeg {
                t0_s: t,
                t1_s: t1,
                from: pose,
                to,
            });
            mark_visited(&cells, &mut visits, cell, pose, to, len);
            pose = to;
            t = t1;
        }
        Ok(RobotMotion {
            kind: MotionKind::Dynamic,
            start,
            legs,
        })
    }

    /// The leg active at `t_s`, if any.
    fn leg_at(&self, t_s: f64) -> Option<&MotionLeg> {
        let i = self.legs.partition_point(|l| l.t1_s <= t_s);
        self.legs.get(i).filter(|l| l.t0_s <= t_s)
    }

    /// The robot's pose at time `t_s` (seconds; before 0 the start pose, after the last leg
    /// the final pose).
    pub fn pose_at(&self, t_s: f64) -> RobotPose {
        if let Some(l) = self.leg_at(t_s) {
            let f = ((t_s - l.t0_s) / (l.t1_s - l.t0_s)).clamp(0.0, 1.0);
            return RobotPose {
                x_m: l.from.x_m + f * (l.to.x_m - l.from.x_m),
                y_m: l.from.y_m + f * (l.to.y_m - l.from.y_m),
                yaw_rad: l.from.yaw_rad + f * (l.to.yaw_rad - l.from.yaw_rad),
            };
        }
        match self.legs.last() {
            Some(l) if t_s >= l.t1_s => l.to,
            _ => self.start,
        }
    }

    /// (linear speed m/s, signed angular speed rad/s, counter-clockwise positive) at `t_s`,
    /// e.g. to drive a self-noise model.
    pub fn speed_at(&self, t_s: f64) -> (f64, f64) {
        self.leg_at(t_s).map_or((0.0, 0.0), leg_speed)
    }

    /// [`RobotMotion::speed_at`] at every sample `i / fs_hz` of `frames`: each leg's speed
    /// computed once and the legs walked in time order (a driving robot's self-noise reads
    /// its speed at every sample).
    pub fn speeds(&self, frames: usize, fs_hz: f64) -> Vec<(f64, f64)> {
        let speeds: Vec<(f64, f64)> = self.legs.iter().map(leg_speed).collect();
        let mut leg = 0;
        (0..frames)
            .map(|i| {
                let t_s = i as f64 / fs_hz;
                // The first leg ending after t (`leg_at`'s partition point), if it has begun.
                while leg < self.legs.len() && self.legs[leg].t1_s <= t_s {
                    leg += 1;
                }
                match self.legs.get(leg) {
                    Some(l) if l.t0_s <= t_s => speeds[leg],
                    _ => (0.0, 0.0),
                }
            })
            .collect()
    }

    /// The same motion turned rigidly by `angle_rad` (counter-clockwise) about its start
    /// position: every position rotated about the start, `angle_rad` added to every yaw.
    /// Speeds and timing are unchanged; whether the turned path is free is the caller's check.
    pub fn rotated_about_start(&self, angle_rad: f64) -> RobotMotion {
        let (s, c) = angle_rad.sin_cos();
        let (x0, y0) = (self.start.x_m, self.start.y_m);
        let turn = |p: RobotPose| {
            let (dx, dy) = (p.x_m - x0, p.y_m - y0);
            RobotPose {
                x_m: x0 + c * dx - s * dy,
                y_m: y0 + s * dx + c * dy,
                yaw_rad: p.yaw_rad + angle_rad,
            }
        };
        RobotMotion {
            kind: self.kind,
            start: turn(self.start),
            legs: self
                .legs
                .iter()
                .map(|l| MotionLeg {
                    from: turn(l.from),
                    to: turn(l.to),
                    ..*l
                })
                .collect(),
        }
    }

    /// Time at which the planned motion ends, seconds (0 when static).
    pub fn end_s(&self) -> f64 {
        self.legs.last().map_or(0.0, |l| l.t1_s)
    }
}

/// One leg's target for [`RobotMotion::plan_dynamic`]: of 24 random free cells (jittered
/// inside the cell) a leg's length away and in line of sight, the least visited, ties
/// broken at random; `None` when none qualifies.
fn choose_target<R: rand::Rng>(
    plan: &FloorPlan,
    pose: RobotPose,
    cells: &[[f64; 2]],
    visits: &[u32],
    cfg: &MotionConfig,
    clear: f64,
    rng: &mut R,
) -> Option<[f64; 2]> {
    let cell = cfg.coverage_cell_m;
    // Candidate targets: random free cells, jittered inside the cell; prefer the
    // least visited, then a random tie-break.
    let mut best: Option<([f64; 2], u32, f64)> = None;
    for _ in 0..24 {
        let k = rng.random_range(0..cells.len());
        let jitter = [
            (rng.random::<f64>() - 0.5) * cell * 0.8,
            (rng.random::<f64>() - 0.5) * cell * 0.8,
        ];
        let target = [cells[k][0] + jitter[0], cells[k][1] + jitter[1]];
        let len = (target[0] - pose.x_m).hypot(target[1] - pose.y_m);
        if len < cfg.leg_m[0] || len > cfg.leg_m[1] {
            continue;
        }
        if !plan.segment_free([pose.x_m, pose.y_m], target, clear) {
            continue;
        }
        let score = rng.random::<f64>();
        let better = match best {
            None => true,
            Some((_, v, s)) => visits[k] < v || (visits[k] == v && score > s),
        };
        if better {
            best = Some((target, visits[k], score));
        }
    }
    best.map(|(target, _, _)| target)
}

/// Marks every coverage cell the drive from `from` to `to` (`len` metres) passes through
/// as visited, sampled every half cell.
fn mark_visited(
    cells: &[[f64; 2]],
    visits: &mut [u32],
    cell: f64,
    from: RobotPose,
    to: RobotPose,
    len: f64,
) {
    let steps = (len / (cell * 0.5)).ceil().max(1.0) as usize;
    for s in 0..=steps {
        let f = s as f64 / steps as f64;
        let p = [
            from.x_m + f * (to.x_m - from.x_m),
            from.y_m + f * (to.y_m - from.y_m),
        ];
        if let Some((k, _)) = cells
            .iter()
            .enumerate()
            .find(|(_, c)| (c[0] - p[0]).abs() <= cell / 2.0 && (c[1] - p[1]).abs() <= cell / 2.0)
        {
            visits[k] += 1;
        }
    }
}

/// Wraps an angle to (−π, π], radians.
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut x = a.rem_euclid(two_pi);
    if x > std::f64::consts::PI {
        x -= two_pi;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::{MotionKind, MotionLeg, RobotMotion};
    use crate::robot::RobotPose;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn a_rotated_motion_turns_every_pose_about_the_start() {
        let p = |x_m, y_m, yaw_rad| RobotPose { x_m, y_m, yaw_rad };
        let m = RobotMotion {
            kind: MotionKind::Dynamic,
            start: p(2.0, 3.0, 0.0),
            legs: vec![MotionLeg {
                t0_s: 0.0,
                t1_s: 4.0,
                from: p(2.0, 3.0, 0.0),
                to: p(3.0, 3.0, 0.0),
            }],
        };
        let r = m.rotated_about_start(FRAC_PI_2);
        assert_eq!(r.legs[0].t1_s, 4.0);
        let end = r.pose_at(4.0);
        assert!(
            (end.x_m - 2.0).abs() < 1e-12 && (end.y_m - 4.0).abs() < 1e-12,
            "{end:?}"
        );
        assert!((end.yaw_rad - FRAC_PI_2).abs() < 1e-12);
        assert_eq!(r.pose_at(0.0).x_m, 2.0);
        // A standing robot only turns in place.
        let s = RobotMotion::stationary(p(1.0, 1.0, 0.5)).rotated_about_start(1.0);
        assert_eq!((s.start.x_m, s.start.y_m), (1.0, 1.0));
        assert!((s.start.yaw_rad - 1.5).abs() < 1e-12);
    }

    /// The per-sample profile is `speed_at` at every sample, legs, turns, pauses and the
    /// time after the last leg included.
    #[test]
    fn the_speed_profile_is_speed_at_every_sample() {
        let p = |x_m, y_m, yaw_rad| RobotPose { x_m, y_m, yaw_rad };
        let leg = |t0_s, t1_s, from, to| MotionLeg {
            t0_s,
            t1_s,
            from,
            to,
        };
        let m = RobotMotion {
            kind: MotionKind::Dynamic,
            start: p(1.0, 1.0, 0.0),
            legs: vec![
                leg(0.0, 1.3, p(1.0, 1.0, 0.0), p(1.4, 1.3, 0.0)),
                leg(1.3, 2.05, p(1.4, 1.3, 0.0), p(1.4, 1.3, -1.1)),
                leg(2.5, 3.7, p(1.4, 1.3, -1.1), p(1.9, 0.2, -1.1)),
            ],
        };
        let fs = 1000.0;
        let profile = m.speeds(4100, fs);
        assert_eq!(profile.len(), 4100);
        for (i, v) in profile.iter().enumerate() {
            assert_eq!(*v, m.speed_at(i as f64 / fs), "sample {i}");
        }
        assert_eq!(profile[2200], (0.0, 0.0)); // the pause
        assert!(profile[1500].1 < 0.0 && profile[1500].0 == 0.0); // the turn
        assert!(
            RobotMotion::stationary(p(0.0, 0.0, 0.0))
                .speeds(5, fs)
                .iter()
                .all(|v| *v == (0.0, 0.0))
        );
    }
}
