//! The sound that is not the person: the room's noise and the robot's own.
//!
//! - **Room noise** (the reference of every level): a recorded segment when a noise bank is
//!   given, else the diffuse field plus the room's directional point sources at their drawn
//!   powers re the diffuse field; unit power in all.
//! - **Robot noise**: the switched-on robot's fans and electronics (static and dynamic) at a
//!   level drawn per recording, plus, while driving, the driving noise at the room's level. A
//!   recorded self-noise bank (robot driving in an empty room: its fans are in it) replaces
//!   both while driving.
//!
//! The point sources and fans are stationary: their fields are steady states, drawn in one
//! diffuse field with the room's noise ([`super::stationary`]); levels are expected powers.
//! The driving noise changes with the robot's speed and is convolved with its full RIRs
//! ([`super::radiate`]), its level the realised power.

use super::cost::{CostSheet, Factor};
use super::radiate::Mount;
use super::stationary::{Field, Group, Member};
use super::{EGO_SOURCE_M, Renderer, RoomContext, mean_power, normalise_power};
use crate::config::FS_HZ;
use crate::dataset::RobotState;
use crate::dataset::record::RecordingInfo;
use crate::error::Result;
use crate::noise::LateFields;
use crate::noise::powered::{BASE_FAN_M, HEAD_FAN_M};
use crate::plan::Recording;
use crate::seeds::{self, derive, rng as seeded};
use rand_chacha::ChaCha8Rng;
use sneak_scenes::Scene;
use std::time::Instant;

/// `acc += gain · x`, channel by channel.
fn add_scaled(acc: &mut [Vec<f32>], x: &[Vec<f32>], gain: f64) {
    for (a, b) in acc.iter_mut().zip(x) {
        for (p, q) in a.iter_mut().zip(b) {
            *p = (*p as f64 + gain * *q as f64) as f32;
        }
    }
}

fn db_gain(db: f64) -> f64 {
    10f64.powf(db / 20.0)
}

impl Renderer {
    /// The stationary noise of a recording: room noise at unit power (recorded, or the
    /// diffuse field with the room's sources) plus the switched-on robot's fans at their
    /// drawn level (synthesised rooms only: recordings were made on the robot, fans and all).
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn stationary_noise(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
        scene: &Scene,
        frames: usize,
        info: &mut RecordingInfo,
        rng: &mut ChaCha8Rng,
        costs: &mut CostSheet,
    ) -> Result<Vec<Vec<f32>>> {
        let cfg = &self.cfg;
        let fs = FS_HZ as f64;
        if let (Some(bank), Some(file)) = (&self.noise_bank, ctx.noise_file) {
            return costs.time(Factor::DiffuseNoise, |_| {
                let (seg, _) = bank.segment(file, frames, rng);
                info.noise_source = bank.names[file].clone();
                Ok(normalise_power(seg))
            });
        }
        info.noise_source = "synth".into();
        let idx = rec.index as u64;

        // Room sources: each at its level re the diffuse field, the room noise at unit power.
        let gains: Vec<f64> = ctx.sources.iter().map(|s| db_gain(s.level_db)).collect();
        let room_gain = 1.0 / (1.0 + gains.iter().map(|g| g * g).sum::<f64>()).sqrt();
        let sources = costs.time(Factor::RoomSources, |costs| -> Result<Option<Field>> {
            if ctx.sources.is_empty() {
                return Ok(None);
            }
            let groups = ctx
                .sources
                .iter()
                .zip(&gains)
                .enumerate()
                .map(|(j, (src, g))| {
                    let j = j as u64;
                    Group {
                        members: vec![Member {
                            dry: &src.spectrum,
                            dry_gain: 1.0,
                            at: Mount::Room(src.position_m),
                            rng: seeded(cfg.seed, seeds::SOURCE_SIGNAL, &[idx, j]),
                            rir_seed: Box::new(move |k| {
                                derive(cfg.seed, seeds::SOURCE_RIR, &[idx, j, k])
                            }),
                        }],
                        gain: g * room_gain,
                    }
                })
                .collect();
            let field = self.stationary(scene, groups, frames, costs)?;
            for src in &ctx.sources {
                info.room_sources.push(format!(
                    "{:?}@[{:.2},{:.2},{:.2}]:{:.1}dB",
                    src.kind, src.position_m[0], src.position_m[1], src.position_m[2], src.level_db
                ));
            }
            Ok(Some(field))
        })?;

        // The switched-on robot: base fan and head fan, normalised together.
        let fans = costs.time(Factor::Fans, |costs| -> Result<Option<Field>> {
            // A recorded self-noise bank, used while driving, holds the fans already.
            let driving = rec.kind.robot() == RobotState::Dynamic;
            if !cfg.noise.powered.enabled || (driving && self.self_noise_bank.is_some()) {
                return Ok(None);
            }
            let mut prng = seeded(cfg.seed, seeds::FAN_SIGNAL, &[idx]);
            let level_db = cfg.noise.powered_db.draw(&mut prng);
            info.powered_db = Some(level_db);
            let fan = |fan: u64, dry, dry_gain, at| Member {
                dry,
                dry_gain,
                at: Mount::Robot(at),
                rng: seeded(cfg.seed, seeds::FAN_SIGNAL, &[idx, 1 + fan]),
                rir_seed: Box::new(move |k| derive(cfg.seed, seeds::FAN_RIR, &[idx, fan, k])),
            };
            let members = vec![
                fan(0, &ctx.powered.base, 1.0, BASE_FAN_M),
                fan(1, &ctx.powered.head, db_gain(ctx.powered.head_db), HEAD_FAN_M),
            ];
            let group = Group {
                members,
                gain: db_gain(level_db),
            };
            Ok(Some(self.stationary(scene, vec![group], frames, costs)?))
        })?;

        // The diffuse field with every late field in it, then the early fields.
        costs.time(Factor::DiffuseNoise, |_| {
            let fields: Vec<&Field> = sources.iter().chain(fans.iter()).collect();
            let lines: Vec<(f64, Vec<f64>)> = fields.iter().flat_map(|f| f.late_lines()).collect();
            let psd = |f: f64, psd: &mut [f64]| fields.iter().for_each(|x| x.add_late_psd(f, psd));
            let late = LateFields {
                ambient_power: room_gain * room_gain,
                psd: &psd,
                lines: &lines,
            };
            let pos: Vec<[f64; 3]> = scene
                .world_mics_at(0.0)
                .iter()
                .map(|m| m.position_m)
                .collect();
            let mut out = ctx
                .ambient
                .render_with(&pos, frames, fs, cfg.c_m_s, &late, rng);
            for f in fields {
                add_scaled(&mut out, &f.early, 1.0);
            }
            Ok(out)
        })
    }

    /// The driving robot's own noise re unit room noise (see the module doc); zeros while
    /// the robot stands.
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn driving_noise(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
        scene: &Scene,
        frames: usize,
        info: &mut RecordingInfo,
        rng: &mut ChaCha8Rng,
        costs: &mut CostSheet,
    ) -> Result<Vec<Vec<f32>>> {
        let cfg = &self.cfg;
        let fs = FS_HZ as f64;
        let idx = rec.index as u64;
        let mut out = vec![vec![0.0f32; frames]; self.n_mics()];
        if rec.kind.robot() != RobotState::Dynamic {
            return Ok(out);
        }
        if let (Some(bank), Some(file)) = (&self.self_noise_bank, ctx.self_noise_file) {
            costs.time(Factor::Driving, |_| {
                let (seg, _) = bank.segment(file, frames, rng);
                info.self_noise_source = Some(bank.names[file].clone());
                info.ego_db = Some(ctx.ego_db);
                add_scaled(&mut out, &normalise_power(seg), db_gain(ctx.ego_db));
            });
            return Ok(out);
        }
        let driving = Instant::now();
        let tails_before = costs.get(Factor::Tail);
        let fs_speed: Vec<(f64, f64)> = (0..frames)
            .map(|i| scene.robot_speed_at(i as f64 / fs))
            .collect();
        let dry = ctx.ego.render(&fs_speed, fs, rng);
        let rir_seed = |k| derive(cfg.seed, seeds::EGO_RIR, &[idx, k]);
        let wet = self.radiate(scene, &dry, Mount::Robot(EGO_SOURCE_M), &rir_seed, costs)?;
        let wet = if mean_power(&wet) > 0.0 {
            normalise_power(wet)
        } else {
            wet
        };
        add_scaled(&mut out, &wet, db_gain(ctx.ego_db));
        info.self_noise_source = Some("synth".into());
        info.ego_db = Some(ctx.ego_db);
        let tails = costs.get(Factor::Tail) - tails_before;
        costs.charge(Factor::Driving, driving.elapsed().saturating_sub(tails));
        Ok(out)
    }
}
