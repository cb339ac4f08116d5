//! The robot's and the room's noise sources — the room's fridge, computer and air vents, the
//! robot's fans and its driving noise — heard through the room: the early reflections exact,
//! the reverberation as diffuse noise.
//!
//! A stationary source has been running long before the recording starts, so its field at
//! the mics is the steady state of its signal through the room. Per source and mic the RIR
//! is split at the hybrid transition (50 ms):
//!
//! - **early part** (direct sound and early reflections, ≈ 4,300 samples): convolved exactly,
//!   by overlap-save on 16,384- or 32,768-point FFTs (whichever costs less, `Grid::new`)
//!   with the signal's spectra summed over the group's sources before one inverse transform
//!   per mic, starting from signal that precedes the recording (no switch-on transient);
//! - **late part**: the hybrid tail is white noise shaped per octave by the room's decay, so a
//!   stationary signal through it is Gaussian noise of spectrum `S(f) · E|H(f)|²`
//!   ([`LateField`]); it is drawn with the room's diffuse field
//!   ([`AmbientNoise::render_with`](crate::noise::AmbientNoise::render_with)), with the
//!   diffuse-field coherence between mics that a reverberant field has.
//!
//! Every stationary source of a recording (room sources, fans, driving noise) goes through one
//! [`Renderer::stationary`] call: each block's inverse transforms are done once per mic and
//! pose, whatever the number of sources; the cost sheet charges each source's RIRs, dry signal
//! and forward transforms to its factor and splits the shared inverses evenly.
//!
//! This replaces convolving a 2.5-s signal with 1.2-s random tails (≈ 9 FFTs of 2·10⁵ points
//! per source and pose). Levels set expected powers (early + late, from the dry spectrum
//! [`Density`] and the RIRs), not the realised power of one draw. While the robot drives,
//! poses change every 2 s with 0.1-s sin² crossfades of the early fields (the weights sum to
//! one); the late field, which hardly depends on where the robot is, uses the poses' mean.
//!
//! The driving noise follows the robot's speed, so it is not stationary: its early field is
//! exact all the same, its late field takes the recording's mean spectrum (Welch) — the
//! reverberation of the caster clicks is smoothed into a steady hiss at their mean level.
//!
//! Here the sources, the groups and their level; in `grid` the poses and the overlap-save, in
//! `psd` each source's power spectrum.

mod grid;
mod psd;

use super::cost::{CostSheet, Factor};
use super::mount::Mount;
use super::{Renderer, sim_mics};
use crate::config::FS_HZ;
use crate::error::Result;
use crate::noise::Spectrum;
use grid::{EarlyRirs, Grid, Heard, pose_spans};
use psd::Psd;
use psd::measured_psd;
use rand_chacha::ChaCha8Rng;
use sneak_scenes::Scene;
use sneak_sim::{GainPoint, LateField, RirSet, RirWorkspace, Source, compute_early_rir_into};

/// What a source plays.
#[allow(clippy::large_enum_variant)] // a handful per recording, moved once
pub(super) enum Dry<'a> {
    /// A stationary spectrum, rendered here at unit power from `rng`.
    Spectrum {
        /// The spectrum.
        spectrum: &'a Spectrum,
        /// The signal's stream.
        rng: ChaCha8Rng,
    },
    /// A given signal (the driving noise, which follows the robot's speed), scaled here to
    /// unit power; its power spectrum is measured (Welch, on the overlap-save grid).
    Signal(Vec<f32>),
}

/// One stationary source of a group.
pub(super) struct Member<'a> {
    /// What it plays.
    pub dry: Dry<'a>,
    /// Amplitude of its dry signal within the group (before the group's normalisation).
    pub dry_gain: f64,
    /// Where it sits.
    pub at: Mount,
    /// Seeds pose block k's RIR (randomized images).
    pub rir_seed: Box<dyn Fn(u64) -> u64 + 'a>,
}

/// Stationary sources whose wet power together is set to `gain²` re unit room noise.
pub(super) struct Group<'a> {
    /// The sources.
    pub members: Vec<Member<'a>>,
    /// Amplitude of the group's wet field re unit room noise.
    pub gain: f64,
    /// The realism factor its time is charged to.
    pub factor: Factor,
}

/// The groups' field: early part in time, late part as a description for the diffuse draw.
pub(super) struct Field {
    /// Early field per mic (`frames` samples).
    pub early: Vec<Vec<f32>>,
    /// Per source: its dry power spectrum, its squared amplitude re unit room noise, and per
    /// mic its late field (mean over the poses).
    pub late: Vec<(Psd, f64, Vec<LateField>)>,
}

impl Field {
    /// Adds the late fields' power per Hz at `f_hz` to `psd[mic]`.
    pub fn add_late_psd(&self, f_hz: f64, psd: &mut [f64]) {
        let at = GainPoint::new(f_hz);
        for (d, c2, fields) in &self.late {
            let bb = c2 * d.broadband(f_hz);
            for (p, l) in psd.iter_mut().zip(fields) {
                *p += bb * l.power_gain_at(&at);
            }
        }
    }

    /// The tones' late fields: (frequency Hz, power per mic).
    pub fn late_lines(&self) -> Vec<(f64, Vec<f64>)> {
        let mut out = Vec::new();
        for (d, c2, fields) in &self.late {
            for &(f, share) in d.tones() {
                out.push((
                    f,
                    fields
                        .iter()
                        .map(|l| c2 * share * l.power_gain(f))
                        .collect(),
                ));
            }
        }
        out
    }
}

/// A member's dry signal, `history` samples before the recording on (a given signal is
/// scaled to unit power and silent before the recording).
fn dry_signal(m: &mut Member, frames: usize, history: usize) -> Vec<f32> {
    match &mut m.dry {
        Dry::Spectrum { spectrum, rng } => spectrum.render(frames + history, FS_HZ as f64, rng),
        Dry::Signal(x) => {
            let p = x.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / x.len().max(1) as f64;
            let g = if p > 0.0 {
                (1.0 / p.sqrt()) as f32
            } else {
                0.0
            };
            let mut v = vec![0.0f32; history];
            v.extend(x.iter().map(|s| s * g));
            v
        }
    }
}

/// Each member's amplitude: its group's gain over the root of the group's expected wet power
/// (0 for a silent group, e.g. a robot that does not move makes no driving noise).
fn amplitudes(members: &[Member], group_of: &[(usize, f64)], powers: &[f64]) -> Vec<f64> {
    let n_groups = group_of.iter().map(|g| g.0 + 1).max().unwrap_or(0);
    let mut group_power = vec![0.0f64; n_groups];
    for ((m, p), (g, _)) in members.iter().zip(powers).zip(group_of) {
        group_power[*g] += m.dry_gain.powi(2) * p;
    }
    members
        .iter()
        .zip(group_of)
        .map(|(m, &(g, gain))| match group_power[g] {
            p if p > 0.0 => gain * m.dry_gain / p.sqrt(),
            _ => 0.0,
        })
        .collect()
}

impl Renderer {
    /// The steady-state field of groups of stationary sources, each group's wet power set to
    /// its `gain²` re unit room noise (see the module doc); the tails' late fields' time goes
    /// to `costs`' [`Factor::Tail`].
    pub(super) fn stationary(
        &self,
        scene: &Scene,
        groups: Vec<Group>,
        frames: usize,
        costs: &mut CostSheet,
    ) -> Result<Field> {
        let group_of: Vec<(usize, f64)> = groups
            .iter()
            .enumerate()
            .flat_map(|(g, grp)| grp.members.iter().map(move |_| (g, grp.gain)))
            .collect();
        let factors: Vec<Factor> = groups
            .iter()
            .flat_map(|g| g.members.iter().map(|_| g.factor))
            .collect();
        let mut members: Vec<Member> = groups.into_iter().flat_map(|g| g.members).collect();
        let fs = FS_HZ as f64;
        let spans = pose_spans(frames, !scene.motion.legs.is_empty());
        let rirs = self.early_rirs(scene, &members, &factors, &spans, costs)?;
        let early_len = rirs
            .iter()
            .flatten()
            .map(|(s, _)| s.len())
            .max()
            .unwrap_or(1);
        let grid = Grid::new(
            early_len.max(1),
            frames,
            spans.len(),
            members.len(),
            self.n_mics(),
        );
        let mut heard: Vec<Heard> = rirs
            .into_iter()
            .zip(&factors)
            .map(|(p, f)| costs.time(*f, |_| grid.hear(p)))
            .collect();
        let dry: Vec<Vec<f32>> = members
            .iter_mut()
            .zip(&factors)
            .map(|(m, f)| costs.time(*f, |_| dry_signal(m, frames, grid.history)))
            .collect();
        let psds: Vec<Psd> = members
            .iter()
            .zip(&dry)
            .zip(&factors)
            .map(|((m, x), f)| {
                costs.time(*f, |_| match &m.dry {
                    Dry::Spectrum { spectrum, .. } => Psd::Drawn(spectrum.density(fs)),
                    Dry::Signal(_) => measured_psd(&x[grid.history..], grid.nfft, fs, &*grid.fwd),
                })
            })
            .collect();
        // Expected wet power per member (unit dry power), mean over mics and poses weighted
        // by their spans, from the dry power spectrum on the grid.
        let weights: Vec<f64> = spans.iter().map(|(lo, hi)| (hi - lo) as f64).collect();
        let powers: Vec<f64> = heard
            .iter()
            .zip(&psds)
            .zip(&factors)
            .map(|((h, d), f)| {
                costs.time(*f, |_| {
                    expected_power(h, &d.per_bin(grid.bins(), grid.df), &weights, grid.df)
                })
            })
            .collect();
        let amps = amplitudes(&members, &group_of, &powers);
        // The amplitudes (and the transforms' 1/nfft) go into the RIR spectra.
        for (h, a) in heard.iter_mut().zip(&amps) {
            let a = (a / grid.nfft as f64) as f32;
            h.spectra
                .iter_mut()
                .flatten()
                .flatten()
                .for_each(|c| *c *= a);
        }
        let early = grid.overlap_save(&dry, &heard, &spans, frames, self.n_mics(), &factors, costs);
        let late = heard
            .into_iter()
            .zip(psds)
            .zip(&amps)
            .map(|((h, d), a)| {
                let fields = (0..self.n_mics())
                    .map(|m| {
                        let per_pose: Vec<(LateField, f64)> = h
                            .late
                            .iter()
                            .zip(&weights)
                            .map(|(l, w)| (l[m], *w))
                            .collect();
                        LateField::mean(&per_pose)
                    })
                    .collect();
                (d, a * a, fields)
            })
            .collect();
        Ok(Field { early, late })
    }

    /// Each member's early RIR set and late fields at each pose block's centre.
    fn early_rirs(
        &self,
        scene: &Scene,
        members: &[Member],
        factors: &[Factor],
        spans: &[(usize, usize)],
        costs: &mut CostSheet,
    ) -> Result<EarlyRirs> {
        let mut ws = RirWorkspace::new();
        let mut rirs = Vec::with_capacity(members.len());
        for (m, f) in members.iter().zip(factors) {
            let per_pose = costs.time(*f, |costs| {
                let tails_before = ws.tail_time();
                let out = self.member_rirs(scene, m, spans, &mut ws);
                costs.charge(Factor::Tail, ws.tail_time() - tails_before);
                out
            })?;
            rirs.push(per_pose);
        }
        Ok(rirs)
    }

    /// One member's early RIR set and late fields per pose block.
    fn member_rirs(
        &self,
        scene: &Scene,
        m: &Member,
        spans: &[(usize, usize)],
        ws: &mut RirWorkspace,
    ) -> Result<Vec<(RirSet, Vec<LateField>)>> {
        let fs = FS_HZ as f64;
        let mut per_pose = Vec::with_capacity(spans.len());
        for (k, &(lo, hi)) in spans.iter().enumerate() {
            let centre_s = ((lo + hi) as f64 / 2.0) / fs;
            let pose = scene.robot_pose_at(centre_s);
            let room = m.at.room(scene, pose);
            let opts = self.rir_options(&room, (m.rir_seed)(k as u64));
            let src = Source::omni(m.at.world(pose));
            let mut set = RirSet {
                fs_hz: fs,
                rirs: Vec::new(),
            };
            let mut late = Vec::new();
            let mics = sim_mics(scene, centre_s);
            compute_early_rir_into(ws, &room, &src, &mics, &opts, &mut set, &mut late)?;
            per_pose.push((set, late));
        }
        Ok(per_pose)
    }
}

/// A source's expected wet power for a unit-power dry signal: `Σ_k π_k |H(k)|²` over the
/// early RIRs' bins plus the late field's `Σ π_k E|H_late(f_k)|²`, mean over mics and poses.
fn expected_power(h: &Heard, pi: &[f64], weights: &[f64], df: f64) -> f64 {
    // The late gains change on an octave scale: evaluated once per 16 bins (≈ 43 Hz).
    const COARSE: usize = 16;
    let coarse: Vec<(f64, f64)> = pi
        .chunks(COARSE)
        .enumerate()
        .map(|(c, ch)| {
            (
                (c * COARSE) as f64 * df + 0.5 * ch.len() as f64 * df,
                ch.iter().sum(),
            )
        })
        .collect();
    let points: Vec<GainPoint> = coarse.iter().map(|(f, _)| GainPoint::new(*f)).collect();
    let total_w: f64 = weights.iter().sum::<f64>().max(1e-300);
    let mut p = 0.0;
    for ((per_mic, late), w) in h.spectra.iter().zip(&h.late).zip(weights) {
        for (spec, l) in per_mic.iter().zip(late) {
            let early: f64 = spec
                .iter()
                .zip(pi)
                .map(|(c, q)| q * c.norm_sqr() as f64)
                .sum();
            let late: f64 = coarse
                .iter()
                .zip(&points)
                .map(|((_, q), at)| q * l.power_gain_at(at))
                .sum();
            p += w / total_w * (early + late) / per_mic.len() as f64;
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::GenConfig;
    use crate::dataset::RobotState;
    use crate::plan::{RecordingKind, plan};
    use crate::render::ROOM_NOISE_RMS;

    #[test]
    fn an_empty_recordings_power_is_the_room_noise_plus_the_drawn_robot_levels() {
        // Room noise has unit power; the fans add 10^(powered_db/10), driving adds
        // 10^(ego_db/10): levels are expected powers, so a 2.5-s draw lands within ~25 %.
        let cfg = GenConfig {
            rooms: 2,
            minutes: 0.2,
            ..GenConfig::default()
        };
        let r = Renderer::new(&cfg).unwrap();
        let mut checked = [0, 0];
        for rec in plan(&cfg)
            .iter()
            .filter(|r| matches!(r.kind, RecordingKind::Empty { .. }))
        {
            let out = r.render(rec).unwrap();
            // (The per-mic gains are within a few % of 1.)
            let p: f64 = out
                .audio
                .iter()
                .flatten()
                .map(|v| (*v as f64).powi(2))
                .sum::<f64>()
                / out.audio.iter().map(Vec::len).sum::<usize>() as f64
                / (ROOM_NOISE_RMS * ROOM_NOISE_RMS);
            let db = |d: Option<f64>| d.map_or(0.0, |d| 10f64.powf(d / 10.0));
            let expected = 1.0 + db(out.info.powered_db) + db(out.info.ego_db) + 1e-4;
            assert!(
                (0.75..1.33).contains(&(p / expected)),
                "{:?}: power {p:.2}, expected {expected:.2}",
                rec.kind
            );
            println!("{:?}: power {p:.2} re expected {expected:.2}", rec.kind);
            checked[(rec.kind.robot() == RobotState::Dynamic) as usize] += 1;
        }
        assert!(
            checked[0] > 0 && checked[1] > 0,
            "both robot states checked: {checked:?}"
        );
    }
}
