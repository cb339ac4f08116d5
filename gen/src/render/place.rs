//! Placing a recording: the robot's pose and motion, and the person's walk.
//!
//! Try `t` of recording `i` draws its robot pose and drive from the stream
//! `(Recording, [i, 5, t])` and its walk from `(Recording, [i, 3])` (try 0) or
//! `(Recording, [i, 3, t])`. A pose that leaves the walker boxed in, or that blocks the
//! walk's stratified start sector (a wall right there), is replaced by the next try's; the
//! result depends on the seed alone.

use super::{POSE_TRIES, Renderer, RoomContext};
use crate::dataset::RobotState;
use crate::error::Result;
use crate::placement::{PosePer, TakeGrid, draw_robot_pose, start_direction};
use crate::plan::{Recording, RecordingKind, combos, takes_per_combo};
use crate::seeds::{self, derive, rng};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use sneak_footsteps::{Walk, plan_walk_with};
use sneak_scenes::{RobotMotion, RobotPose, Scene};

impl Renderer {
    /// The recording's scene (robot motion set) and, for person recordings, the walk.
    pub(super) fn place(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
    ) -> Result<(Scene, Option<Walk>)> {
        let cfg = &self.cfg;
        let idx = rec.index as u64;
        let per_recording = cfg.placement.robot_pose == PosePer::Recording;
        let tries = if per_recording { POSE_TRIES } else { 1 };
        let sector = match rec.kind {
            RecordingKind::Person { style, robot } => combos(cfg)
                .iter()
                .position(|&c| c == (style, robot))
                .and_then(|c| {
                    let u = rng(cfg.seed, seeds::BUCKET, &[c as u64]).random::<f64>();
                    start_direction(
                        &cfg.placement,
                        TakeGrid {
                            rooms: cfg.rooms,
                            takes: takes_per_combo(cfg),
                            combos: combos(cfg).len(),
                        },
                        rec.room,
                        rec.take as usize,
                        c,
                        u,
                    )
                })
                // A start within ±2° of the stratified direction.
                .map(|(az, ccw)| ([az - 2.0, az + 2.0], ccw)),
            _ => None,
        };
        let mut last_err = None;
        let mut fallback = None;
        for t in 0..tries {
            let mut prng = rng(cfg.seed, seeds::ROBOT_POSE, &[idx, t]);
            let start = if per_recording {
                draw_robot_pose(
                    &ctx.scene,
                    &cfg.scene.motion,
                    cfg.placement.robot_clearance_m,
                    ctx.scene.motion.start,
                    &mut prng,
                )
            } else {
                ctx.scene.motion.start
            };
            let mut scene = ctx.scene.clone();
            scene.motion =
                self.plan_motion(ctx, rec.kind.robot(), rec.length_s, start, &mut prng)?;
            let RecordingKind::Person { style, .. } = rec.kind else {
                return Ok((scene, None));
            };
            let walk_seed = derive(cfg.seed, seeds::WALK, &[idx, t]);
            let plan = |sector: Option<([f64; 2], bool)>| {
                let waypoints = cfg
                    .placement
                    .waypoints_from(sector.map(|s| s.0), sector.map(|s| s.1));
                plan_walk_with(
                    &scene,
                    style,
                    rec.length_s,
                    &cfg.walk,
                    &waypoints,
                    walk_seed,
                    idx,
                )
            };
            match plan(sector) {
                // A walk whose start sector was blocked (a wall beside the robot) started
                // elsewhere: another pose keeps the bucket's starts stratified.
                Ok(walk) if t + 1 < tries && !starts_in(&scene, &walk, sector.map(|s| s.0)) => {
                    fallback.get_or_insert((scene, walk));
                }
                Ok(walk) => {
                    let walk = centre_on_slot(&scene, walk, sector, rec.length_s, plan);
                    let scene = turn_to_slot(
                        scene,
                        &walk,
                        sector,
                        rec.length_s,
                        cfg.walk.clearance_m,
                        cfg.scene.motion.centre_clearance_m(&ctx.scene.robot),
                    );
                    return Ok((scene, Some(walk)));
                }
                Err(e) => last_err = Some(e),
            }
        }
        if let Some((scene, walk)) = fallback {
            return Ok((scene, Some(walk)));
        }
        // Every try either returned, kept a fallback or failed to plan: the last failure says why.
        Err(last_err.map_or_else(
            || crate::error::GenError::Invalid("no walk could be placed".into()),
            crate::error::GenError::from,
        ))
    }

    /// Static: standing at `start`. Dynamic: a fresh room-covering drive from `start`.
    fn plan_motion(
        &self,
        ctx: &RoomContext,
        state: RobotState,
        length_s: f64,
        start: RobotPose,
        rng: &mut ChaCha8Rng,
    ) -> Result<RobotMotion> {
        match state {
            RobotState::Static => Ok(RobotMotion::stationary(start)),
            RobotState::Dynamic => {
                let mut mc = self.cfg.scene.motion.clone();
                mc.kind = sneak_scenes::MotionKind::Dynamic;
                mc.duration_s = length_s + 1.0;
                RobotMotion::plan_dynamic(
                    &ctx.scene.floor_plan(),
                    &ctx.scene.robot,
                    start,
                    &mc,
                    rng,
                )
                .map_err(crate::error::GenError::from)
            }
        }
    }
}

/// Re-plans [`centre_on_slot`] may try.
const RECENTRE_TRIES: usize = 6;

/// The walk re-planned so that the person stands at the stratified slot at the take's middle
/// (`length_s / 2`, the mean of its clip-centre label times), not at its start.
///
/// A walker circling at distance r and speed v turns v/r rad/s, so the label times sit
/// ≈ v·T/(2r) past the start — 20–90° for a 2.5-s take, varying with the drawn distance, and
/// walls turn walks round. That offset, random per take, jitters each stratified direction.
/// Re-planning with the start sector moved back by the measured offset, same seed (so, walls
/// apart, the same walk turned about the robot), up to [`RECENTRE_TRIES`] times, keeps the walk
/// that starts in its sector and lands nearest the slot (median miss 4°, from 20–80°). Over
/// seeds 1–8 of the default preset this cut the spread of the per-bucket constant-front error
/// from ±4.8° to ±3.9° (`docs/realism.md`); the rest is the walks' own shapes. `plan` plans a
/// walk for a sector.
fn centre_on_slot<E>(
    scene: &Scene,
    walk: Walk,
    sector: Option<([f64; 2], bool)>,
    length_s: f64,
    plan: impl Fn(Option<([f64; 2], bool)>) -> std::result::Result<Walk, E>,
) -> Walk {
    let Some(([lo, hi], ccw)) = sector else {
        return walk;
    };
    let slot = 0.5 * (lo + hi);
    let mid = 0.5 * length_s;
    let miss = |w: &Walk| {
        let az = scene
            .robot_pose_at(mid)
            .azimuth_of(w.position_at(mid))
            .to_degrees();
        (az - slot + 180.0).rem_euclid(360.0) - 180.0
    };
    let mut d = miss(&walk);
    let (mut best, mut best_miss, mut shift) = (walk, d.abs(), 0.0);
    for _ in 0..RECENTRE_TRIES {
        shift = (shift + d + 180.0).rem_euclid(360.0) - 180.0;
        let moved = Some(([lo - shift, hi - shift], ccw));
        let Ok(w) = plan(moved) else { break };
        d = miss(&w);
        if starts_in(scene, &w, moved.map(|s| s.0)) && d.abs() < best_miss {
            (best, best_miss) = (w, d.abs());
        }
        if best_miss < 5.0 {
            break;
        }
    }
    best
}

/// Turns of the robot [`turn_to_slot`] may try.
const TURN_TRIES: usize = 3;

/// The scene with the robot's whole motion turned about its start so that the person, at the
/// take's middle, stands at the stratified slot exactly, where the turned robot stays clear.
///
/// Re-planning ([`centre_on_slot`]) leaves misses of 20–80° where walls bend a walk (a room's
/// takes then bunch up on one side and the bucket's constant-front error moves ±4°). The robot's
/// yaw is a uniform draw that nothing else depends on, so turning the robot instead of the walk
/// fixes the miss without touching the walk: exact in one turn for a standing robot; a driving
/// one moves under 1 m in a take, so its turned path is re-checked and the miss re-measured
/// (at most [`TURN_TRIES`] turns). A turn is kept only if the robot's centre keeps
/// `centre_clearance_m` from walls and furniture and its body `walk_clearance_m` from the walker
/// at every 50 ms; otherwise the last clear one is.
fn turn_to_slot(
    scene: Scene,
    walk: &Walk,
    sector: Option<([f64; 2], bool)>,
    length_s: f64,
    walk_clearance_m: f64,
    centre_clearance_m: f64,
) -> Scene {
    let Some(([lo, hi], _)) = sector else {
        return scene;
    };
    let slot = 0.5 * (lo + hi);
    let mid = 0.5 * length_s;
    let miss_rad = |s: &Scene| {
        let az = s
            .robot_pose_at(mid)
            .azimuth_of(walk.position_at(mid))
            .to_degrees();
        ((az - slot + 180.0).rem_euclid(360.0) - 180.0).to_radians()
    };
    let plan = scene.floor_plan();
    let steps = (length_s / 0.05).ceil() as usize;
    let clear = |s: &Scene| {
        (0..=steps).all(|k| {
            let t = (k as f64 * 0.05).min(length_s);
            let pose = s.robot_pose_at(t);
            let free = s.motion.legs.is_empty()
                || plan.point_free([pose.x_m, pose.y_m], centre_clearance_m);
            free && s
                .robot
                .footprint(pose)
                .distance_to_point_m(walk.position_at(t))
                >= walk_clearance_m
        })
    };
    let mut best = scene;
    for _ in 0..TURN_TRIES {
        let d = miss_rad(&best);
        if d.abs() < 0.5f64.to_radians() {
            break;
        }
        let mut turned = best.clone();
        turned.motion = best.motion.rotated_about_start(d);
        if !clear(&turned) || miss_rad(&turned).abs() >= d.abs() {
            break;
        }
        best = turned;
    }
    best
}

/// Whether the walk starts inside `sector` (robot-frame degrees; `None`: anywhere).
fn starts_in(scene: &Scene, walk: &Walk, sector: Option<[f64; 2]>) -> bool {
    let Some([lo, hi]) = sector else {
        return true;
    };
    let az = scene
        .robot_pose_at(0.0)
        .azimuth_of(walk.position_at(0.0))
        .to_degrees();
    (az - lo).rem_euclid(360.0) < hi - lo
}

#[cfg(test)]
mod tests {
    use super::turn_to_slot;
    use crate::placement::PlacementConfig;
    use sneak_footsteps::{Style, WalkConfig, plan_walk_with};
    use sneak_scenes::{MotionConfig, MotionKind, RobotMotion, Scene, SceneConfig};

    /// Walks planned from a start sector, then the robot turned: at the take's middle the
    /// person stands at the slot (exactly for a standing robot, within a degree for a driving
    /// one unless the turned drive would hit something), and the walk never comes closer to
    /// the turned robot's body than the walk clearance.
    #[test]
    fn turning_the_robot_puts_the_take_middle_on_its_slot() {
        let walk_cfg = WalkConfig::default();
        let placement = PlacementConfig::default();
        let (mut on_slot, mut total) = (0, 0);
        for seed in 0..12u64 {
            let dynamic = seed % 2 == 1;
            let mut scene = Scene::sample(&SceneConfig::default(), seed).unwrap();
            if dynamic {
                let mc = MotionConfig {
                    kind: MotionKind::Dynamic,
                    duration_s: 4.0,
                    ..MotionConfig::default()
                };
                let mut rng = sneak_seed::rng(seed, sneak_seed::Tag::new("test/robot-pose"), &[]);
                scene.motion = RobotMotion::plan_dynamic(
                    &scene.floor_plan(),
                    &scene.robot,
                    scene.motion.start,
                    &mc,
                    &mut rng,
                )
                .unwrap();
            }
            let slot = (seed as f64 * 97.0) % 360.0;
            let sector = Some(([slot - 2.0, slot + 2.0], true));
            let waypoints = placement.waypoints_from(sector.map(|s| s.0), Some(true));
            let Ok(walk) =
                plan_walk_with(&scene, Style::Normal, 2.5, &walk_cfg, &waypoints, seed, 0)
            else {
                continue;
            };
            let clearance = SceneConfig::default()
                .motion
                .centre_clearance_m(&scene.robot);
            let turned = turn_to_slot(
                scene.clone(),
                &walk,
                sector,
                2.5,
                walk_cfg.clearance_m,
                clearance,
            );
            let az = turned
                .robot_pose_at(1.25)
                .azimuth_of(walk.position_at(1.25))
                .to_degrees();
            let miss = ((az - slot + 180.0).rem_euclid(360.0) - 180.0).abs();
            total += 1;
            if miss < 1.0 {
                on_slot += 1;
            } else {
                // Only a turn that would have hit something may be left undone.
                assert!(
                    dynamic,
                    "seed {seed}: standing robot missed its slot by {miss:.1} deg"
                );
            }
            for k in 0..=50 {
                let t = k as f64 * 0.05;
                let d = turned
                    .robot
                    .footprint(turned.robot_pose_at(t))
                    .distance_to_point_m(walk.position_at(t));
                assert!(
                    d >= walk_cfg.clearance_m,
                    "seed {seed}: walker {d:.2} m from the robot"
                );
            }
        }
        assert!(
            total >= 10 && on_slot * 10 >= total * 8,
            "{on_slot} of {total} on their slot"
        );
    }
}
