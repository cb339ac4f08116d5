//! The diffuse tail of a hybrid RIR ([`crate::Hybrid`]): past the transition time the image
//! sum is replaced by band-limited noise with the room's statistical decay.
//!
//! Per mic and band b, the tail is `√(k · E_b(t)) · w(t)`: `E_b` the energy decay of the
//! room's statistical model ([`DecayMoments`], seen through the mic's pattern), `w` a fixed,
//! unit-power noise sequence per mic ([`TailNoise`]) started at a seeded offset, and `k` a level
//! calibration that matches the exact images' variance over the 20 ms before the transition
//! (the lattice's pulses are not a Poisson train: room modes make the low end cluster). The
//! mean level of the pulse train, 4π A p p_s c r / (V fs) per metre of path r, is added in the
//! lowest band (it is smooth, ≪ 125 Hz).

use crate::band::{AIR_ATTENUATION_20C, N_BANDS};
use crate::details::cache::SharedCache;
use crate::details::crossover::band_weights;
use crate::details::hpf;
use crate::details::tail::{DecayMoments, MicDecay, MicDecays};
use crate::details::tail_noise::TailNoise;
use crate::mic::Mic;
use crate::options::HighPass;
use crate::options::RirOptions;
use crate::rir::Rir;
use crate::room::Room;
use crate::source::Source;
use std::sync::Arc;

/// What one call's tails share across its mics: the decay model, the seed, where the tail
/// starts and the source's scale factors.
pub(crate) struct TailPlan {
    moments: Arc<DecayMoments>,
    seed: u64,
    /// First tail sample (the transition, rounded up).
    start: usize,
    /// Lanes (1 or 8) of the image buffers and the convention's delay (samples).
    lanes: usize,
    delay: f64,
    /// 4π c / (V fs) × the source's diffuse energy gain.
    tail_scale: f64,
    /// 4π c / (V fs) × the source's pattern p: mean pulse level per metre of path.
    mean_scale: f64,
}

impl TailPlan {
    /// The plan for `room` and `opts`; `images` = (transition sample, image lanes, delay).
    pub(crate) fn new(
        room: &Room,
        source: &Source,
        opts: &RirOptions,
        (t_end, lanes, delay): (f64, usize, f64),
        freq_dep: bool,
        seed: u64,
    ) -> TailPlan {
        let n = opts.n_samples();
        let refl: [[f64; N_BANDS]; 6] =
            std::array::from_fn(|w| room.walls[w].bands().map(|a| 1.0 - a).0);
        let air = if opts.air_absorption {
            AIR_ATTENUATION_20C.0
        } else {
            [0.0; N_BANDS]
        };
        let start = (t_end.ceil().max(0.0) as usize).min(n);
        // The model also covers a 20 ms calibration window before the transition.
        let wstart = start.saturating_sub((0.02 * opts.fs_hz) as usize);
        let bands = if freq_dep { N_BANDS } else { 1 };
        let key: Vec<u64> = room
            .size_m
            .iter()
            .chain(refl.iter().flatten())
            .chain(air.iter())
            .chain([opts.c_m_s, opts.fs_hz].iter())
            .map(|v| v.to_bits())
            .chain([wstart as u64, n as u64, bands as u64])
            .collect();
        let moments = shared_decay(key, || {
            DecayMoments::new(
                room.size_m,
                &refl,
                &air,
                opts.c_m_s,
                opts.fs_hz,
                wstart,
                n,
                bands,
            )
        });
        let src_gain = source
            .unit_look()
            .map_or(1.0, |(d, _)| d.diffuse_energy_gain());
        let src_p = source.unit_look().map_or(1.0, |(d, _)| d.p);
        let per_metre = 4.0 * std::f64::consts::PI * opts.c_m_s / (room.volume() * opts.fs_hz);
        TailPlan {
            moments,
            seed,
            start,
            lanes,
            delay,
            tail_scale: per_metre * src_gain,
            mean_scale: per_metre * src_p,
        }
    }

    /// Per band, the factor that puts the tail's energy per sample at `scale · k · E_b(t)`:
    /// k matches the images' variance about their mean over the 20 ms before the
    /// transition (1 where that window is too short to tell).
    fn calibration(
        &self,
        direct_delay: f64,
        mic: &Mic,
        decay: &MicDecay,
        buf: &[f32],
        opts: &RirOptions,
    ) -> Vec<f64> {
        let (tm, start, lanes) = (&*self.moments, self.start, self.lanes);
        let (scale, mscale) = self.scales(mic, opts);
        let fs_over_c = opts.fs_hz / opts.c_m_s;
        let r_of = |i: usize| ((i as f64 - self.delay) / fs_over_c).max(0.0);
        let direct_end = (direct_delay + opts.fd_taps as f64 / 2.0 + 1.0) as usize;
        let w0 = tm.start().max(direct_end);
        (0..tm.bands())
            .map(|b| {
                let mean = |i: usize| mscale * r_of(i) * tm.mean_decay(i, b);
                let (mut vi, mut vm) = (0.0, 0.0);
                for i in w0..start {
                    vi += (buf[i * lanes + b] as f64 - mean(i)).powi(2);
                    vm += scale * decay.energy(i, b);
                }
                if start >= w0 + 64 && vm > 0.0 && vi > 0.0 {
                    (vi / vm).clamp(0.25, 8.0)
                } else {
                    1.0
                }
            })
            .collect()
    }

    /// The tail's energy scale and the pulse train's mean level per metre, for `mic`.
    fn scales(&self, mic: &Mic, opts: &RirOptions) -> (f64, f64) {
        let amp0 = opts.convention.amplitude();
        let scale = self.tail_scale * (amp0 * mic.gain).powi(2);
        let mscale = self.mean_scale * amp0 * mic.gain * mic.directivity.p;
        (scale, mscale)
    }

    /// What mic `m`'s tail would carry, without drawing it: see [`LateField`].
    pub(crate) fn late_field(
        &self,
        rir: &Rir,
        mic: &Mic,
        buf: &[f32],
        opts: &RirOptions,
        decays: &mut MicDecays,
    ) -> LateField {
        let tm = &*self.moments;
        let decay = decays.get(&self.moments, mic.directivity.p, &mic.look());
        let k = self.calibration(rir.direct_delay_samples, mic, &decay, buf, opts);
        let (scale, _) = self.scales(mic, opts);
        let mut gram = [[0.0; N_BANDS]; N_BANDS];
        // Envelopes are linear between the decay model's 64-sample grid points; summing
        // the grid points (ends halved) times the spacing is the trapezoid rule.
        let step = 64;
        let n_points = (tm.end().saturating_sub(self.start)).div_ceil(step);
        let bands = tm.bands();
        let mut sd = [0.0f64; N_BANDS];
        for q in 0..n_points {
            let i = self.start + q * step;
            let w = if q == 0 || q + 1 == n_points {
                0.5
            } else {
                1.0
            };
            let span = (step as f64 * w).min((tm.end() - i) as f64);
            // σ_b(t): the band's amplitude envelope; Σ_t σ_a σ_b over the grid.
            for (b, v) in sd.iter_mut().enumerate().take(bands) {
                *v = (k[b] * scale * decay.energy(i, b)).max(0.0).sqrt();
            }
            for a in 0..bands {
                let sa = span * sd[a];
                for b in a..bands {
                    gram[a][b] += sa * sd[b];
                }
            }
        }
        let gram = std::array::from_fn(|a| std::array::from_fn(|b| gram[a.min(b)][a.max(b)]));
        LateField {
            banded: tm.bands() > 1,
            gram,
            high_pass_fs: (opts.high_pass == HighPass::AllenBerkley).then_some(opts.fs_hz),
        }
    }

    /// Adds mic `m`'s tail to `rir` (whose image part is in place), calibrated on its image
    /// buffer `buf`.
    #[allow(clippy::too_many_arguments)] // one mic's tail: its RIR, inputs and the workspace's envelopes
    pub(crate) fn add(
        &self,
        rir: &mut Rir,
        m: usize,
        mic: &Mic,
        buf: &[f32],
        opts: &RirOptions,
        decays: &mut MicDecays,
    ) {
        let (tm, start) = (&*self.moments, self.start);
        let n = rir.samples.len();
        let fs_over_c = opts.fs_hz / opts.c_m_s;
        let r_of = |i: usize| ((i as f64 - self.delay) / fs_over_c).max(0.0);
        let decay = decays.get(&self.moments, mic.directivity.p, &mic.look());
        let (scale, mscale) = self.scales(mic, opts);
        let calibration = self.calibration(rir.direct_delay_samples, mic, &decay, buf, opts);
        let bank = TailNoise::shared(opts.fs_hz, n, m);
        let offset = bank.offset(self.seed, m);
        let out_tail = &mut rir.samples[start..];
        for (b, &k) in calibration.iter().enumerate() {
            let band = (tm.bands() > 1).then_some(b);
            bank.add_enveloped(band, offset, out_tail, |j| {
                (k * scale * decay.energy(start + j, b)).sqrt() as f32
            });
        }
        let mean0 = |i: usize| mscale * r_of(i) * tm.mean_decay(i, 0);
        for (q, chunk) in out_tail.chunks_mut(64).enumerate() {
            let i0 = start + 64 * q;
            let (m0, m1) = (mean0(i0), mean0(i0 + chunk.len() - 1));
            let d = (m1 - m0) / (chunk.len() as f64 - 1.0).max(1.0);
            for (t, o) in chunk.iter_mut().enumerate() {
                *o += (m0 + d * t as f64) as f32;
            }
        }
    }
}

/// A frequency as [`LateField::power_gain_at`] needs it: the crossover's band weights and
/// the 44.1-kHz high-pass gain there, computed once for the many fields of a recording.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainPoint {
    f_hz: f64,
    weights: [f64; N_BANDS],
    hp_fs: f64,
    hp: f64,
}

impl GainPoint {
    /// The point `f_hz` (Hz).
    pub fn new(f_hz: f64) -> GainPoint {
        const FS: f64 = 44_100.0;
        GainPoint {
            f_hz,
            weights: band_weights(f_hz),
            hp_fs: FS,
            hp: hpf::allen_berkley_power_gain(f_hz, FS),
        }
    }
}

/// The late field one hybrid RIR's tail would carry, as a power gain per frequency: what a
/// renderer needs to synthesise the reverberant field of a *stationary* source as noise
/// instead of convolving it with the tail ([`crate::compute_early_rir_into`]).
///
/// The tail is `h(t) = Σ_b σ_b(t) N_b(t)`, `N_b` white noise through the crossover's
/// band weight `W_b(f)` and `σ_b` the calibrated envelopes. A stationary signal of power
/// spectrum `S(f)` through it has, in expectation, the spectrum `S(f) · G(f)` with
/// `G(f) = Σ_{a,b} W_a(f) W_b(f) Σ_t σ_a(t) σ_b(t)` (the envelopes' Gram matrix).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LateField {
    /// Whether the tail is split into the octave bands (else band 0 is broadband).
    banded: bool,
    /// `Σ_t σ_a(t) σ_b(t)` (energy, in the RIR's units squared).
    gram: [[f64; N_BANDS]; N_BANDS],
    /// The sample rate, when the RIR is high-passed ([`crate::HighPass::AllenBerkley`]).
    high_pass_fs: Option<f64>,
}

impl LateField {
    /// The tail's expected energy spectral gain at `f_hz`: `E|H(f)|²` of its DFT, i.e. the
    /// factor by which it scales a white signal's power per frequency.
    pub fn power_gain(&self, f_hz: f64) -> f64 {
        self.power_gain_at(&GainPoint::new(f_hz))
    }

    /// [`LateField::power_gain`] at a frequency prepared once for many fields.
    pub fn power_gain_at(&self, at: &GainPoint) -> f64 {
        let hp = match self.high_pass_fs {
            Some(fs) if fs == at.hp_fs => at.hp,
            Some(fs) => hpf::allen_berkley_power_gain(at.f_hz, fs),
            None => 1.0,
        };
        if !self.banded {
            return self.gram[0][0] * hp;
        }
        let w = &at.weights;
        let mut g = 0.0;
        for a in 0..N_BANDS {
            if w[a] == 0.0 {
                continue;
            }
            for b in 0..N_BANDS {
                if w[b] != 0.0 {
                    g += w[a] * w[b] * self.gram[a][b];
                }
            }
        }
        g * hp
    }

    /// The weighted mean of `fields` (weights ≥ 0, not all 0): the late field of a source
    /// heard through each of them for its share of the time.
    pub fn mean(fields: &[(LateField, f64)]) -> LateField {
        let total: f64 = fields.iter().map(|f| f.1).sum::<f64>().max(1e-300);
        let mut out = fields.first().map_or(LateField::default(), |f| f.0);
        out.gram = [[0.0; N_BANDS]; N_BANDS];
        for (f, w) in fields {
            for a in 0..N_BANDS {
                for b in 0..N_BANDS {
                    out.gram[a][b] += w / total * f.gram[a][b];
                }
            }
        }
        out
    }

    /// The tail's expected energy `Σ_t h(t)²` at sample rate `fs_hz`: the mean of
    /// [`LateField::power_gain`] over 0 … fs/2 (its power gain for white noise).
    pub fn energy(&self, fs_hz: f64) -> f64 {
        const POINTS: usize = 8192;
        (0..POINTS)
            .map(|i| self.power_gain((i as f64 + 0.5) / POINTS as f64 * 0.5 * fs_hz))
            .sum::<f64>()
            / POINTS as f64
    }
}

/// A process-wide cache of the last 32 hybrid-tail decay models (a pure function of `key`:
/// room and options only), so every source rendered in one room, on any thread or workspace,
/// shares one computation.
fn shared_decay(key: Vec<u64>, build: impl FnOnce() -> DecayMoments) -> Arc<DecayMoments> {
    static CACHE: SharedCache<Vec<u64>, DecayMoments> = SharedCache::new(32);
    CACHE.get_or_build(key, build)
}
