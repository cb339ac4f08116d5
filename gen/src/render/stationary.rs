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

use super::cost::{CostSheet, Factor};
use super::mount::Mount;
use super::{Renderer, sim_mics};
use crate::config::FS_HZ;
use crate::error::Result;
use crate::noise::spectrum::LogKnots;
use crate::noise::{Density, Spectrum};
use rand_chacha::ChaCha8Rng;
use realfft::num_complex::Complex;
use sneak_scenes::Scene;
use sneak_sim::render::real_fft_plans;
use sneak_sim::{GainPoint, LateField, RirSet, RirWorkspace, Source, compute_early_rir_into};

/// Pose blocks while driving (samples at 44.1 kHz): 2 s, joined by 0.1-s crossfades.
const POSE_HOP: usize = 2 * FS_HZ as usize;
const POSE_FADE: usize = FS_HZ as usize / 10;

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

/// A source's power spectrum at unit power: drawn ([`Density`]) or measured.
pub(super) enum Psd {
    /// A [`Spectrum`]'s density.
    Drawn(Density),
    /// Power per bin of spacing `df` (Hz), summing to 1.
    Measured { per_bin: Vec<f64>, df: f64 },
}

impl Psd {
    /// The broadband power per Hz at `f_hz`.
    fn broadband(&self, f_hz: f64) -> f64 {
        match self {
            Psd::Drawn(d) => d.broadband(f_hz),
            Psd::Measured { per_bin, df } => {
                let k = ((f_hz / df).round() as usize).min(per_bin.len().saturating_sub(1));
                per_bin.get(k).copied().unwrap_or(0.0) / df
            }
        }
    }

    /// Lines: (frequency Hz, share of the power).
    fn tones(&self) -> &[(f64, f64)] {
        match self {
            Psd::Drawn(d) => &d.tones,
            Psd::Measured { .. } => &[],
        }
    }

    /// Power per bin of an `nfft`-point grid at `fs` (lines in their nearest bin).
    fn per_bin(&self, bins: usize, df: f64) -> Vec<f64> {
        if let Psd::Measured { per_bin, df: d } = self
            && *d == df
            && per_bin.len() == bins
        {
            return per_bin.clone();
        }
        // Every bin across the 20-Hz high-pass, then from knots 1/128 octave apart.
        let exact_below = (40.0 / df) as usize;
        let mut knots = LogKnots::new(|f| self.broadband(f), exact_below.max(1) as f64 * df);
        let mut pi: Vec<f64> = (0..bins)
            .map(|k| {
                let f = k as f64 * df;
                df * if k < exact_below {
                    self.broadband(f)
                } else {
                    knots.at(f)
                }
            })
            .collect();
        pi[0] = 0.0;
        for &(f, share) in self.tones() {
            let k = ((f / df).round() as usize).min(bins - 1);
            pi[k] += share;
        }
        pi
    }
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

/// Per source and pose block: the early RIR set and the late fields per mic.
type EarlyRirs = Vec<Vec<(RirSet, Vec<LateField>)>>;

/// One source's RIRs: per pose block, the early RIR spectra per mic and the late fields.
struct Heard {
    spectra: Vec<Vec<Vec<Complex<f32>>>>,
    late: Vec<Vec<LateField>>,
}

/// The overlap-save grid: FFT length, hop and the plans.
struct Grid {
    nfft: usize,
    /// Output samples per block: `nfft − early_len + 1`.
    hop: usize,
    /// Input samples before each output block: `early_len − 1`.
    history: usize,
    df: f64,
    fwd: std::sync::Arc<dyn realfft::RealToComplex<f32>>,
    inv: std::sync::Arc<dyn realfft::ComplexToReal<f32>>,
}

impl Grid {
    /// The grid for RIRs of up to `early_len` samples, `frames` of output, `poses` pose
    /// blocks, `sources` sources and `mics` mics: the power of two from 2 to 8 × early_len that
    /// costs the fewest butterflies. Every pose's RIRs are transformed once (`poses · sources
    /// · mics` transforms), every block once per source and mic (`(sources + mics)` per
    /// block of `nfft − early_len + 1` samples); a transform costs ∝ nfft · log₂ nfft. A
    /// standing robot's minute wants 4 × (32,768 points for the 4,300-sample early RIRs), a
    /// driving robot's 2-s poses 2 ×.
    fn new(early_len: usize, frames: usize, poses: usize, sources: usize, mics: usize) -> Grid {
        let cost = |nfft: usize| {
            let hop = (nfft - early_len + 1) as f64;
            let transforms = (poses * sources * mics) as f64
                + (frames as f64 / hop).ceil() * (sources + mics) as f64;
            transforms * nfft as f64 * (nfft as f64).log2()
        };
        let smallest = (2 * early_len).next_power_of_two().max(1024);
        let nfft = [smallest, 2 * smallest, 4 * smallest]
            .into_iter()
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
            .unwrap_or(smallest);
        let (fwd, inv) = real_fft_plans(nfft);
        Grid {
            nfft,
            hop: nfft - early_len + 1,
            history: early_len - 1,
            df: FS_HZ as f64 / nfft as f64,
            fwd,
            inv,
        }
    }

    fn bins(&self) -> usize {
        self.nfft / 2 + 1
    }

    /// The spectrum of `x` zero-padded to `nfft` into `spec` (`time` and `scratch` reused).
    fn spectrum(
        &self,
        x: &[f32],
        time: &mut [f32],
        spec: &mut [Complex<f32>],
        scratch: &mut [Complex<f32>],
    ) {
        time[..x.len()].copy_from_slice(x);
        time[x.len()..].iter_mut().for_each(|v| *v = 0.0);
        // Lengths match the plan, so the transform cannot fail.
        let _ = self.fwd.process_with_scratch(time, spec, scratch);
    }

    fn scratch(&self) -> Vec<Complex<f32>> {
        let n = self.fwd.get_scratch_len().max(self.inv.get_scratch_len());
        vec![Complex::default(); n]
    }

    /// Per pose, the early RIRs' spectra (per mic) and the late fields.
    fn hear(&self, per_pose: Vec<(RirSet, Vec<LateField>)>) -> Heard {
        let (mut time, mut scratch) = (vec![0.0f32; self.nfft], self.scratch());
        let (spectra, late) = per_pose
            .into_iter()
            .map(|(set, l)| {
                let per_mic = set
                    .rirs
                    .iter()
                    .map(|r| {
                        let mut spec = vec![Complex::default(); self.bins()];
                        self.spectrum(&r.samples, &mut time, &mut spec, &mut scratch);
                        spec
                    })
                    .collect();
                (per_mic, l)
            })
            .unzip();
        Heard { spectra, late }
    }

    /// Σ over sources of `dry * early RIR` per mic, `frames` samples: output block [t0, t0 + hop)
    /// from input [t0, t0 + nfft) of the dry signals (time t0 − history …), each pose's field
    /// weighted by its crossfade. `heard`'s spectra carry the amplitudes and the 1/nfft.
    ///
    /// The forward transforms are charged to each source's factor in `factors`; the inverse
    /// ones, shared by every source, are split evenly among the sources.
    #[allow(clippy::too_many_arguments)] // the signals, their RIRs, the grid's spans, the costs
    fn overlap_save(
        &self,
        dry: &[Vec<f32>],
        heard: &[Heard],
        spans: &[(usize, usize)],
        frames: usize,
        n_mics: usize,
        factors: &[Factor],
        costs: &mut CostSheet,
    ) -> Vec<Vec<f32>> {
        let mut forward = vec![std::time::Duration::ZERO; dry.len()];
        let mut shared = std::time::Duration::ZERO;
        let bins = self.bins();
        let (mut time, mut scratch) = (vec![0.0f32; self.nfft], self.scratch());
        let mut early = vec![vec![0.0f32; frames]; n_mics];
        let mut x = vec![Complex::default(); bins];
        let mut fade: Vec<f32> = Vec::with_capacity(self.hop);
        // One accumulator per pose active in the block (one, or two across a crossfade).
        let mut acc: Vec<Vec<Vec<Complex<f32>>>> = Vec::new();
        let mut t0 = 0;
        while t0 < frames {
            let len = self.hop.min(frames - t0);
            let active: Vec<usize> = (0..spans.len())
                .filter(|&k| spans[k].0 < t0 + len && spans[k].1 > t0)
                .collect();
            let start = std::time::Instant::now();
            if acc.len() < active.len() {
                acc.resize_with(active.len(), || {
                    vec![vec![Complex::default(); bins]; n_mics]
                });
            }
            for slot in &mut acc[..active.len()] {
                slot.iter_mut()
                    .flatten()
                    .for_each(|v| *v = Complex::default());
            }
            shared += start.elapsed();
            for ((signal, h), spent) in dry.iter().zip(heard).zip(forward.iter_mut()) {
                let start = std::time::Instant::now();
                let seg = &signal[t0..(t0 + self.nfft).min(signal.len())];
                self.spectrum(seg, &mut time, &mut x, &mut scratch);
                for (slot, &k) in acc.iter_mut().zip(&active) {
                    for (acc_m, h_m) in slot.iter_mut().zip(&h.spectra[k]) {
                        for ((o, xv), hv) in acc_m.iter_mut().zip(&x).zip(h_m) {
                            *o += *xv * *hv;
                        }
                    }
                }
                *spent += start.elapsed();
            }
            let start = std::time::Instant::now();
            for (slot, &k) in acc.iter_mut().zip(&active) {
                // The pose's crossfade over the block, the same for every mic.
                if spans.len() > 1 {
                    fade.clear();
                    fade.extend((t0..t0 + len).map(|t| pose_weight(k, spans.len(), t) as f32));
                }
                for (acc_m, out_m) in slot.iter_mut().zip(early.iter_mut()) {
                    // realfft wants exactly real DC and Nyquist bins.
                    acc_m[0].im = 0.0;
                    if let Some(l) = acc_m.last_mut() {
                        l.im = 0.0;
                    }
                    let _ = self
                        .inv
                        .process_with_scratch(acc_m, &mut time, &mut scratch);
                    let valid = &time[self.history..self.history + len];
                    let out = &mut out_m[t0..t0 + len];
                    if spans.len() == 1 {
                        out.iter_mut().zip(valid).for_each(|(o, v)| *o += v);
                    } else {
                        for ((o, v), w) in out.iter_mut().zip(valid).zip(&fade) {
                            *o += w * v;
                        }
                    }
                }
            }
            shared += start.elapsed();
            t0 += self.hop;
        }
        let share = shared / dry.len().max(1) as u32;
        for (f, d) in factors.iter().zip(forward) {
            costs.charge(*f, d + share);
        }
        early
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

/// The power per bin of `x` on an `nfft`-point grid (Welch: Hann-windowed halves-overlapping
/// segments, averaged), normalised to sum to 1: a signal's shape for its late field.
fn measured_psd(x: &[f32], nfft: usize, fs: f64, fwd: &dyn realfft::RealToComplex<f32>) -> Psd {
    let bins = nfft / 2 + 1;
    let df = fs / nfft as f64;
    let mut acc = vec![0.0f64; bins];
    let window: Vec<f32> = (0..nfft)
        .map(|i| (0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / nfft as f64).cos()) as f32)
        .collect();
    let (mut time, mut spec) = (vec![0.0f32; nfft], vec![Complex::default(); bins]);
    let mut scratch = vec![Complex::default(); fwd.get_scratch_len()];
    let mut start = 0;
    loop {
        let seg = &x[start.min(x.len())..(start + nfft).min(x.len())];
        for (i, t) in time.iter_mut().enumerate() {
            *t = seg.get(i).map_or(0.0, |v| v * window[i]);
        }
        let _ = fwd.process_with_scratch(&mut time, &mut spec, &mut scratch);
        acc.iter_mut()
            .zip(&spec)
            .for_each(|(a, c)| *a += c.norm_sqr() as f64);
        start += nfft / 2;
        if start + nfft / 2 >= x.len() {
            break;
        }
    }
    acc[0] = 0.0;
    let total: f64 = acc.iter().sum::<f64>().max(1e-300);
    acc.iter_mut().for_each(|a| *a /= total);
    Psd::Measured { per_bin: acc, df }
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
