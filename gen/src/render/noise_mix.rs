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
//! Every source here goes through [`super::stationary`]: early reflections exact, the
//! reverberation drawn in one diffuse field with the room's noise; levels are expected powers.
//! The driving noise follows the robot's speed; its late field takes the recording's mean
//! spectrum.

use super::cost::{CostSheet, Factor};
use super::mount::Mount;
use super::stationary::{Dry, Field, Group, Member};
use super::{EGO_SOURCE_M, Renderer, RoomContext, normalise_power};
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

/// `acc += gain · x`, channel by channel.
fn add_scaled(acc: &mut [Vec<f32>], x: &[Vec<f32>], gain: f64) {
    let gain = gain as f32;
    for (a, b) in acc.iter_mut().zip(x) {
        for (p, q) in a.iter_mut().zip(b) {
            *p += gain * *q;
        }
    }
}

fn db_gain(db: f64) -> f64 {
    10f64.powf(db / 20.0)
}

impl Renderer {
    /// Everything in a recording but the person: room noise at unit power (recorded, or the
    /// diffuse field with the room's sources), the switched-on robot's fans at their drawn
    /// level (synthesised rooms only: recordings were made on the robot, fans and all), and
    /// while driving the driving noise at the room's level (or a recorded self-noise segment,
    /// fans included).
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn noise(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
        scene: &Scene,
        frames: usize,
        info: &mut RecordingInfo,
        rng: &mut ChaCha8Rng,
        costs: &mut CostSheet,
    ) -> Result<(Vec<Vec<f32>>, bool)> {
        let driving = rec.kind.robot() == RobotState::Dynamic;
        let recorded = match (&self.noise_bank, ctx.noise_file) {
            (Some(bank), Some(file)) => Some(costs.time(Factor::DiffuseNoise, |_| {
                let (seg, _) = bank.segment(file, frames, rng);
                info.noise_source = bank.names[file].clone();
                normalise_power(seg)
            })),
            _ => None,
        };
        let has_recorded = recorded.is_some();
        let gains: Vec<f64> = ctx.sources.iter().map(|s| db_gain(s.level_db)).collect();
        let room_gain = 1.0 / (1.0 + gains.iter().map(|g| g * g).sum::<f64>()).sqrt();
        // Every stationary source of the recording, in one overlap-save (its inverse
        // transforms are shared): the room's point sources, the fans, the driving noise.
        let mut groups: Vec<Group> = Vec::new();
        if !has_recorded && !ctx.sources.is_empty() {
            groups.extend(self.room_sources(ctx, rec, room_gain));
            info.room_sources = ctx
                .sources
                .iter()
                .map(|src| {
                    let [x, y, z] = src.position_m;
                    format!(
                        "{:?}@[{x:.2},{y:.2},{z:.2}]:{:.1}dB",
                        src.kind, src.level_db
                    )
                })
                .collect();
        }
        // A recorded self-noise bank, used while driving, holds the fans already.
        let self_recorded = driving && self.self_noise_bank.is_some();
        if self.cfg.noise.powered.enabled && !has_recorded && !self_recorded {
            groups.push(self.fans(ctx, rec, info));
        }
        // What is summed so far; `None` stands for silence (the diffuse draw then becomes the
        // sum itself, without a pass over zeros).
        let silence = || vec![vec![0.0f32; frames]; self.n_mics()];
        let mut out = recorded;
        if driving {
            info.ego_db = Some(ctx.ego_db);
            if let (Some(bank), Some(file)) = (&self.self_noise_bank, ctx.self_noise_file) {
                costs.time(Factor::Driving, |_| {
                    let (seg, _) = bank.segment(file, frames, rng);
                    info.self_noise_source = Some(bank.names[file].clone());
                    let acc = out.get_or_insert_with(silence);
                    add_scaled(acc, &normalise_power(seg), db_gain(ctx.ego_db));
                });
            } else {
                let g = costs.time(Factor::Driving, |_| {
                    self.driving(ctx, rec, scene, frames, rng)
                });
                info.self_noise_source = Some("synth".into());
                groups.push(g);
            }
        }
        let fields: Vec<Field> = if groups.is_empty() {
            Vec::new()
        } else {
            vec![self.stationary(scene, groups, frames, costs)?]
        };
        if has_recorded && fields.is_empty() {
            let out = out.unwrap_or_else(silence);
            return Ok((out, false));
        }
        if !has_recorded {
            info.noise_source = "synth".into();
        }
        // The diffuse field (none over a recorded one) with every late field in it, then
        // the early fields.
        let ambient_power = if has_recorded {
            0.0
        } else {
            room_gain * room_gain
        };
        costs.time(Factor::DiffuseNoise, |_| {
            let diffuse = self.diffuse(ctx, scene, frames, ambient_power, &fields, rng);
            let mut out = match out {
                Some(mut acc) => {
                    add_scaled(&mut acc, &diffuse, 1.0);
                    acc
                }
                None => diffuse,
            };
            for f in &fields {
                add_scaled(&mut out, &f.early, 1.0);
            }
            // The mics' self-noise came with the diffuse draw.
            Ok((out, true))
        })
    }

    /// The room's point sources, each its own group at its level re the diffuse field
    /// (`room_gain` keeps the room noise at unit power).
    fn room_sources<'a>(
        &self,
        ctx: &'a RoomContext,
        rec: &Recording,
        room_gain: f64,
    ) -> Vec<Group<'a>> {
        let (seed, idx) = (self.cfg.seed, rec.index as u64);
        ctx.sources
            .iter()
            .enumerate()
            .map(|(j, src)| {
                let j = j as u64;
                Group {
                    members: vec![Member {
                        dry: Dry::Spectrum {
                            spectrum: &src.spectrum,
                            rng: seeded(seed, seeds::SOURCE_SIGNAL, &[idx, j]),
                        },
                        dry_gain: 1.0,
                        at: Mount::Room(src.position_m),
                        rir_seed: Box::new(move |k| derive(seed, seeds::SOURCE_RIR, &[idx, j, k])),
                    }],
                    gain: db_gain(src.level_db) * room_gain,
                    factor: Factor::RoomSources,
                }
            })
            .collect()
    }

    /// The switched-on robot: base fan and head fan, normalised together, at a level drawn
    /// per recording.
    fn fans<'a>(
        &self,
        ctx: &'a RoomContext,
        rec: &Recording,
        info: &mut RecordingInfo,
    ) -> Group<'a> {
        let (seed, idx) = (self.cfg.seed, rec.index as u64);
        let mut prng = seeded(seed, seeds::FAN_SIGNAL, &[idx]);
        let level_db = self.cfg.noise.powered_db.draw(&mut prng);
        info.powered_db = Some(level_db);
        let fan = |fan: u64, spectrum, dry_gain, at| Member {
            dry: Dry::Spectrum {
                spectrum,
                rng: seeded(seed, seeds::FAN_SIGNAL, &[idx, 1 + fan]),
            },
            dry_gain,
            at: Mount::Robot(at),
            rir_seed: Box::new(move |k| derive(seed, seeds::FAN_RIR, &[idx, fan, k])),
        };
        Group {
            members: vec![
                fan(0, &ctx.powered.base, 1.0, BASE_FAN_M),
                fan(
                    1,
                    &ctx.powered.head,
                    db_gain(ctx.powered.head_db),
                    HEAD_FAN_M,
                ),
            ],
            gain: db_gain(level_db),
            factor: Factor::Fans,
        }
    }

    /// The driving noise, synthesised from the robot's speed (the recording's stream `rng`),
    /// at the room's level.
    fn driving(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
        scene: &Scene,
        frames: usize,
        rng: &mut ChaCha8Rng,
    ) -> Group<'static> {
        let (seed, idx) = (self.cfg.seed, rec.index as u64);
        let fs = FS_HZ as f64;
        let speed = scene.robot_speeds(frames, fs);
        Group {
            members: vec![Member {
                dry: Dry::Signal(ctx.ego.render(&speed, fs, rng)),
                dry_gain: 1.0,
                at: Mount::Robot(EGO_SOURCE_M),
                rir_seed: Box::new(move |k| derive(seed, seeds::EGO_RIR, &[idx, k])),
            }],
            gain: db_gain(ctx.ego_db),
            factor: Factor::Driving,
        }
    }

    /// The diffuse room noise at `ambient_power` with `fields`' late fields and the mics'
    /// self-noise (`sensor_db`) drawn in it.
    fn diffuse(
        &self,
        ctx: &RoomContext,
        scene: &Scene,
        frames: usize,
        ambient_power: f64,
        fields: &[Field],
        rng: &mut ChaCha8Rng,
    ) -> Vec<Vec<f32>> {
        let lines: Vec<(f64, Vec<f64>)> = fields.iter().flat_map(|f| f.late_lines()).collect();
        let psd = |f: f64, psd: &mut [f64]| fields.iter().for_each(|x| x.add_late_psd(f, psd));
        let late = LateFields {
            ambient_power,
            white_power: 10f64.powf(self.cfg.noise.sensor_db / 10.0),
            psd: &psd,
            lines: &lines,
        };
        let pos: Vec<[f64; 3]> = scene
            .world_mics_at(0.0)
            .iter()
            .map(|m| m.position_m)
            .collect();
        ctx.ambient
            .render_with(&pos, frames, FS_HZ as f64, self.cfg.c_m_s, &late, rng)
    }
}
