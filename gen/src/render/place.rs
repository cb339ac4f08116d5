//! Placing a recording: the robot's pose and motion, and the person's walk.
//!
//! Try `t` of recording `i` draws its robot pose and drive from the stream
//! `(Recording, [i, 5, t])` and its walk from `(Recording, [i, 3])` (try 0) or
//! `(Recording, [i, 3, t])`. A pose that leaves the walker boxed in, or that blocks the
//! walk's stratified start sector (a wall right there), is replaced by the next try's; the
//! result depends on the seed alone.

use super::{POSE_TRIES, Renderer, RoomContext, scene_err};
use crate::dataset::RobotState;
use crate::error::Result;
use crate::placement::{PosePer, draw_robot_pose, start_direction};
use crate::plan::{Recording, RecordingKind, combos, takes_per_combo};
use crate::seeds::{Stream, derive, rng};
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
                    let u = rng(cfg.seed, Stream::Bucket, &[c as u64]).random::<f64>();
                    start_direction(
                        &cfg.placement,
                        cfg.rooms,
                        takes_per_combo(cfg),
                        combos(cfg).len(),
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
        let waypoints = cfg
            .placement
            .waypoints_from(sector.map(|s| s.0), sector.map(|s| s.1));
        let mut last_err = None;
        let mut fallback = None;
        for t in 0..tries {
            let mut prng = rng(cfg.seed, Stream::Recording, &[idx, 5, t]);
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
            let walk_seed = if t == 0 {
                derive(cfg.seed, Stream::Recording, &[idx, 3])
            } else {
                derive(cfg.seed, Stream::Recording, &[idx, 3, t])
            };
            match plan_walk_with(
                &scene,
                style,
                rec.length_s,
                &cfg.walk,
                &waypoints,
                walk_seed,
                idx,
            ) {
                // A walk whose start sector was blocked (a wall beside the robot) started
                // elsewhere: another pose keeps the bucket's starts stratified.
                Ok(walk) if t + 1 < tries && !starts_in(&scene, &walk, sector.map(|s| s.0)) => {
                    fallback.get_or_insert((scene, walk));
                }
                Ok(walk) => return Ok((scene, Some(walk))),
                Err(e) => last_err = Some(e),
            }
        }
        if let Some((scene, walk)) = fallback {
            return Ok((scene, Some(walk)));
        }
        Err(scene_err(
            last_err.map_or_else(String::new, |e| e.to_string()),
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
                .map_err(scene_err)
            }
        }
    }
}

/// Whether the walk starts inside `sector` (robot-frame degrees; `None`: anywhere).
fn starts_in(scene: &Scene, walk: &Walk, sector: Option<[f64; 2]>) -> bool {
    let Some([lo, hi]) = sector else {
        return true;
    };
    let az = scene
        .robot_pose_at(0.0)
        .azimuth_of(walk.position_at(0.0))
        .to_degrees()
        .rem_euclid(360.0);
    (lo..hi).contains(&az) || (lo..hi).contains(&(az + 360.0))
}
