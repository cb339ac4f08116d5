//! A signal that changes as the robot drives — its driving noise — heard through the room:
//! a mono signal radiated from a point (fixed in the room, or carried by the robot) to every
//! mic through full RIRs (stationary sources take the cheaper steady-state path,
//! [`super::stationary`]).
//!
//! While the robot stands, one RIR set carries the whole signal. While it drives, the signal
//! is cut into 2-s blocks, each through the RIR of the robot pose at its centre, joined by
//! 0.1-s sin²/cos² crossfades (the weights of neighbouring blocks sum to one). At 0.25 m/s
//! the robot moves 0.5 m per block; for a source on the body the direct path, which
//! dominates, is fixed to the body anyway.

use super::cost::{CostSheet, Factor};
use super::{Renderer, sim_mics};
use crate::config::FS_HZ;
use crate::error::Result;
use sneak_scenes::{RobotPose, Scene};
use sneak_sim::render::{Event, render_events};
use sneak_sim::{RirSet, RirWorkspace, Source, compute_rir_into};

/// Where a radiated source sits.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Mount {
    /// Fixed in the room (world metres); furniture and the robot's body occlude it.
    Room([f64; 3]),
    /// On the robot (robot-frame metres); the body does not occlude its own sources.
    Robot([f64; 3]),
}

impl Mount {
    /// Where the source is (world metres) with the robot at `pose`.
    pub(crate) fn world(&self, pose: RobotPose) -> [f64; 3] {
        match *self {
            Mount::Room(p) => p,
            Mount::Robot(p) => pose.to_world(p),
        }
    }

    /// The simulator room the source is heard in with the robot at `pose`: a source drawn
    /// inside a box (the robot parked against it) sits on its surface, so that box does not
    /// occlude it; the body does not occlude its own sources.
    pub(crate) fn room(&self, scene: &Scene, pose: RobotPose) -> sneak_sim::Room {
        match self {
            Mount::Room(_) => {
                let at = self.world(pose);
                let mut r = scene.sim_room(pose);
                r.occluders.retain(|o| !o.contains(at));
                r
            }
            Mount::Robot(_) => scene.room.to_sim(),
        }
    }
}

impl Renderer {
    /// `dry` radiated from `mount` to every mic of `scene` (one channel per mic, same length
    /// as `dry`). `rir_seed(k)` seeds block k's RIR (diffuse tail, randomized images). The
    /// tails' time goes to `costs`' [`Factor::Tail`].
    pub(crate) fn radiate(
        &self,
        scene: &Scene,
        dry: &[f32],
        mount: Mount,
        rir_seed: &dyn Fn(u64) -> u64,
        costs: &mut CostSheet,
    ) -> Result<Vec<Vec<f32>>> {
        let fs = FS_HZ as f64;
        let frames = dry.len();
        let moving = !scene.motion.legs.is_empty();
        let hop = if moving {
            2 * FS_HZ as usize
        } else {
            frames.max(1)
        };
        let fade = FS_HZ as usize / 10;
        let n_blocks = frames.div_ceil(hop).max(1);
        // Weight of a fade that starts at `t0`: 0 before, sin² ramp over `fade`, 1 after.
        let ramp = |t: usize, t0: usize| {
            let x = (t as f64 - t0 as f64 + 0.5) / fade as f64;
            (std::f64::consts::FRAC_PI_2 * x.clamp(0.0, 1.0))
                .sin()
                .powi(2)
        };
        let mut events = Vec::with_capacity(n_blocks);
        let mut ws = RirWorkspace::new();
        for k in 0..n_blocks {
            // Block k owns [k·hop, (k+1)·hop); fades straddle the boundaries.
            let lo = (k * hop).saturating_sub(fade / 2);
            let hi = ((k + 1) * hop + fade / 2).min(frames);
            let signal: Vec<f32> = (lo..hi)
                .map(|t| {
                    let up = if k == 0 {
                        1.0
                    } else {
                        ramp(t, k * hop - fade / 2)
                    };
                    let down = if k + 1 == n_blocks {
                        1.0
                    } else {
                        1.0 - ramp(t, (k + 1) * hop - fade / 2)
                    };
                    (dry[t] as f64 * up * down) as f32
                })
                .collect();
            let centre_s = ((lo + hi) as f64 / 2.0) / fs;
            let pose = scene.robot_pose_at(centre_s);
            let at = mount.world(pose);
            let room = mount.room(scene, pose);
            let mics = sim_mics(scene, centre_s);
            let src = Source::omni(at);
            let opts = self.rir_options(&room, rir_seed(k as u64));
            let mut rirs = RirSet {
                fs_hz: fs,
                rirs: Vec::new(),
            };
            compute_rir_into(&mut ws, &room, &src, &mics, &opts, &mut rirs)?;
            events.push(Event {
                onset: lo,
                signal,
                rirs,
            });
        }
        costs.charge(Factor::Tail, ws.tail_time());
        render_events(&events, self.n_mics(), frames).map_err(crate::error::GenError::from)
    }
}
