//! The sound that is not the person: the room's noise and the robot's own.
//!
//! - **Room noise** (the reference of every level): a recorded segment when a noise bank is
//!   given, else the diffuse field plus the room's directional point sources, each radiated
//!   through the room's RIRs at its drawn power re the diffuse field; unit mean power in all.
//! - **Robot noise**: the switched-on robot's fans and electronics (static and dynamic) at a
//!   level drawn per recording, plus, while driving, the driving noise at the room's level. A
//!   recorded self-noise bank (robot driving in an empty room: its fans are in it) replaces
//!   both while driving.

use super::cost::{CostSheet, Factor};
use super::radiate::Mount;
use super::{EGO_SOURCE_M, Renderer, RoomContext, mean_power, normalise_power};
use crate::config::FS_HZ;
use crate::dataset::RobotState;
use crate::dataset::record::RecordingInfo;
use crate::error::Result;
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
    /// The room noise of a recording, unit mean power (see the module doc).
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn room_noise(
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
        let mut room = costs.time(Factor::DiffuseNoise, |_| {
            let pos: Vec<[f64; 3]> = scene
                .world_mics_at(0.0)
                .iter()
                .map(|m| m.position_m)
                .collect();
            ctx.ambient.render(&pos, frames, fs, cfg.c_m_s, rng)
        });
        if ctx.sources.is_empty() {
            return Ok(room);
        }
        let idx = rec.index as u64;
        costs.time(Factor::RoomSources, |costs| -> Result<()> {
            let mut srng = seeded(cfg.seed, seeds::SOURCE_SIGNAL, &[idx]);
            for (j, src) in ctx.sources.iter().enumerate() {
                let dry = src.spectrum.render(frames, fs, &mut srng);
                let rir_seed = |k| derive(cfg.seed, seeds::SOURCE_RIR, &[idx, j as u64, k]);
                let at = Mount::Room(src.position_m);
                let wet = self.radiate(scene, &dry, at, &rir_seed, costs)?;
                // Level is power at the mics re the diffuse field (unit power before the sum).
                add_scaled(&mut room, &normalise_power(wet), db_gain(src.level_db));
                info.room_sources.push(format!(
                    "{:?}@[{:.2},{:.2},{:.2}]:{:.1}dB",
                    src.kind, src.position_m[0], src.position_m[1], src.position_m[2], src.level_db
                ));
            }
            Ok(())
        })?;
        Ok(normalise_power(room))
    }

    /// The robot's own noise re unit room noise (see the module doc); zeros when silent.
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn robot_noise(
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
        let driving = rec.kind.robot() == RobotState::Dynamic;
        if let (true, Some(bank), Some(file)) =
            (driving, &self.self_noise_bank, ctx.self_noise_file)
        {
            costs.time(Factor::Driving, |_| {
                let (seg, _) = bank.segment(file, frames, rng);
                info.self_noise_source = Some(bank.names[file].clone());
                info.ego_db = Some(ctx.ego_db);
                add_scaled(&mut out, &normalise_power(seg), db_gain(ctx.ego_db));
            });
            return Ok(out);
        }
        // Recorded empty-room noise was made on the robot: its fans are in it already.
        if cfg.noise.powered.enabled && self.noise_bank.is_none() {
            let fans = Instant::now();
            let tails_before = costs.get(Factor::Tail);
            let mut prng = seeded(cfg.seed, seeds::FAN_SIGNAL, &[idx]);
            let level_db = cfg.noise.powered_db.draw(&mut prng);
            let base = ctx.powered.base.render(frames, fs, &mut prng);
            let mut head = ctx.powered.head.render(frames, fs, &mut prng);
            let g = db_gain(ctx.powered.head_db) as f32;
            head.iter_mut().for_each(|v| *v *= g);
            let fan_seed = |fan: u64| move |k| derive(cfg.seed, seeds::FAN_RIR, &[idx, fan, k]);
            let (base_at, head_at) = (Mount::Robot(BASE_FAN_M), Mount::Robot(HEAD_FAN_M));
            let mut wet = self.radiate(scene, &base, base_at, &fan_seed(0), costs)?;
            let head_wet = self.radiate(scene, &head, head_at, &fan_seed(1), costs)?;
            add_scaled(&mut wet, &head_wet, 1.0);
            add_scaled(&mut out, &normalise_power(wet), db_gain(level_db));
            info.powered_db = Some(level_db);
            let tails = costs.get(Factor::Tail) - tails_before;
            costs.charge(Factor::Fans, fans.elapsed().saturating_sub(tails));
        }
        if driving {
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
        }
        Ok(out)
    }
}
