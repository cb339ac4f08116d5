//! The person in a recording: each footstep's dry sound (the footstep source, from the
//! step's own stream `step_rng(seed, recording, step)`), heard through an RIR computed for the
//! robot's pose and the mics at its onset, summed, then scaled to the drawn person-to-noise
//! ratio against unit room noise.

use super::cost::{CostSheet, Factor};
use super::{Renderer, RoomContext, mean_power, sim_mics};
use crate::config::FS_HZ;
use crate::dataset::record::{RecordingInfo, StepInfo};
use crate::error::Result;
use crate::plan::{Recording, RecordingKind};
use crate::seeds::{self, derive};
use rand_chacha::ChaCha8Rng;
use sneak_footsteps::Walk;
use sneak_footsteps::sound::step_rng;
use sneak_scenes::Scene;
use sneak_sim::render::{Event, render_events};
use sneak_sim::{RirSet, RirWorkspace, Source, compute_rir_into};

impl Renderer {
    /// The person's audio (one channel per mic, the recording's length) at its drawn PNR; fills
    /// `info`'s footsteps, PNR, participant, floor and shoe. `rng` is the recording's stream.
    /// Silence (zeros) for a recording that is not a person's.
    #[allow(clippy::too_many_arguments)] // the recording's inputs, its outputs and the cost sheet
    pub(super) fn person(
        &self,
        ctx: &RoomContext,
        rec: &Recording,
        scene: &Scene,
        walk: &Walk,
        info: &mut RecordingInfo,
        rng: &mut ChaCha8Rng,
        costs: &mut CostSheet,
    ) -> Result<Vec<Vec<f32>>> {
        let cfg = &self.cfg;
        let fs = FS_HZ as f64;
        let frames = (rec.length_s * fs).round() as usize;
        let RecordingKind::Person { style, .. } = rec.kind else {
            return Ok(vec![vec![0.0f32; frames]; self.n_mics()]);
        };
        let idx = rec.index as u64;
        let pidx = rec.participant.unwrap_or(0) % ctx.participants.len().max(1);
        let (pid, shoe) = ctx.participants[pidx].clone();
        let mut ws = RirWorkspace::new();
        let mut events = Vec::with_capacity(walk.footsteps.len());
        for (i, step) in walk.footsteps.iter().enumerate() {
            let signal = costs.time(Factor::StepSound, |_| {
                let mut step_rng = step_rng(cfg.seed, idx, i as u64);
                self.steps.step(style, ctx.floor, shoe, &mut step_rng)
            });
            let rirs = costs.time(Factor::StepImages, |costs| -> Result<RirSet> {
                let room = scene.sim_room(scene.robot_pose_at(step.onset_s));
                let mics = sim_mics(scene, step.onset_s);
                let rir_seed = derive(cfg.seed, seeds::STEP_RIR, &[idx, i as u64]);
                let opts = self.rir_options(&room, rir_seed);
                let [x, y, z] = step.position_m;
                let source = Source::omni([x, y, z.max(0.01)]);
                let mut rirs = RirSet {
                    fs_hz: fs,
                    rirs: Vec::new(),
                };
                let tail_before = ws.tail_time();
                compute_rir_into(&mut ws, &room, &source, &mics, &opts, &mut rirs)?;
                costs.charge(Factor::Tail, ws.tail_time() - tail_before);
                Ok(rirs)
            })?;
            info.footsteps.push(StepInfo {
                onset_s: step.onset_s,
                position_m: step.position_m,
                dry_peak: signal.iter().fold(0.0f32, |m, v| m.max(v.abs())),
            });
            events.push(Event {
                onset: (step.onset_s * fs).round() as usize,
                signal,
                rirs,
            });
        }
        let mut audio = costs.time(Factor::StepConvolution, |_| {
            render_events(&events, self.n_mics(), frames)
        })?;
        let p_person = mean_power(&audio);
        let pnr_db = cfg.noise.pnr_db.get(style).draw(rng);
        let gain = if p_person > 0.0 {
            (10f64.powf(pnr_db / 10.0) / p_person).sqrt()
        } else {
            0.0
        };
        for ch in audio.iter_mut() {
            ch.iter_mut().for_each(|v| *v = (*v as f64 * gain) as f32);
        }
        info.pnr_db = Some(pnr_db);
        info.participant = Some(pid);
        info.floor = Some(ctx.floor);
        info.shoe = Some(shoe);
        Ok(audio)
    }
}
