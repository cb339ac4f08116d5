//! The walking planner: a person walks between random waypoints around the robot.
//!
//! The walk is built step by step in time. Each step's body segment is checked against the
//! walls and furniture (parry3d queries through [`sneak_scenes::FloorPlan`]), and, at every
//! `check_interval_s` along it, against the robot's pose at that instant: the body stays
//! `clearance_m` from the robot's footprint and within `distance_m` of the robot's centre.
//! Turns are smoothed by limiting the heading change per step; sharper turns happen only to
//! dodge the (possibly moving) robot. Standing still is checked the same way, with a look-ahead
//! margin so that a person standing in the path of the driving robot steps away in time.
//! If an attempt gets boxed in, the planner restarts from a new start with a new sub-seed.

use crate::Style;
use crate::error::{WalkError, check, check_span};
use crate::events::{Foot, Footstep};
use crate::gait::{GaitConfig, GaitTable, StepSampler, uniform};
use crate::path::{PathSample, Trajectory};
use crate::waypoints::Waypoints;
use rand::RngExt;
use serde::{Deserialize, Serialize};
use sneak_scenes::motion::wrap_pi;
use sneak_scenes::{FloorPlan, Scene};
use std::f64::consts::PI;

/// Extra distance kept from the distance limits while standing, metres: the robot covers
/// it in about one second, time enough to take a step away.
const STAND_LOOKAHEAD_M: f64 = 0.3;

/// Roll-backs allowed within one attempt before it is abandoned.
const MAX_BACKTRACKS: u32 = 60;

/// Snapshots kept for roll-backs; the oldest is dropped past this many.
const MAX_HISTORY: usize = 16;

/// Start positions tried at a drawn distance around the robot ([`Waypoints::Around`]).
const START_TRIES_AROUND: usize = 200;
/// Of [`START_TRIES_AROUND`], those at the start azimuth; the rest take any bearing.
const START_TRIES_AT_AZIMUTH: usize = 100;
/// Room-uniform start positions tried before the attempt is given up.
const START_TRIES_ROOM: usize = 2000;

/// Candidates [`Ctx::choose_polar_goal`] tries before it falls back to the room-uniform rule.
const POLAR_TRIES: usize = 48;
/// Polar candidates at the full target distance; later ones are shorter.
const POLAR_SHRINK_FROM: usize = 6;
/// Candidates over which the distance shrinks to half, after [`POLAR_SHRINK_FROM`].
const POLAR_SHRINK_SPAN: usize = 18;
/// First polar candidate whose bearing step is wide (past an obstacle, behind the robot).
const POLAR_WIDE_FROM: usize = 24;
/// Polar candidate at which the circling sense reverses (and stays so).
const POLAR_REVERSE_AT: usize = 36;
/// First polar candidate that may take any bearing.
const POLAR_ANY_BEARING_FROM: usize = 42;

/// Room-uniform waypoint candidates [`Ctx::choose_goal`] tries before a short random step.
const GOAL_TRIES: usize = 64;
/// First room-uniform candidate that may turn the walker round (past ±120°).
const GOAL_ANY_TURN_FROM: usize = 20;
/// First room-uniform candidate taken without checking the robot's motion along the way.
const GOAL_NO_MOTION_CHECK_FROM: usize = 40;

/// Settings of the walking planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WalkConfig {
    /// Gait per style.
    pub gaits: GaitTable,
    /// Minimum distance from the body centre to walls, furniture and the robot's footprint,
    /// metres (body radius ≈ 0.25 m plus a margin).
    pub clearance_m: f64,
    /// Allowed distance from the body centre to the robot's centre, metres (the dataset
    /// reaches 6 m).
    pub distance_m: [f64; 2],
    /// Time between robot-constraint checks along a step, seconds.
    pub check_interval_s: f64,
    /// Safety margin added to every constraint while planning, metres, so that the
    /// constraints also hold between checks.
    pub margin_m: f64,
    /// Shortest distance to a new waypoint, metres.
    pub goal_min_m: f64,
    /// Restarts before giving up.
    pub max_attempts: u32,
    /// Whether a walking (not `still`) walker is already in stride when the walk begins: the
    /// first step started a uniform share of its period *before* t = 0 (the same share of its
    /// length behind the start point, where the walker is at t = 0), so the first footfall
    /// lands anywhere in `(0, period]` and the footsteps are the same stationary train from
    /// the first second as later — as in a recording cut from a longer walk. `false` (the
    /// default): the walker stands at t = 0 and the first footfall comes one full period later,
    /// so a take's first second holds fewer steps (the pretrain preset's takes: 1.0 in the first
    /// 1-s clip against 1.65 in the next, none in one of ten; in stride 1.6 in each). Off
    /// because, measured, it did not help the transfer recipe (docs/transfer.md) and it moves
    /// the clips' distances out by ≈ 0.15 m (docs/realism.md).
    pub in_stride: bool,
}

impl Default for WalkConfig {
    fn default() -> Self {
        WalkConfig {
            gaits: GaitTable::default(),
            clearance_m: 0.3,
            distance_m: [0.6, 6.0],
            check_interval_s: 0.02,
            margin_m: 0.03,
            goal_min_m: 1.0,
            max_attempts: 20,
            in_stride: false,
        }
    }
}

impl WalkConfig {
    /// Checks every field and every gait.
    pub fn validate(&self) -> Result<(), WalkError> {
        let c = "walk config";
        check(c, "clearance_m", self.clearance_m, 0.05, 1.0, "0.05..1 m")?;
        check_span(
            c,
            "distance_m",
            self.distance_m,
            0.0,
            50.0,
            "ordered, 0..50 m",
        )?;
        if self.distance_m[1] - self.distance_m[0] < 4.0 * (self.margin_m + STAND_LOOKAHEAD_M) {
            return Err(WalkError::InvalidValue(crate::error::InvalidValue {
                context: c.into(),
                field: "distance_m",
                value: format!("{:?}", self.distance_m),
                expected: "a range at least ~1.3 m wide",
            }));
        }
        check(
            c,
            "check_interval_s",
            self.check_interval_s,
            0.001,
            0.1,
            "0.001..0.1 s",
        )?;
        check(c, "margin_m", self.margin_m, 0.0, 0.5, "0..0.5 m")?;
        check(c, "goal_min_m", self.goal_min_m, 0.0, 20.0, "0..20 m")?;
        for style in Style::ALL {
            self.gaits.get(style).validate(&format!("gait {style}"))?;
        }
        Ok(())
    }
}

/// A planned walk: the body trajectory and the footsteps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Walk {
    /// Walking style.
    pub style: Style,
    /// Walker index (part of every step's sound seed).
    pub walker: u64,
    /// Requested duration, seconds; the trajectory covers at least `[0, duration_s]` (and
    /// starts before 0 when the walker is in stride, [`WalkConfig::in_stride`]).
    pub duration_s: f64,
    /// The walk's nominal cadence, Hz.
    pub cadence_hz: f64,
    /// The walk's nominal step length, metres.
    pub step_length_m: f64,
    /// The walk's step width, metres.
    pub step_width_m: f64,
    /// Body trajectory.
    pub trajectory: Trajectory,
    /// Footsteps in time order.
    pub footsteps: Vec<Footstep>,
}

impl Walk {
    /// Body position at `t_s`, world metres.
    pub fn position_at(&self, t_s: f64) -> [f64; 2] {
        self.trajectory.position_at(t_s)
    }

    /// Facing direction at `t_s`, radians from world +x toward +y.
    pub fn heading_at(&self, t_s: f64) -> f64 {
        self.trajectory.heading_at(t_s)
    }

    /// Whether the person is walking (not standing) at `t_s`.
    pub fn is_moving(&self, t_s: f64) -> bool {
        self.trajectory.is_moving(t_s)
    }

    /// Body speed at `t_s`, m/s.
    pub fn speed_at(&self, t_s: f64) -> f64 {
        self.trajectory.speed_at(t_s)
    }

    /// Footsteps with onset in `[t0_s, t1_s)`.
    pub fn footsteps_between(&self, t0_s: f64, t1_s: f64) -> &[Footstep] {
        let a = self.footsteps.partition_point(|f| f.onset_s < t0_s);
        let b = self.footsteps.partition_point(|f| f.onset_s < t1_s);
        &self.footsteps[a..b.max(a)]
    }
}

/// Plans `duration_s` seconds of walking in `style` around the scene's robot, with waypoints
/// anywhere on the free floor ([`Waypoints::Room`]; see [`plan_walk_with`]).
///
/// Deterministic: the same scene, style, duration, config, `seed` and `walker` give a
/// bit-identical walk.
pub fn plan_walk(
    scene: &Scene,
    style: Style,
    duration_s: f64,
    cfg: &WalkConfig,
    seed: u64,
    walker: u64,
) -> Result<Walk, WalkError> {
    plan_walk_with(
        scene,
        style,
        duration_s,
        cfg,
        &Waypoints::Room,
        seed,
        walker,
    )
}

/// [`plan_walk`] with the waypoint rule `waypoints` (e.g. circling the robot at log-normal
/// distances, [`Waypoints::Around`]). The start point follows the same rule.
pub fn plan_walk_with(
    scene: &Scene,
    style: Style,
    duration_s: f64,
    cfg: &WalkConfig,
    waypoints: &Waypoints,
    seed: u64,
    walker: u64,
) -> Result<Walk, WalkError> {
    cfg.validate()?;
    waypoints.validate()?;
    check(
        "plan_walk",
        "duration_s",
        duration_s,
        0.0,
        1.0e5,
        "0..1e5 s",
    )?;
    let ctx = Ctx {
        plan: scene.floor_plan(),
        scene,
        cfg,
        gait: cfg.gaits.get(style),
        waypoints: *waypoints,
    };
    let mut last_stuck = 0.0;
    let mut started = false;
    for attempt in 0..cfg.max_attempts.max(1) {
        let mut rng = sneak_seed::rng(seed, crate::seed::WALK, &[walker, attempt as u64]);
        let Some(start) = ctx.sample_start(&mut rng) else {
            continue;
        };
        started = true;
        match ctx.walk_from(start, style, duration_s, walker, &mut rng) {
            Ok(walk) => return Ok(walk),
            Err(t_s) => last_stuck = t_s,
        }
    }
    if !started {
        return Err(WalkError::NoFreeSpace {
            size_m: scene.room.size_m,
            furniture: scene.room.furniture.len(),
            clearance_m: cfg.clearance_m,
            distance_m: cfg.distance_m,
        });
    }
    Err(WalkError::Stuck {
        attempts: cfg.max_attempts.max(1),
        t_s: last_stuck,
    })
}

/// Planner state shared by every attempt.
struct Ctx<'a> {
    plan: FloorPlan,
    scene: &'a Scene,
    cfg: &'a WalkConfig,
    gait: &'a GaitConfig,
    waypoints: Waypoints,
}

/// The growing walk of one attempt.
#[derive(Clone)]
struct State {
    samples: Vec<PathSample>,
    footsteps: Vec<Footstep>,
    pos: [f64; 2],
    heading: f64,
    t: f64,
    foot: Foot,
    goal: Option<[f64; 2]>,
    /// The sense (±1) in which the walker circles the robot ([`Waypoints::Around`]).
    sense: f64,
    /// The distance from the robot the walker heads for ([`Waypoints::Around`]): an AR(1)
    /// chain of its own, so waypoints that walls cut short do not drag it down.
    target_r: f64,
    /// Share of the first step already walked at t = 0 ([`WalkConfig::in_stride`]), taken by
    /// the first step, which then starts that share of its period before 0 and of its length
    /// behind the start point.
    lead_in: Option<f64>,
}

impl Ctx<'_> {
    fn clear(&self) -> f64 {
        self.cfg.clearance_m + self.cfg.margin_m
    }

    /// Robot constraints at one instant, with `extra` metres of slack on the distance range.
    fn robot_ok(&self, p: [f64; 2], t_s: f64, extra: f64) -> bool {
        let pose = self.scene.robot_pose_at(t_s);
        let d = pose.distance_to(p);
        let [lo, hi] = self.cfg.distance_m;
        let m = self.cfg.margin_m + extra;
        d >= lo + m
            && d <= hi - m
            && self.scene.robot.footprint(pose).distance_to_point_m(p) >= self.clear()
    }

    /// Whether the body can move linearly from `a` at `t0` to `b` at `t1`.
    fn move_ok(&self, a: [f64; 2], b: [f64; 2], t0: f64, t1: f64) -> bool {
        self.move_ok_every(a, b, t0, t1, self.cfg.check_interval_s, 0.0)
    }

    /// [`Ctx::move_ok`] with robot checks every `dt_s` and `extra` metres of slack.
    fn move_ok_every(
        &self,
        a: [f64; 2],
        b: [f64; 2],
        t0: f64,
        t1: f64,
        dt_s: f64,
        extra: f64,
    ) -> bool {
        if !self.plan.segment_free(a, b, self.clear()) {
            return false;
        }
        let n = ((t1 - t0) / dt_s).ceil().max(1.0) as usize;
        (1..=n).all(|k| {
            let f = k as f64 / n as f64;
            let p = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
            self.robot_ok(p, t0 + f * (t1 - t0), extra)
        })
    }

    /// The latest time ≤ `t1` until which the body can stand at `p` from `t0`.
    fn stand_until(&self, p: [f64; 2], t0: f64, t1: f64, extra: f64) -> f64 {
        let n = ((t1 - t0) / self.cfg.check_interval_s).ceil().max(1.0) as usize;
        for k in 1..=n {
            let s = t0 + (t1 - t0) * k as f64 / n as f64;
            if !self.robot_ok(p, s, extra) {
                return t0 + (t1 - t0) * (k - 1) as f64 / n as f64;
            }
        }
        t1
    }

    fn random_point<R: rand::Rng>(&self, rng: &mut R) -> [f64; 2] {
        let c = self.clear();
        let [lx, ly] = self.plan.size_m;
        [
            uniform(rng, [c, (lx - c).max(c)]),
            uniform(rng, [c, (ly - c).max(c)]),
        ]
    }

    fn sample_start<R: rand::Rng>(&self, rng: &mut R) -> Option<[f64; 2]> {
        let ok = |p: &[f64; 2]| {
            self.plan.point_free(*p, self.clear()) && self.robot_ok(*p, 0.0, STAND_LOOKAHEAD_M)
        };
        if let Waypoints::Around(a) = self.waypoints {
            // The start follows the waypoint law: a drawn distance, at the start azimuth.
            let pose = self.scene.robot_pose_at(0.0);
            let (lo, hi) = self.polar_band();
            // Half the tries in the start range, then anywhere (a wall may block the range).
            for i in 0..START_TRIES_AROUND {
                let r = a.draw_distance_m(rng, lo, hi);
                let b = if i < START_TRIES_AT_AZIMUTH {
                    pose.yaw_rad + a.draw_start_azimuth_rad(rng)
                } else {
                    uniform(rng, [-PI, PI])
                };
                let p = [pose.x_m + r * b.cos(), pose.y_m + r * b.sin()];
                if ok(&p) {
                    return Some(p);
                }
            }
        }
        (0..START_TRIES_ROOM)
            .map(|_| self.random_point(rng))
            .find(ok)
    }

    /// The distances a polar waypoint may take: the band less the standing look-ahead.
    fn polar_band(&self) -> (f64, f64) {
        let [lo, hi] = self.cfg.distance_m;
        (lo + STAND_LOOKAHEAD_M, hi - STAND_LOOKAHEAD_M)
    }

    /// A waypoint circling the robot ([`Waypoints::Around`]): at the walker's next target
    /// distance (AR(1) in log-distance), bearing stepped round from the walker's in its sense.
    /// After 6 misses the distance shrinks (to half by 24), after 24 the step grows to
    /// 120–166° (past an obstacle), after 36 the sense reverses (and stays so), after 42 any
    /// bearing goes.
    /// `None` when 48 candidates fail (the caller then falls back to the room-uniform rule).
    fn choose_polar_goal<R: rand::Rng>(
        &self,
        st: &mut State,
        speed_m_s: f64,
        rng: &mut R,
    ) -> Option<[f64; 2]> {
        let Waypoints::Around(a) = self.waypoints else {
            return None;
        };
        let pose = self.scene.robot_pose_at(st.t);
        let bearing = (st.pos[1] - pose.y_m).atan2(st.pos[0] - pose.x_m);
        let (lo, hi) = self.polar_band();
        st.target_r = a.draw_next_distance_m(rng, st.target_r, lo, hi);
        for k in 0..POLAR_TRIES {
            if k == POLAR_REVERSE_AT {
                st.sense = -st.sense; // blocked this way round: turn back
            }
            // The target first; then shorter, down to half (a wall or furniture cuts it).
            let shrink = if k < POLAR_SHRINK_FROM {
                1.0
            } else {
                1.0 - 0.5 * ((k - POLAR_SHRINK_FROM) as f64 / POLAR_SHRINK_SPAN as f64).min(1.0)
            };
            let r = (st.target_r * shrink).clamp(lo, hi.max(lo));
            let b = match k {
                0..POLAR_WIDE_FROM => bearing + a.draw_step_rad(rng, st.sense),
                // Still this way round, but further: past the obstacle, behind the robot.
                POLAR_WIDE_FROM..POLAR_REVERSE_AT => bearing + st.sense * uniform(rng, [2.1, 2.9]),
                POLAR_REVERSE_AT..POLAR_ANY_BEARING_FROM => {
                    bearing + a.draw_step_rad(rng, st.sense)
                }
                _ => uniform(rng, [-PI, PI]),
            };
            let g = [pose.x_m + r * b.cos(), pose.y_m + r * b.sin()];
            let len = (g[0] - st.pos[0]).hypot(g[1] - st.pos[1]);
            if len < self.cfg.goal_min_m.min(r) || !self.plan.point_free(g, self.clear()) {
                continue;
            }
            if !self.plan.segment_free(st.pos, g, self.clear()) {
                continue;
            }
            let t1 = st.t + len / speed_m_s.max(0.05);
            if self.move_ok_every(st.pos, g, st.t, t1, 0.1, 0.1) {
                return Some(g);
            }
        }
        None
    }

    /// A waypoint in free space, in line of sight, inside the distance band around the robot.
    ///
    /// The robot's motion is known in advance, so the first candidates must also be
    /// reachable along a straight line at the walk's nominal speed *while the robot moves*
    /// (checked coarsely): this keeps people out of corridors the robot is about to sweep.
    fn choose_goal<R: rand::Rng>(&self, st: &mut State, speed_m_s: f64, rng: &mut R) -> [f64; 2] {
        if let Some(g) = self.choose_polar_goal(st, speed_m_s, rng) {
            return g;
        }
        let pose = self.scene.robot_pose_at(st.t);
        let [lo, hi] = self.cfg.distance_m;
        for k in 0..GOAL_TRIES {
            let g = self.random_point(rng);
            let d = pose.distance_to(g);
            let far = (g[0] - st.pos[0]).hypot(g[1] - st.pos[1]) >= self.cfg.goal_min_m;
            // People rarely turn round at a waypoint: the first tries keep within ±120°.
            let turn = wrap_pi((g[1] - st.pos[1]).atan2(g[0] - st.pos[0]) - st.heading).abs();
            if far
                && (k >= GOAL_ANY_TURN_FROM || turn < 2.1)
                && d >= lo + STAND_LOOKAHEAD_M
                && d <= hi - STAND_LOOKAHEAD_M
                && self.plan.segment_free(st.pos, g, self.clear())
            {
                let len = (g[0] - st.pos[0]).hypot(g[1] - st.pos[1]);
                let t1 = st.t + len / speed_m_s.max(0.05);
                if k >= GOAL_NO_MOTION_CHECK_FROM
                    || self.move_ok_every(st.pos, g, st.t, t1, 0.1, 0.1)
                {
                    return g;
                }
            }
        }
        let h = uniform(rng, [-PI, PI]);
        [st.pos[0] + 2.0 * h.cos(), st.pos[1] + 2.0 * h.sin()]
    }

    /// Stands at the current position until `t_end` or until the robot gets too close/far.
    fn stand(&self, st: &mut State, t_end: f64, extra: f64) {
        let until = self.stand_until(st.pos, st.t, t_end, extra);
        if until > st.t {
            if let Some(last) = st.samples.last_mut() {
                last.moving = false;
            }
            st.samples.push(PathSample {
                t_s: until,
                position_m: st.pos,
                heading_rad: st.heading,
                moving: false,
            });
            st.t = until;
        }
    }

    /// Takes one step toward the goal (or, to dodge, any feasible direction); if no step is
    /// feasible, stands one step period; `Err` when even that is impossible.
    fn step<R: rand::Rng>(
        &self,
        st: &mut State,
        sampler: &StepSampler,
        style: Style,
        walker: u64,
        rng: &mut R,
    ) -> Result<(), f64> {
        let d = sampler.draw(rng);
        // In stride at t = 0 (the first step only): the step began u of its period earlier,
        // u of its length behind the start, so that the walker passes the start at t = 0.
        let back = st.lead_in.take().unwrap_or(0.0);
        if back > 0.0 {
            st.t -= back * d.period_s;
            if let Some(first) = st.samples.first_mut() {
                first.t_s = st.t;
            }
        }
        let goal = st.goal.unwrap_or(st.pos);
        let desired = (goal[1] - st.pos[1]).atan2(goal[0] - st.pos[0]);
        let turn = wrap_pi(desired - st.heading).clamp(
            -self.gait.max_turn_per_step_rad,
            self.gait.max_turn_per_step_rad,
        );
        let pose = self.scene.robot_pose_at(st.t);
        let away = (st.pos[1] - pose.y_m).atan2(st.pos[0] - pose.x_m);
        let near =
            pose.distance_to(st.pos) < 0.5 * (self.cfg.distance_m[0] + self.cfg.distance_m[1]);
        let flee = if near { away } else { away + PI };
        let mut cands = vec![st.heading + turn, desired];
        for off in [0.0, 0.6, -0.6, 1.2, -1.2, 1.8, -1.8] {
            cands.push(flee + off);
        }
        for _ in 0..8 {
            cands.push(uniform(rng, [-PI, PI]));
        }
        let t1 = st.t + d.period_s;
        // A first step with no room behind the start takes it from the start instead.
        let passes: &[f64] = if back > 0.0 { &[back, 0.0] } else { &[0.0] };
        let tries = passes.iter().flat_map(|&b| {
            cands
                .iter()
                .enumerate()
                .map(move |(k, &h)| (k, wrap_pi(h), b))
        });
        for (k, h, back) in tries {
            let from = [
                st.pos[0] - back * d.length_m * h.cos(),
                st.pos[1] - back * d.length_m * h.sin(),
            ];
            let p = [
                from[0] + d.length_m * h.cos(),
                from[1] + d.length_m * h.sin(),
            ];
            if !self.move_ok(from, p, st.t, t1) {
                continue;
            }
            if back > 0.0
                && let Some(first) = st.samples.first_mut()
            {
                first.position_m = from;
            }
            if k >= 2 {
                st.goal = None; // dodged: pick a new waypoint from here
            }
            if let Some(last) = st.samples.last_mut() {
                last.moving = true;
                last.heading_rad = h;
            }
            st.samples.push(PathSample {
                t_s: t1,
                position_m: p,
                heading_rad: h,
                moving: false,
            });
            st.foot = st.foot.other();
            let lateral = st.foot.side() * sampler.width_m / 2.0;
            st.footsteps.push(Footstep {
                index: st.footsteps.len() as u64,
                walker,
                onset_s: t1,
                position_m: [p[0] - lateral * h.sin(), p[1] + lateral * h.cos(), 0.0],
                foot: st.foot,
                style,
                heading_rad: h,
                speed_m_s: d.length_m / d.period_s,
                step_length_m: d.length_m,
            });
            st.pos = p;
            st.heading = h;
            st.t = t1;
            return Ok(());
        }
        if self.stand_until(st.pos, st.t, t1, 0.0) >= t1 {
            self.stand(st, t1, 0.0);
            st.goal = None;
            return Ok(());
        }
        Err(st.t)
    }

    /// One `still`-style bout: stand, then take one or two steps.
    fn bout<R: rand::Rng>(
        &self,
        st: &mut State,
        sampler: &StepSampler,
        style: Style,
        walker: u64,
        duration_s: f64,
        rng: &mut R,
    ) -> Result<(), f64> {
        let stand = uniform(rng, self.gait.stand_s);
        let t_end = (st.t + stand).min(duration_s);
        self.stand(st, t_end, STAND_LOOKAHEAD_M);
        if st.t >= duration_s {
            return Ok(());
        }
        let [n0, n1] = self.gait.steps_per_bout;
        let n = rng.random_range(n0..=n1.max(n0));
        let speed = sampler.cadence_hz * sampler.length_m;
        st.goal = Some(self.choose_goal(st, speed, rng));
        for _ in 0..n {
            self.step(st, sampler, style, walker, rng)?;
        }
        Ok(())
    }

    /// The walk's state before its first step: standing at `start`, facing `heading`, the
    /// first foot drawn, and (circling walks only) the distance to keep and the sense drawn.
    fn start_state<R: rand::Rng>(&self, start: [f64; 2], heading: f64, rng: &mut R) -> State {
        State {
            samples: vec![PathSample {
                t_s: 0.0,
                position_m: start,
                heading_rad: heading,
                moving: false,
            }],
            footsteps: Vec::new(),
            pos: start,
            heading,
            t: 0.0,
            foot: if rng.random::<bool>() {
                Foot::Left
            } else {
                Foot::Right
            },
            goal: None,
            // Drawn only when asked for, and never for bouted (standing) styles.
            lead_in: (self.cfg.in_stride && !self.gait.is_bouted()).then(|| rng.random::<f64>()),
            target_r: match self.waypoints {
                Waypoints::Around(_) => {
                    let pose = self.scene.robot_pose_at(0.0);
                    pose.distance_to(start)
                }
                Waypoints::Room => 0.0,
            },
            // Drawn only for circling walks, so room-uniform walks keep their draws.
            sense: match self.waypoints {
                Waypoints::Around(a) => match a.counter_clockwise {
                    Some(ccw) => {
                        if ccw {
                            1.0
                        } else {
                            -1.0
                        }
                    }
                    None if rng.random::<bool>() => -1.0,
                    None => 1.0,
                },
                Waypoints::Room => 1.0,
            },
        }
    }

    /// One attempt from `start`: steps (in bouts, or waypoint to waypoint) until
    /// `duration_s`, rolling back to a snapshot when boxed in; `Err` carries the time at
    /// which it gave up.
    fn walk_from<R: rand::Rng>(
        &self,
        start: [f64; 2],
        style: Style,
        duration_s: f64,
        walker: u64,
        rng: &mut R,
    ) -> Result<Walk, f64> {
        let sampler = StepSampler::new(self.gait, rng);
        let heading = uniform(rng, [-PI, PI]);
        let mut st = self.start_state(start, heading, rng);
        // Snapshots taken at each new waypoint/bout; when boxed in, the walk rolls back to
        // one (deeper after repeated failures) and re-plans with fresh draws.
        let mut history: Vec<State> = Vec::new();
        let (mut backtracks, mut fails_here, mut stuck_at) = (0u32, 0usize, f64::NEG_INFINITY);
        while st.t < duration_s {
            let result = if self.gait.is_bouted() {
                history.push(st.clone());
                self.bout(&mut st, &sampler, style, walker, duration_s, rng)
            } else {
                let reached = st
                    .goal
                    .is_some_and(|g| (g[0] - st.pos[0]).hypot(g[1] - st.pos[1]) < sampler.length_m);
                if st.goal.is_none() || reached {
                    history.push(st.clone());
                    if reached && rng.random::<f64>() < self.gait.pause_probability {
                        let pause = uniform(rng, self.gait.pause_s);
                        let t_end = (st.t + pause).min(duration_s);
                        self.stand(&mut st, t_end, STAND_LOOKAHEAD_M);
                    }
                    let speed = sampler.cadence_hz * sampler.length_m;
                    st.goal = Some(self.choose_goal(&mut st, speed, rng));
                }
                self.step(&mut st, &sampler, style, walker, rng)
            };
            if let Err(t_s) = result {
                backtracks += 1;
                if backtracks > MAX_BACKTRACKS {
                    return Err(t_s);
                }
                fails_here = if t_s <= stuck_at + 1e-9 {
                    fails_here + 1
                } else {
                    0
                };
                stuck_at = stuck_at.max(t_s);
                for _ in 0..fails_here / 2 {
                    history.pop();
                }
                st = history.pop().ok_or(t_s)?;
            }
            if history.len() > MAX_HISTORY {
                history.remove(0);
            }
        }
        // The loop has no `break`: it ends only once `st.t` is no longer before `duration_s`.
        Ok(Walk {
            style,
            walker,
            duration_s,
            cadence_hz: sampler.cadence_hz,
            step_length_m: sampler.length_m,
            step_width_m: sampler.width_m,
            trajectory: Trajectory {
                samples: st.samples,
            },
            footsteps: st.footsteps,
        })
    }
}
