//! Stationary sources — the room's fridge, computer and air vents, the robot's fans — as
//! steady-state fields: the early reflections exact, the reverberation as diffuse noise.
//!
//! A stationary source has been running long before the recording starts, so its field at
//! the mics is the steady state of its signal through the room. Per source and mic the RIR
//! is split at the hybrid transition (50 ms):
//!
//! - **early part** (direct sound and early reflections, ≈ 4,300 samples): convolved exactly,
//!   by overlap-save on 16,384-point FFTs with the signal's spectra summed over the group's
//!   sources before one inverse transform per mic, starting from signal that precedes the
//!   recording (no switch-on transient);
//! - **late part**: the hybrid tail is white noise shaped per octave by the room's decay, so a
//!   stationary signal through it is Gaussian noise of spectrum `S(f) · E|H(f)|²`
//!   ([`LateField`]); it is drawn with the room's diffuse field
//!   ([`AmbientNoise::render_with`](crate::noise::AmbientNoise::render_with)), with the
//!   diffuse-field coherence between mics that a reverberant field has.
//!
//! This replaces convolving a 2.5-s signal with 1.2-s random tails (≈ 9 FFTs of 2·10⁵ points
//! per source and pose). Levels set expected powers (early + late, from the dry spectrum
//! [`Density`] and the RIRs), not the realised power of one draw. While the robot drives,
//! poses change every 2 s with 0.1-s sin² crossfades of the early fields (the weights sum to
//! one); the late field, which hardly depends on where the robot is, uses the poses' mean.

use super::cost::{CostSheet, Factor};
use super::radiate::Mount;
use super::{Renderer, sim_mics};
use crate::config::FS_HZ;
use crate::error::Result;
use crate::noise::{Density, Spectrum};
use rand_chacha::ChaCha8Rng;
use realfft::num_complex::Complex;
use sneak_scenes::Scene;
use sneak_sim::render::real_fft_plans;
use sneak_sim::{LateField, RirSet, RirWorkspace, Source, compute_early_rir_into};

/// Pose blocks while driving (samples at 44.1 kHz): 2 s, joined by 0.1-s crossfades.
const POSE_HOP: usize = 2 * FS_HZ as usize;
const POSE_FADE: usize = FS_HZ as usize / 10;

/// One stationary source of a group.
pub(super) struct Member<'a> {
    /// Its dry spectrum (rendered at unit power).
    pub dry: &'a Spectrum,
    /// Amplitude of its dry signal within the group (before the group's normalisation).
    pub dry_gain: f64,
    /// Where it sits.
    pub at: Mount,
    /// Its dry signal's stream.
    pub rng: ChaCha8Rng,
    /// Seeds pose block k's RIR (randomized images).
    pub rir_seed: Box<dyn Fn(u64) -> u64 + 'a>,
}

/// Stationary sources whose wet power together is set to `gain²` re unit room noise.
pub(super) struct Group<'a> {
    /// The sources.
    pub members: Vec<Member<'a>>,
    /// Amplitude of the group's wet field re unit room noise.
    pub gain: f64,
}

/// The groups' field: early part in time, late part as a description for the diffuse draw.
pub(super) struct Field {
    /// Early field per mic (`frames` samples).
    pub early: Vec<Vec<f32>>,
    /// Per source: its dry density, its squared amplitude re unit room noise, and per mic
    /// its late field (mean over the poses).
    pub late: Vec<(Density, f64, Vec<LateField>)>,
}

impl Field {
    /// Adds the late fields' power per Hz at `f_hz` to `psd[mic]`.
    pub fn add_late_psd(&self, f_hz: f64, psd: &mut [f64]) {
        for (d, c2, fields) in &self.late {
            let bb = c2 * d.broadband(f_hz);
            for (p, l) in psd.iter_mut().zip(fields) {
                *p += bb * l.power_gain(f_hz);
            }
        }
    }

    /// The tones' late fields: (frequency Hz, power per mic).
    pub fn late_lines(&self) -> Vec<(f64, Vec<f64>)> {
        let mut out = Vec::new();
        for (d, c2, fields) in &self.late {
            for &(f, share) in &d.tones {
                out.push((f, fields.iter().map(|l| c2 * share * l.power_gain(f)).collect()));
            }
        }
        out
    }
}

/// The robot poses of a recording: `(first sample, end)` of each block including its fades.
fn pose_spans(frames: usize, moving: bool) -> Vec<(usize, usize)> {
    if !moving {
        return vec![(0, frames)];
    }
    let n = frames.div_ceil(POSE_HOP).max(1);
    (0..n)
        .map(|k| {
            let lo = (k * POSE_HOP).saturating_sub(POSE_FADE / 2);
            let hi = ((k + 1) * POSE_HOP + POSE_FADE / 2).min(frames);
            (lo, hi)
        })
        .collect()
}

/// Weight of pose block `k` of `n` at sample `t`: sin² ramps that sum to one across blocks.
fn pose_weight(k: usize, n: usize, t: usize) -> f64 {
    let ramp = |t0: usize| {
        let x = (t as f64 - t0 as f64 + 0.5) / POSE_FADE as f64;
        match x {
            x if x <= 0.0 => 0.0,
            x if x >= 1.0 => 1.0,
            x => (std::f64::consts::FRAC_PI_2 * x).sin().powi(2),
        }
    };
    let up = if k == 0 {
        1.0
    } else {
        ramp(k * POSE_HOP - POSE_FADE / 2)
    };
    let down = if k + 1 == n {
        1.0
    } else {
        1.0 - ramp((k + 1) * POSE_HOP - POSE_FADE / 2)
    };
    up * down
}

/// One source's RIRs: per pose block, the early RIR spectra per mic and the late fields.
struct Heard {
    spectra: Vec<Vec<Vec<Complex<f32>>>>,
    late: Vec<Vec<LateField>>,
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
        let members: Vec<Member> = groups.into_iter().flat_map(|g| g.members).collect();
        let fs = FS_HZ as f64;
        let n_mics = self.n_mics();
        let spans = pose_spans(frames, !scene.motion.legs.is_empty());
        // Early RIRs per member and pose.
        let mut ws = RirWorkspace::new();
        let mut rirs: Vec<Vec<(RirSet, Vec<LateField>)>> = Vec::with_capacity(members.len());
        for m in &members {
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
                compute_early_rir_into(&mut ws, &room, &src, &mics, &opts, &mut set, &mut late)?;
                per_pose.push((set, late));
            }
            rirs.push(per_pose);
        }
        costs.charge(Factor::Tail, ws.tail_time());
        let early_len = rirs
            .iter()
            .flatten()
            .map(|(s, _)| s.len())
            .max()
            .unwrap_or(1)
            .max(1);
        let nfft = (2 * early_len).next_power_of_two().max(1024);
        let hop = nfft - early_len + 1;
        let (fwd, inv) = real_fft_plans(nfft);
        let mut scratch = vec![Complex::default(); fwd.get_scratch_len().max(inv.get_scratch_len())];
        let mut time = vec![0.0f32; nfft];
        let bins = nfft / 2 + 1;
        let df = fs / nfft as f64;
        let mut heard: Vec<Heard> = rirs
            .into_iter()
            .map(|per_pose| {
                let mut spectra = Vec::with_capacity(per_pose.len());
                let mut late = Vec::with_capacity(per_pose.len());
                for (set, l) in per_pose {
                    let per_mic = set
                        .rirs
                        .iter()
                        .map(|r| {
                            time.iter_mut().for_each(|v| *v = 0.0);
                            time[..r.samples.len()].copy_from_slice(&r.samples);
                            let mut spec = vec![Complex::default(); bins];
                            // Lengths match the plan, so the transform cannot fail.
                            let _ = fwd.process_with_scratch(&mut time, &mut spec, &mut scratch);
                            spec
                        })
                        .collect();
                    spectra.push(per_mic);
                    late.push(l);
                }
                Heard { spectra, late }
            })
            .collect();

        // Expected wet power per member (unit dry power): early + late, mean over mics and
        // poses (weighted by their spans), from the dry density on the FFT's grid.
        let weights: Vec<f64> = spans.iter().map(|(lo, hi)| (hi - lo) as f64).collect();
        let densities: Vec<Density> = members.iter().map(|m| m.dry.density(fs)).collect();
        let powers: Vec<f64> = heard
            .iter()
            .zip(&densities)
            .map(|(h, d)| expected_power(h, d, &weights, df))
            .collect();
        let n_groups = group_of.iter().map(|g| g.0 + 1).max().unwrap_or(0);
        let mut group_power = vec![0.0f64; n_groups];
        for ((m, p), (g, _)) in members.iter().zip(&powers).zip(&group_of) {
            group_power[*g] += m.dry_gain.powi(2) * p;
        }
        let amps: Vec<f64> = members
            .iter()
            .zip(&group_of)
            .map(|(m, &(g, gain))| gain * m.dry_gain / group_power[g].max(1e-300).sqrt())
            .collect();

        // The amplitudes (and the transforms' 1/nfft) go into the RIR spectra.
        for (h, a) in heard.iter_mut().zip(&amps) {
            let a = (a / nfft as f64) as f32;
            h.spectra.iter_mut().flatten().flatten().for_each(|c| *c *= a);
        }

        // Dry signals, starting early_len − 1 samples before the recording.
        let history = early_len - 1;
        let dry: Vec<Vec<f32>> = members
            .into_iter()
            .map(|mut m| m.dry.render(frames + history, fs, &mut m.rng))
            .collect();

        // Overlap-save: output block [t0, t0 + hop) from input [t0, t0 + nfft) of the dry
        // signals (time t0 − history …).
        let mut early = vec![vec![0.0f32; frames]; n_mics];
        let mut x = vec![Complex::default(); bins];
        let mut acc = vec![vec![vec![Complex::default(); bins]; n_mics]; spans.len()];
        let mut t0 = 0;
        while t0 < frames {
            let len = hop.min(frames - t0);
            let active: Vec<usize> = (0..spans.len())
                .filter(|&k| spans[k].0 < t0 + len && spans[k].1 > t0)
                .collect();
            for &k in &active {
                acc[k].iter_mut().flatten().for_each(|v| *v = Complex::default());
            }
            for (signal, h) in dry.iter().zip(&heard) {
                let seg = &signal[t0..(t0 + nfft).min(signal.len())];
                time[..seg.len()].copy_from_slice(seg);
                time[seg.len()..].iter_mut().for_each(|v| *v = 0.0);
                let _ = fwd.process_with_scratch(&mut time, &mut x, &mut scratch);
                for &k in &active {
                    for (acc_m, h_m) in acc[k].iter_mut().zip(&h.spectra[k]) {
                        for ((o, xv), hv) in acc_m.iter_mut().zip(&x).zip(h_m) {
                            *o += *xv * *hv;
                        }
                    }
                }
            }
            for &k in &active {
                for (acc_m, out_m) in acc[k].iter_mut().zip(early.iter_mut()) {
                    acc_m[0].im = 0.0;
                    if let Some(l) = acc_m.last_mut() {
                        l.im = 0.0;
                    }
                    let _ = inv.process_with_scratch(acc_m, &mut time, &mut scratch);
                    let valid = &time[history..history + len];
                    for (i, v) in valid.iter().enumerate() {
                        let w = if spans.len() == 1 {
                            1.0
                        } else {
                            pose_weight(k, spans.len(), t0 + i) as f32
                        };
                        out_m[t0 + i] += w * v;
                    }
                }
            }
            t0 += hop;
        }

        let late = heard
            .into_iter()
            .zip(densities)
            .zip(&amps)
            .map(|((h, d), a)| {
                let fields = (0..n_mics)
                    .map(|m| {
                        let per_pose: Vec<(LateField, f64)> =
                            h.late.iter().zip(&weights).map(|(l, w)| (l[m], *w)).collect();
                        LateField::mean(&per_pose)
                    })
                    .collect();
                (d, a * a, fields)
            })
            .collect();
        Ok(Field { early, late })
    }
}

/// A source's expected wet power for a unit-power dry signal: `Σ_k π_k |H(k)|²` over the
/// early RIRs' bins plus the late field's `Σ π_k E|H_late(f_k)|²`, mean over mics and poses.
fn expected_power(h: &Heard, d: &Density, weights: &[f64], df: f64) -> f64 {
    let bins = h.spectra[0][0].len();
    // The dry signal's power per bin (tones in their nearest bin).
    let mut pi: Vec<f64> = (0..bins).map(|k| d.broadband(k as f64 * df) * df).collect();
    pi[0] = 0.0;
    for &(f, share) in &d.tones {
        let k = ((f / df).round() as usize).min(bins - 1);
        pi[k] += share;
    }
    // The late gains change on an octave scale: evaluated once per 16 bins (≈ 43 Hz).
    const COARSE: usize = 16;
    let coarse: Vec<(f64, f64)> = pi
        .chunks(COARSE)
        .enumerate()
        .map(|(c, ch)| ((c * COARSE) as f64 * df + 0.5 * ch.len() as f64 * df, ch.iter().sum()))
        .collect();
    let total_w: f64 = weights.iter().sum::<f64>().max(1e-300);
    let mut p = 0.0;
    for ((per_mic, late), w) in h.spectra.iter().zip(&h.late).zip(weights) {
        for (spec, l) in per_mic.iter().zip(late) {
            let early: f64 = spec
                .iter()
                .zip(&pi)
                .map(|(c, q)| q * c.norm_sqr() as f64)
                .sum();
            let late: f64 = coarse.iter().map(|(f, q)| q * l.power_gain(*f)).sum();
            p += w / total_w * (early + late) / per_mic.len() as f64;
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_weights_sum_to_one_across_blocks() {
        let frames = 5 * FS_HZ as usize + 123;
        let spans = pose_spans(frames, true);
        assert_eq!(spans.len(), 3);
        for t in (0..frames).step_by(97) {
            let s: f64 = (0..spans.len())
                .filter(|&k| spans[k].0 <= t && t < spans[k].1)
                .map(|k| pose_weight(k, spans.len(), t))
                .sum();
            assert!((s - 1.0).abs() < 1e-9, "t {t}: {s}");
        }
        assert_eq!(pose_spans(frames, false), vec![(0, frames)]);
    }
}
