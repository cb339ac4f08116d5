//! Synthesised empty-room noise with diffuse-field inter-mic coherence.
//!
//! The broadband part has a power spectral density (dB) of
//! `tilt · log2(f / 1 kHz) + bump · exp(−½ (log2(f / f_hvac) / 0.7)²)`, high-passed below 20 Hz,
//! drawn once per room. Its cross-spectral matrix between mics i and j is that of a spherically
//! isotropic field, `Γ_ij(f) = sinc(2π f d_ij / c)` (Cook et al., JASA 27(6), 1955), imposed
//! per frequency band through a Cholesky factor `Γ = L Lᴴ` applied to independent complex
//! Gaussian spectra (Habets & Gannot, "Generating sensor signals in isotropic noise fields",
//! JASA 122(6), 2007). Mains hum (fundamental plus decaying harmonics) is added coherently.
//! The mics' directivity is ignored for the coherence (omni model), a documented approximation.
//! The result has unit RMS over all channels; levels are set by the mixer.

use super::spectrum::LogKnots;
use crate::range::Span;
use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// Ranges of the empty-room noise, drawn once per room.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AmbientConfig {
    /// Spectral tilt of the broadband floor (dB per octave; −3 is pink).
    pub tilt_db_per_octave: Span,
    /// Height of the HVAC rumble bump above the floor (dB).
    pub hvac_bump_db: Span,
    /// Centre of the HVAC bump (Hz).
    pub hvac_centre_hz: Span,
    /// Mains frequencies to choose from (Hz).
    pub hum_hz: Vec<f64>,
    /// Hum level relative to the broadband RMS (dB).
    pub hum_db: Span,
}

impl Default for AmbientConfig {
    fn default() -> Self {
        AmbientConfig {
            tilt_db_per_octave: Span::new(-5.0, -2.0),
            hvac_bump_db: Span::new(0.0, 15.0),
            hvac_centre_hz: Span::new(60.0, 250.0),
            hum_hz: vec![50.0, 60.0],
            hum_db: Span::new(-40.0, -20.0),
        }
    }
}

impl AmbientConfig {
    /// Checks every range; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> crate::Result<()> {
        self.tilt_db_per_octave.validate_within(
            &format!("{prefix}.tilt_db_per_octave"),
            -12.0,
            12.0,
        )?;
        self.hvac_bump_db
            .validate_within(&format!("{prefix}.hvac_bump_db"), -40.0, 40.0)?;
        self.hvac_centre_hz
            .validate_within(&format!("{prefix}.hvac_centre_hz"), 20.0, 2000.0)?;
        self.hum_db
            .validate_within(&format!("{prefix}.hum_db"), -120.0, 20.0)?;
        if self.hum_hz.is_empty() || self.hum_hz.iter().any(|f| !(20.0..=1000.0).contains(f)) {
            return Err(crate::GenError::field(
                format!("{prefix}.hum_hz"),
                format!("{:?}", self.hum_hz),
                "must list at least one mains frequency in [20, 1000] Hz",
            ));
        }
        Ok(())
    }
}

/// One room's drawn noise character; [`AmbientNoise::render`] makes any length of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmbientNoise {
    /// Spectral tilt (dB/octave).
    pub tilt_db_per_octave: f64,
    /// HVAC bump height (dB).
    pub hvac_bump_db: f64,
    /// HVAC bump centre (Hz).
    pub hvac_centre_hz: f64,
    /// Mains fundamental (Hz).
    pub hum_hz: f64,
    /// Hum level re broadband RMS (dB).
    pub hum_db: f64,
}

/// Width of the bands over which one coherence factor is shared (Hz); coherence changes on
/// the scale of c / d ≈ 1 kHz for 0.3 m spacings, so 10 Hz is far finer than needed.
const COHERENCE_BAND_HZ: f64 = 10.0;

impl AmbientNoise {
    /// Draws a room's noise character from `cfg`.
    pub fn draw<R: Rng + ?Sized>(cfg: &AmbientConfig, rng: &mut R) -> Self {
        let hum_hz = cfg.hum_hz[rng.random_range(0..cfg.hum_hz.len())];
        AmbientNoise {
            tilt_db_per_octave: cfg.tilt_db_per_octave.draw(rng),
            hvac_bump_db: cfg.hvac_bump_db.draw(rng),
            hvac_centre_hz: cfg.hvac_centre_hz.draw(rng),
            hum_hz,
            hum_db: cfg.hum_db.draw(rng),
        }
    }

    /// Amplitude (not power) of the broadband spectrum at `f_hz`, before normalisation.
    fn amplitude(&self, f_hz: f64) -> f64 {
        if f_hz <= 0.0 {
            return 0.0;
        }
        let oct = (f_hz / 1000.0).log2();
        let bump = (-0.5 * ((f_hz / self.hvac_centre_hz).log2() / 0.7).powi(2)).exp();
        let db = self.tilt_db_per_octave * oct + self.hvac_bump_db * bump;
        // 2nd-order high-pass at 20 Hz on the power spectrum.
        let hp = (f_hz / 20.0).powi(4) / (1.0 + (f_hz / 20.0).powi(4));
        10f64.powf(db / 20.0) * hp.sqrt()
    }

    /// Renders `frames` samples at `fs_hz` for mics at `positions_m`, with speed of sound `c`:
    /// one channel per mic, unit expected power (broadband and hum).
    pub fn render<R: Rng + ?Sized>(
        &self,
        positions_m: &[[f64; 3]],
        frames: usize,
        fs_hz: f64,
        c: f64,
        rng: &mut R,
    ) -> Vec<Vec<f32>> {
        let none = LateFields {
            ambient_power: 1.0,
            white_power: 0.0,
            psd: &|_, _| {},
            lines: &[],
        };
        self.render_with(positions_m, frames, fs_hz, c, &none, rng)
    }

    /// [`AmbientNoise::render`] at `late.ambient_power`, plus `late`'s fields drawn in the same
    /// diffuse field (same coherence; each mic at its own power per frequency).
    ///
    /// Per bin k and mic i the spectrum is `√p_i(k) / 2 · (L z)_i` with `z` unit complex
    /// Gaussians and `L` the band's coherence factor: the power of channel i is `Σ_k p_i(k)`.
    /// Allocates the output and one FFT buffer per channel.
    pub fn render_with<R: Rng + ?Sized>(
        &self,
        positions_m: &[[f64; 3]],
        frames: usize,
        fs_hz: f64,
        c: f64,
        late: &LateFields,
        rng: &mut R,
    ) -> Vec<Vec<f32>> {
        let m = positions_m.len();
        if m == 0 || frames == 0 {
            return vec![Vec::new(); m];
        }
        // Any 2^a·3^b·{1,5} length is a fast FFT (`fast_fft_len`); a power of two could nearly
        // double the work.
        let n = sneak_sim::render::fast_fft_len(frames.max(2));
        let bins = n / 2 + 1;
        let df = fs_hz / n as f64;
        let hum_share = 10f64.powf(self.hum_db / 10.0);
        // The broadband part's power per bin, at `ambient_power / (1 + hum)` in all.
        let area = super::spectrum::log_integral(|f| self.amplitude(f).powi(2), 0.5 * fs_hz);
        let per_bin = late.ambient_power / (1.0 + hum_share) / area.max(1e-300) * df;
        let mut lines: Vec<(usize, &[f64])> = late
            .lines
            .iter()
            .map(|(f, p)| ((f / df).round() as usize, p.as_slice()))
            .filter(|(k, _)| (1..bins - 1).contains(k))
            .collect();
        lines.sort_by_key(|l| l.0);
        let mut next_line = 0;
        let mut spectra = vec![vec![Complex::new(0.0f32, 0.0); bins]; m];
        let mut gamma = vec![0.0f64; m * m];
        let mut chol = vec![0.0f64; m * m];
        let mut lf = vec![0.0f32; m * m];
        // The mics' self-noise: white, independent per mic, this much power per bin.
        let white = late.white_power.max(0.0) / (bins - 2).max(1) as f64;
        let mut coherent = vec![1.0f64; m];
        let band_bins = ((COHERENCE_BAND_HZ / df).round() as usize).max(1);
        let mut z = vec![Complex::new(0.0f32, 0.0); m];
        let mut late_psd = vec![0.0f64; m];
        let mut p = vec![0.0f64; m];
        // Four complex Gaussians per bin: the bulk stream (sneak_seed::bulk).
        let mut bulk = sneak_seed::bulk(rng);
        // The amplitude is exact at every bin across the 20-Hz high-pass (below 40 Hz), from
        // knots 1/128 octave apart above ([`LogKnots`]: < 0.002 dB off the HVAC bump).
        let exact_below = (40.0 / df) as usize;
        let mut knots = LogKnots::new(|f| self.amplitude(f), exact_below.max(1) as f64 * df);
        // Below 1 kHz the correlation factor follows the power every 16 bins (≤ 0.4 Hz at
        // 2.5 s), above it the band's first bin (the power changes < 0.1 dB per band).
        let chol_every_below = (1000.0 / df) as usize;
        const CHOL_STRIDE: usize = 16;
        let mut band_start = 0usize;
        // `k` is the bin: it sets the frequency, the band and the column of every spectrum.
        #[allow(clippy::needless_range_loop)]
        for k in 1..bins - 1 {
            let new_band = k == 1 || k >= band_start + band_bins;
            if new_band {
                band_start = k;
                let f = (k + band_bins / 2) as f64 * df;
                diffuse_coherence(positions_m, f, c, &mut gamma);
                late_psd.iter_mut().for_each(|v| *v = 0.0);
                (late.psd)(f, &mut late_psd);
            }
            let a = if k < exact_below {
                self.amplitude(k as f64 * df)
            } else {
                knots.at(k as f64 * df)
            };
            let ambient = per_bin * a * a;
            for (pi, l) in p.iter_mut().zip(&late_psd) {
                *pi = ambient + l * df;
            }
            while next_line < lines.len() && lines[next_line].0 == k {
                p.iter_mut()
                    .zip(lines[next_line].1)
                    .for_each(|(pi, l)| *pi += l);
                next_line += 1;
            }
            // Channel i is √(p_i + w) · (L z)_i with L L^H the correlation matrix
            // ρ_i ρ_j Γ_ij (ρ_i² = p_i / (p_i + w), unit diagonal): the diffuse part keeps
            // its coherence, the self-noise adds w independently to each mic. L follows the
            // band's first bin above 1 kHz, every 16th bin below and every bin below 40 Hz.
            if new_band
                || k < exact_below
                || (k < chol_every_below && (k - band_start).is_multiple_of(CHOL_STRIDE))
            {
                for (r, pi) in coherent.iter_mut().zip(&p) {
                    *r = if white > 0.0 {
                        (pi / (pi + white)).sqrt()
                    } else {
                        1.0
                    };
                }
                correlation_cholesky(&gamma, &coherent, &mut chol);
                lf.iter_mut().zip(&chol).for_each(|(o, v)| *o = *v as f32);
            }
            for zi in z.iter_mut() {
                let re: f32 = StandardNormal.sample(&mut bulk);
                let im: f32 = StandardNormal.sample(&mut bulk);
                *zi = Complex::new(re, im);
            }
            for i in 0..m {
                let mut acc = Complex::new(0.0f32, 0.0);
                for j in 0..=i {
                    acc += z[j] * lf[i * m + j];
                }
                // (f32: the spectrum is f32, and f32 square roots cost a quarter of f64's.)
                spectra[i][k] = acc * (0.5 * ((p[i] + white) as f32).sqrt());
            }
        }
        let (_, ifft) = sneak_sim::render::real_fft_plans(n);
        let mut scratch = vec![Complex::new(0.0f32, 0.0); ifft.get_scratch_len()];
        // Each channel's inverse transform straight into its output (cut to `frames`).
        let mut out: Vec<Vec<f32>> = spectra
            .iter_mut()
            .map(|spec| {
                let mut time = vec![0.0f32; n];
                // The DC and Nyquist bins are zero, so the transform cannot fail on them.
                let _ = ifft.process_with_scratch(spec, &mut time, &mut scratch);
                time.truncate(frames);
                time
            })
            .collect();
        drop(spectra);
        // Coherent hum on top, at its share of the ambient power: one block of it at a time,
        // added to every channel.
        let hum_amp =
            (late.ambient_power * hum_share / (1.0 + hum_share)).sqrt() * std::f64::consts::SQRT_2;
        let phase0: f64 = rng.random::<f64>() * std::f64::consts::TAU;
        let mut hum = Hum::new(self.hum_hz, phase0, fs_hz);
        let hum_amp = hum_amp as f32;
        let mut block = [0.0f64; HUM_BLOCK];
        for start in (0..frames).step_by(HUM_BLOCK) {
            let len = HUM_BLOCK.min(frames - start);
            hum.next_block(&mut block[..len]);
            for ch in out.iter_mut() {
                for (v, &h) in ch[start..start + len].iter_mut().zip(&block[..len]) {
                    *v += hum_amp * h as f32;
                }
            }
        }
        out
    }
}

/// Power the stationary renderer adds to the diffuse field ([`AmbientNoise::render_with`]):
/// the late (reverberant) fields of stationary sources, in units of the room noise's power.
pub struct LateFields<'a> {
    /// The ambient field's own power (broadband plus hum).
    pub ambient_power: f64,
    /// Power of white noise independent at each mic (the mics' self-noise), drawn in the
    /// same bins.
    pub white_power: f64,
    /// Adds each mic's late-field power per Hz at `f_hz` to `psd[mic]` (evaluated once per
    /// 10-Hz coherence band).
    pub psd: &'a dyn Fn(f64, &mut [f64]),
    /// Tones' late fields: (frequency Hz, power per mic), each in its nearest bin.
    pub lines: &'a [(f64, Vec<f64>)],
}

/// Samples per hum block: one phasor per harmonic and block, rotated by a table inside it.
const HUM_BLOCK: usize = 256;

/// Mains hum: the fundamental and three decaying harmonics, coherent on every mic, with
/// about unit RMS, made block by block ([`Hum::next_block`]). Each harmonic is
/// `Im(z_b · e^{iωj})`: a phasor `z_b` per 256-sample block times a table of in-block
/// rotations, so the inner loop has no `sin` call and no sample-to-sample dependency.
struct Hum {
    /// Per harmonic below 0.45 fs: in-block rotation tables (cos, sin), the block step, the
    /// current phasor and the amplitude.
    harmonics: Vec<HumHarmonic>,
    /// Blocks made so far.
    blocks: usize,
}

struct HumHarmonic {
    cos: Vec<f64>,
    sin: Vec<f64>,
    step: Complex<f64>,
    z: Complex<f64>,
    amp: f64,
}

impl Hum {
    fn new(f0_hz: f64, phase0: f64, fs_hz: f64) -> Hum {
        const WEIGHTS: [f64; 4] = [1.0, 0.5, 0.3, 0.15];
        let norm = WEIGHTS.iter().map(|w| w * w).sum::<f64>().sqrt();
        let harmonics = WEIGHTS
            .iter()
            .enumerate()
            .map(|(h, w)| ((h + 1) as f64, w))
            .take_while(|(k, _)| k * f0_hz < 0.45 * fs_hz)
            .map(|(k, w)| {
                let omega = std::f64::consts::TAU * k * f0_hz / fs_hz;
                let (cos, sin) = (0..HUM_BLOCK)
                    .map(|j| {
                        let (s, c) = (omega * j as f64).sin_cos();
                        (c, s)
                    })
                    .unzip();
                HumHarmonic {
                    cos,
                    sin,
                    step: Complex::from_polar(1.0, omega * HUM_BLOCK as f64),
                    z: Complex::from_polar(1.0, phase0 * k),
                    amp: w / norm,
                }
            })
            .collect();
        Hum {
            harmonics,
            blocks: 0,
        }
    }

    /// The next block's samples into `out` (at most [`HUM_BLOCK`]; a shorter one ends it).
    fn next_block(&mut self, out: &mut [f64]) {
        out.iter_mut().for_each(|v| *v = 0.0);
        for h in &mut self.harmonics {
            let (zr, zi) = (h.amp * h.z.re, h.amp * h.z.im);
            for ((v, c), s) in out.iter_mut().zip(&h.cos).zip(&h.sin) {
                *v += zr * s + zi * c;
            }
            h.z *= h.step;
            if self.blocks % 16 == 15 {
                h.z /= h.z.norm(); // keep the phasor on the unit circle
            }
        }
        self.blocks += 1;
    }
}

/// The spherically isotropic field's coherence `Γ_ij = sinc(k d_ij)` between mics at `pos`
/// (row-major `m × m` into `g`), with a 1e-6 ridge on the diagonal for the factorisation.
fn diffuse_coherence(pos: &[[f64; 3]], f_hz: f64, c: f64, g: &mut [f64]) {
    let m = pos.len();
    let k = std::f64::consts::TAU * f_hz / c;
    for i in 0..m {
        for j in 0..i {
            let d = ((pos[i][0] - pos[j][0]).powi(2)
                + (pos[i][1] - pos[j][1]).powi(2)
                + (pos[i][2] - pos[j][2]).powi(2))
            .sqrt();
            let x = k * d;
            g[i * m + j] = if x < 1e-9 { 1.0 } else { x.sin() / x };
            g[j * m + i] = g[i * m + j];
        }
        g[i * m + i] = 1.0 + 1e-6;
    }
}

/// The lower Cholesky factor `L` (row-major into `l`) of `ρ_i ρ_j Γ_ij` off the diagonal and
/// `Γ_ii` on it: the coherence `gamma` weakened by independent noise at each mic.
fn correlation_cholesky(gamma: &[f64], rho: &[f64], l: &mut [f64]) {
    let m = rho.len();
    l.iter_mut().for_each(|v| *v = 0.0);
    for i in 0..m {
        for j in 0..=i {
            let mut s = if i == j {
                gamma[i * m + i]
            } else {
                rho[i] * rho[j] * gamma[i * m + j]
            };
            for p in 0..j {
                s -= l[i * m + p] * l[j * m + p];
            }
            if i == j {
                l[i * m + j] = s.max(1e-12).sqrt();
            } else {
                l[i * m + j] = s / l[j * m + j];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use realfft::RealFftPlanner;

    /// Magnitude-squared coherence of two channels in a band, by Welch averaging.
    fn band_coherence(a: &[f32], b: &[f32], fs: f64, lo: f64, hi: f64) -> f64 {
        let n = 1024;
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let (mut sab, mut saa, mut sbb) = (Complex::new(0.0, 0.0), 0.0, 0.0);
        for start in (0..a.len() - n).step_by(n / 2) {
            let w = |i: usize| 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n as f64).cos();
            let mut xa: Vec<f64> = (0..n).map(|i| a[start + i] as f64 * w(i)).collect();
            let mut xb: Vec<f64> = (0..n).map(|i| b[start + i] as f64 * w(i)).collect();
            let mut fa = fft.make_output_vec();
            let mut fb = fft.make_output_vec();
            fft.process(&mut xa, &mut fa).unwrap();
            fft.process(&mut xb, &mut fb).unwrap();
            for k in 0..fa.len() {
                let f = k as f64 * fs / n as f64;
                if f >= lo && f < hi {
                    sab += fa[k] * fb[k].conj();
                    saa += fa[k].norm_sqr();
                    sbb += fb[k].norm_sqr();
                }
            }
        }
        sab.norm_sqr() / (saa * sbb)
    }

    #[test]
    fn coherence_follows_the_diffuse_sinc_and_output_is_unit_rms() {
        let noise = AmbientNoise {
            tilt_db_per_octave: 0.0,
            hvac_bump_db: 0.0,
            hvac_centre_hz: 100.0,
            hum_hz: 50.0,
            hum_db: -120.0,
        };
        // Two mics 0.2 m apart: sinc(kd) = 1 at low f, first zero at c/(2d) = 857 Hz.
        let pos = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let x = noise.render(&pos, 44_100 * 4, 44_100.0, 343.0, &mut rng);
        let rms = (x.iter().flatten().map(|v| (*v as f64).powi(2)).sum::<f64>()
            / (2.0 * x[0].len() as f64))
            .sqrt();
        // Unit expected power; four seconds of a flat spectrum hold it to ≈ 0.1 %.
        assert!((rms - 1.0).abs() < 0.01, "rms {rms}");
        let low = band_coherence(&x[0], &x[1], 44_100.0, 100.0, 250.0);
        let null = band_coherence(&x[0], &x[1], 44_100.0, 820.0, 900.0);
        assert!(low > 0.8, "low-frequency coherence {low}");
        assert!(null < 0.1, "coherence near the sinc zero {null}");
    }

    #[test]
    fn self_noise_drawn_with_the_field_is_white_and_independent_per_mic() {
        // Two mics at one point hear one diffuse field (coherence 1): what differs between
        // them is the self-noise alone, independent per mic, so x0 − x1 has twice its power.
        let noise = AmbientNoise {
            tilt_db_per_octave: -4.0,
            hvac_bump_db: 10.0,
            hvac_centre_hz: 100.0,
            hum_hz: 50.0,
            hum_db: -120.0,
        };
        let pos = [[0.0, 0.0, 0.0]; 2];
        let white = 0.01;
        let late = LateFields {
            ambient_power: 1.0,
            white_power: white,
            psd: &|_, _| {},
            lines: &[],
        };
        let x = noise.render_with(
            &pos,
            44_100 * 4,
            44_100.0,
            343.0,
            &late,
            &mut ChaCha8Rng::seed_from_u64(4),
        );
        let n = x[0].len() as f64;
        let power = |v: &mut dyn Iterator<Item = f64>| v.map(|s| s * s).sum::<f64>() / n;
        let p0 = power(&mut x[0].iter().map(|&v| v as f64));
        let diff = power(&mut x[0].iter().zip(&x[1]).map(|(&a, &b)| (a - b) as f64));
        assert!(
            (p0 / (1.0 + white) - 1.0).abs() < 0.02,
            "channel power {p0}"
        );
        assert!(
            (diff / (2.0 * white) - 1.0).abs() < 0.05,
            "difference power {diff}"
        );
        // White: as much of it in 10–11 kHz as in 1–2 kHz (the field itself falls 13 dB).
        let d: Vec<f32> = x[0].iter().zip(&x[1]).map(|(a, b)| a - b).collect();
        let spec = |lo: f64, hi: f64| {
            let mut planner = RealFftPlanner::<f64>::new();
            let fft = planner.plan_fft_forward(d.len());
            let mut t: Vec<f64> = d.iter().map(|&v| v as f64).collect();
            let mut f = fft.make_output_vec();
            fft.process(&mut t, &mut f).unwrap();
            let df = 44_100.0 / d.len() as f64;
            f.iter()
                .enumerate()
                .filter(|(k, _)| (lo..hi).contains(&(*k as f64 * df)))
                .map(|(_, c)| c.norm_sqr())
                .sum::<f64>()
        };
        let r = spec(10_000.0, 11_000.0) / spec(1_000.0, 2_000.0);
        assert!(
            (0.9..1.1).contains(&r),
            "high / low band power of the self-noise {r}"
        );
    }

    #[test]
    fn same_seed_same_noise() {
        let cfg = AmbientConfig::default();
        let pos = [[0.1, 0.1, 1.0], [0.1, -0.1, 1.0], [-0.1, 0.1, 1.0]];
        let a = {
            let mut r = ChaCha8Rng::seed_from_u64(7);
            AmbientNoise::draw(&cfg, &mut r).render(&pos, 10_000, 44_100.0, 343.0, &mut r)
        };
        let b = {
            let mut r = ChaCha8Rng::seed_from_u64(7);
            AmbientNoise::draw(&cfg, &mut r).render(&pos, 10_000, 44_100.0, 343.0, &mut r)
        };
        assert_eq!(a, b);
    }

    /// The block-wise phasors are the harmonics' sines to 1e-9 over a minute (so the
    /// renormalisation keeps them on the unit circle), and harmonics at or above 0.45 fs are
    /// left out.
    #[test]
    fn hum_blocks_are_the_harmonic_sines() {
        let (fs, f0, phase0) = (44_100.0, 60.0, 1.234);
        let frames = 60 * 44_100 + 100; // a partial last block
        let weights = [1.0f64, 0.5, 0.3, 0.15];
        let norm = weights.iter().map(|w| w * w).sum::<f64>().sqrt();
        let mut hum = Hum::new(f0, phase0, fs);
        let mut block = [0.0f64; HUM_BLOCK];
        let mut worst = 0.0f64;
        for start in (0..frames).step_by(HUM_BLOCK) {
            let len = HUM_BLOCK.min(frames - start);
            hum.next_block(&mut block[..len]);
            for (j, v) in block[..len].iter().enumerate() {
                let t = (start + j) as f64;
                let want: f64 = weights
                    .iter()
                    .enumerate()
                    .map(|(h, w)| {
                        let k = (h + 1) as f64;
                        w / norm * (std::f64::consts::TAU * k * f0 / fs * t + k * phase0).sin()
                    })
                    .sum();
                worst = worst.max((v - want).abs());
            }
        }
        assert!(worst < 1e-9, "off by {worst}");
        // At 8 kHz only the fundamental and the second harmonic stay under 0.45 fs = 3.6 kHz.
        assert_eq!(Hum::new(1500.0, 0.0, 8_000.0).harmonics.len(), 2);
    }
}
