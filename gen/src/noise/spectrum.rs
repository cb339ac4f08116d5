//! Stationary mono noise with a parametric spectrum: the dry signal of a fan, an HVAC
//! diffuser, a fridge compressor or the robot's electronics.
//!
//! The broadband part has a power spectral density (dB) of
//! `tilt · log2(max(f, corner) / corner) + bump · exp(−½ (log2(f / f_bump) / width)²)`,
//! flat below `corner`, high-passed at 20 Hz (2nd order). It is made as independent complex
//! Gaussian spectra times that amplitude, inverse-FFT'd (a circular, exactly stationary
//! segment). Tones (blade-pass harmonics, mains hum, coil whine) are added in time with random
//! phases at levels relative to the broadband RMS. The result has unit RMS.

use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use realfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

/// A drawn spectrum (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Slope above the corner (dB per octave; −3 is pink).
    pub tilt_db_per_octave: f64,
    /// Below this the broadband floor is flat (Hz).
    pub corner_hz: f64,
    /// Centre of a broadband bump (Hz).
    pub bump_hz: f64,
    /// Height of the bump (dB; 0 = none).
    pub bump_db: f64,
    /// Width of the bump (octaves, one standard deviation).
    pub bump_width_oct: f64,
    /// Tones: (frequency Hz, level re the broadband RMS dB).
    pub tones: Vec<(f64, f64)>,
}

impl Spectrum {
    /// Amplitude (not power) of the broadband part at `f_hz`, before normalisation.
    pub fn amplitude(&self, f_hz: f64) -> f64 {
        if f_hz <= 0.0 {
            return 0.0;
        }
        let oct = (f_hz.max(self.corner_hz) / self.corner_hz).log2();
        let bump = (-0.5 * ((f_hz / self.bump_hz).log2() / self.bump_width_oct).powi(2)).exp();
        let db = self.tilt_db_per_octave * oct + self.bump_db * bump;
        let hp = (f_hz / 20.0).powi(4) / (1.0 + (f_hz / 20.0).powi(4));
        10f64.powf(db / 20.0) * hp.sqrt()
    }

    /// Renders `frames` samples at `fs_hz`, unit RMS. Allocates the output and one spectrum.
    pub fn render<R: Rng + ?Sized>(&self, frames: usize, fs_hz: f64, rng: &mut R) -> Vec<f32> {
        if frames == 0 {
            return Vec::new();
        }
        let n = sneak_sim::render::fast_fft_len(frames.max(2));
        let bins = n / 2 + 1;
        let df = fs_hz / n as f64;
        let mut spec = vec![Complex::new(0.0f32, 0.0); bins];
        // Above 2 kHz the amplitude changes by < 0.1 dB per 16 bins (≤ 11 Hz at 25 s): it is
        // evaluated every 16 bins and interpolated; below, where the bumps are, every bin.
        const STRIDE: usize = 16;
        let exact_below = (2000.0 / df) as usize;
        let (mut a0, mut da) = (0.0f64, 0.0f64);
        for (k, s) in spec.iter_mut().enumerate().take(bins - 1).skip(1) {
            let a = if k < exact_below {
                self.amplitude(k as f64 * df)
            } else {
                if (k - exact_below).is_multiple_of(STRIDE) {
                    a0 = self.amplitude(k as f64 * df);
                    da = (self.amplitude((k + STRIDE) as f64 * df) - a0) / STRIDE as f64;
                }
                a0 + da * ((k - exact_below) % STRIDE) as f64
            } as f32;
            let re: f32 = StandardNormal.sample(rng);
            let im: f32 = StandardNormal.sample(rng);
            *s = Complex::new(re * a, im * a);
        }
        let (_, ifft) = sneak_sim::render::real_fft_plans(n);
        let mut scratch = vec![Complex::new(0.0f32, 0.0); ifft.get_scratch_len()];
        let mut time = vec![0.0f32; n];
        // DC and Nyquist are zero, so the transform cannot fail on them.
        let _ = ifft.process_with_scratch(&mut spec, &mut time, &mut scratch);
        let mut out: Vec<f64> = time[..frames].iter().map(|&v| v as f64).collect();
        let broadband = rms(&out).max(1e-300);
        out.iter_mut().for_each(|v| *v /= broadband);
        for &(f, db) in &self.tones {
            if f <= 0.0 || f >= 0.45 * fs_hz {
                continue;
            }
            let amp = 10f64.powf(db / 20.0) * std::f64::consts::SQRT_2;
            let phase = rng.random::<f64>() * std::f64::consts::TAU;
            add_tone(&mut out, f / fs_hz, phase, amp);
        }
        let total = rms(&out).max(1e-300);
        out.into_iter().map(|v| (v / total) as f32).collect()
    }
}

/// Adds `amp · sin(2π f t + phase)` (`f` in cycles per sample) by a unit phasor rotated once
/// per sample and renormalised every 4096 samples, so there is no `sin` call per sample.
fn add_tone(out: &mut [f64], f: f64, phase: f64, amp: f64) {
    let (s, c) = (std::f64::consts::TAU * f).sin_cos();
    let (mut zi, mut zr) = phase.sin_cos();
    for (i, v) in out.iter_mut().enumerate() {
        *v += amp * zi;
        (zr, zi) = (zr * c - zi * s, zr * s + zi * c);
        if i % 4096 == 4095 {
            let r = zr.hypot(zi);
            (zr, zi) = (zr / r, zi / r);
        }
    }
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn band_power(x: &[f32], fs: f64, lo: f64, hi: f64) -> f64 {
        let n = x.len();
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut inp: Vec<f64> = x.iter().map(|&v| v as f64).collect();
        let mut out = fft.make_output_vec();
        fft.process(&mut inp, &mut out).unwrap();
        out.iter()
            .enumerate()
            .filter(|(k, _)| (lo..hi).contains(&(*k as f64 * fs / n as f64)))
            .map(|(_, c)| c.norm_sqr())
            .sum()
    }

    #[test]
    fn unit_rms_with_the_tone_and_the_tilt_where_drawn() {
        let s = Spectrum {
            tilt_db_per_octave: -6.0,
            corner_hz: 250.0,
            bump_hz: 1000.0,
            bump_db: 0.0,
            bump_width_oct: 1.0,
            tones: vec![(300.0, 0.0)],
        };
        let fs = 44_100.0;
        let x = s.render(44_100, fs, &mut ChaCha8Rng::seed_from_u64(2));
        let r = rms(&x.iter().map(|&v| v as f64).collect::<Vec<_>>());
        assert!((r - 1.0).abs() < 1e-3, "rms {r}");
        // The 300-Hz tone carries about half the power. At −6 dB/octave the PSD quarters per
        // octave while the bandwidth doubles: 1–2 kHz holds about half the power of 0.5–1 kHz.
        let tone = band_power(&x, fs, 295.0, 305.0);
        let near = band_power(&x, fs, 305.0, 315.0);
        assert!(tone > 100.0 * near, "tone {tone} vs neighbourhood {near}");
        let lo = band_power(&x, fs, 500.0, 1000.0);
        let hi = band_power(&x, fs, 1000.0, 2000.0);
        assert!((0.35..0.7).contains(&(hi / lo)), "octave ratio {}", hi / lo);
    }
}
