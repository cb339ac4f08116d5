//! The room's transient events in a recording ([`crate::noise::events`]): each heard through
//! an RIR set computed for the robot's pose and mics at its onset (furniture and the robot's
//! body occluding, as for a footstep), scaled to its drawn level against unit room noise.

use super::cost::{CostSheet, Factor};
use super::{Renderer, mean_power, sim_mics};
use crate::config::FS_HZ;
use crate::dataset::record::RecordingInfo;
use crate::error::Result;
use crate::noise::draw_events;
use crate::plan::Recording;
use crate::seeds::{self, derive, rng};
use sneak_scenes::Scene;
use sneak_sim::render::{Event, render_events};
use sneak_sim::{RirSet, RirWorkspace, Source, compute_rir_into};

/// Closest an event may sound to the robot's vertical axis (m, horizontal): outside its body
/// and the 1-cm limit of a source to a mic, as a person's steps are.
const ROBOT_CLEARANCE_M: f64 = 0.5;

/// Clearance of floor and desk events from furniture footprints and walls (m).
const FURNITURE_CLEARANCE_M: f64 = 0.05;

impl Renderer {
    /// Adds the recording's room events to `audio` (one channel per mic, the recording's length,
    /// against unit room noise) and lists them in `info`. Nothing when `noise.events` is off.
    pub(super) fn add_room_events(
        &self,
        rec: &Recording,
        scene: &Scene,
        audio: &mut [Vec<f32>],
        info: &mut RecordingInfo,
        costs: &mut CostSheet,
    ) -> Result<()> {
        let cfg = &self.cfg;
        if !cfg.noise.events.enabled() {
            return Ok(());
        }
        costs.time(Factor::RoomEvents, |costs| {
            let fs = FS_HZ as f64;
            let idx = rec.index as u64;
            let plan = scene.floor_plan();
            let away_from_robot = |p: [f64; 2], t: f64| {
                let pose = scene.robot_pose_at(t);
                (p[0] - pose.x_m).hypot(p[1] - pose.y_m) >= ROBOT_CLEARANCE_M
            };
            let events = draw_events(
                &cfg.noise.events,
                rec.length_s,
                scene.room.size_m,
                fs,
                &|p| plan.point_free(p, FURNITURE_CLEARANCE_M) && away_from_robot(p, 0.0),
                &mut rng(cfg.seed, seeds::ROOM_EVENTS, &[idx]),
            );
            let mut ws = RirWorkspace::new();
            for (j, ev) in events.into_iter().enumerate() {
                let pose = scene.robot_pose_at(ev.onset_s);
                let room = scene.sim_room(pose);
                // A driving robot may have come close to where the event was placed.
                let p = ev.position_m;
                if !away_from_robot([p[0], p[1]], ev.onset_s)
                    || room.check_point("event", p).is_err()
                {
                    continue;
                }
                let mics = sim_mics(scene, ev.onset_s);
                let opts =
                    self.rir_options(&room, derive(cfg.seed, seeds::EVENT_RIR, &[idx, j as u64]));
                let mut rirs = RirSet {
                    fs_hz: fs,
                    rirs: Vec::new(),
                };
                let tail_before = ws.tail_time();
                compute_rir_into(&mut ws, &room, &Source::omni(p), &mics, &opts, &mut rirs)?;
                costs.charge(Factor::Tail, ws.tail_time() - tail_before);
                let dry_len = ev.signal.len();
                let len = dry_len + rirs.rirs.iter().map(|r| r.samples.len()).max().unwrap_or(0);
                let heard = render_events(
                    &[Event {
                        onset: 0,
                        signal: ev.signal,
                        rirs,
                    }],
                    audio.len(),
                    len,
                )?;
                // Power over the event's own duration, averaged over mics, against unit noise.
                let power = mean_power(&heard) * len as f64 / dry_len.max(1) as f64;
                if power <= 0.0 {
                    continue;
                }
                let gain = (10f64.powf(ev.level_db / 10.0) / power).sqrt();
                let onset = (ev.onset_s * fs).round() as usize;
                for (out, h) in audio.iter_mut().zip(&heard) {
                    for (o, v) in out.iter_mut().skip(onset).zip(h) {
                        *o += (*v as f64 * gain) as f32;
                    }
                }
                info.room_events.push(format!(
                    "{:?}@{:.3}s[{:.2},{:.2},{:.2}]:{:.1}dB",
                    ev.kind, ev.onset_s, p[0], p[1], p[2], ev.level_db
                ));
            }
            Ok(())
        })
    }
}
