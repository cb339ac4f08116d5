//! Stationary mono noise with a parametric spectrum: the dry signal of a fan, an HVAC
//! diffuser, a fridge compressor or the robot's electronics.
//!
//! The broadband part has a power spectral density (dB) of
//! `tilt · log2(max(f, corner) / corner) + bump · exp(−½ (log2(f / f_bump) / width)²)`,
//! flat below `corner`, high-passed at 20 Hz (2nd order). It is made as independent complex
//! Gaussian spectra times that amplitude, inverse-FFT'd (a circular, exactly stationary
//! segment). Tones (blade-pass harmonics, mains hum, coil whine) go into their nearest bins
//! with random phases at levels relative to the broadband power. The result has unit power
//! over the FFT's period (Parseval), hence unit RMS up to the draw.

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

    /// The power spectral density of [`Spectrum::render`]'s output, whose power is 1: the
    /// broadband part per Hz and the tones as lines (what the stationary renderer weighs
    /// RIRs with, `render::stationary`).
    pub fn density(&self, fs_hz: f64) -> Density {
        let tones: Vec<(f64, f64)> = self
            .tones
            .iter()
            .filter(|(f, _)| *f > 0.0 && *f < 0.45 * fs_hz)
            .map(|&(f, db)| (f, 10f64.powf(db / 10.0)))
            .collect();
        let total = 1.0 + tones.iter().map(|t| t.1).sum::<f64>();
        let area = log_integral(|f| self.amplitude(f).powi(2), 0.5 * fs_hz);
        Density {
            spectrum: self.clone(),
            broadband_scale: 1.0 / (total * area.max(1e-300)),
            tones: tones.into_iter().map(|(f, p)| (f, p / total)).collect(),
        }
    }

    /// Renders `frames` samples at `fs_hz`, unit power over the FFT's period (so ≈ unit RMS).
    /// Allocates the output and one spectrum.
    pub fn render<R: Rng + ?Sized>(&self, frames: usize, fs_hz: f64, rng: &mut R) -> Vec<f32> {
        if frames == 0 {
            return Vec::new();
        }
        let n = sneak_sim::render::fast_fft_len(frames.max(2));
        let bins = n / 2 + 1;
        let df = fs_hz / n as f64;
        let mut spec = vec![Complex::new(0.0f32, 0.0); bins];
        // Exact at every bin across the 20-Hz high-pass (below 40 Hz), from knots 1/128
        // octave apart above ([`LogKnots`]).
        let exact_below = ((40.0 / df) as usize).min(bins);
        let mut knots = LogKnots::new(|f| self.amplitude(f), exact_below.max(1) as f64 * df);
        let mut power = 0.0f64;
        let mut bulk = sneak_seed::bulk(rng);
        for (k, s) in spec.iter_mut().enumerate().take(bins - 1).skip(1) {
            let f = k as f64 * df;
            let a = if k < exact_below {
                self.amplitude(f)
            } else {
                knots.at(f)
            } as f32;
            let re: f32 = StandardNormal.sample(&mut bulk);
            let im: f32 = StandardNormal.sample(&mut bulk);
            *s = Complex::new(re * a, im * a);
            power += s.norm_sqr() as f64;
        }
        // Tones in their nearest bin (≤ df/2 off, < 0.2 Hz at 2.5 s) with random phases, at
        // their power re the broadband part. The unnormalised inverse FFT's time signal has
        // power 2 Σ|X_k|² over its period (Parseval, one-sided bins 1 … n/2 − 1).
        for &(f, db) in &self.tones {
            let k = (f / df).round() as usize;
            if f <= 0.0 || f >= 0.45 * fs_hz || !(1..bins - 1).contains(&k) {
                continue;
            }
            let share = 10f64.powf(db / 10.0);
            let phase = rng.random::<f64>() * std::f64::consts::TAU;
            let (amp, (sin, cos)) = ((share * power).sqrt(), phase.sin_cos());
            spec[k] += Complex::new((amp * cos) as f32, (amp * sin) as f32);
        }
        // Summed again with the tones in: a tone beats with its bin's broadband part.
        let total = 2.0 * spec.iter().map(|c| c.norm_sqr() as f64).sum::<f64>();
        let (_, ifft) = sneak_sim::render::real_fft_plans(n);
        let mut scratch = vec![Complex::new(0.0f32, 0.0); ifft.get_scratch_len()];
        let mut time = vec![0.0f32; n];
        spec[0] = Complex::new(0.0, 0.0);
        spec[bins - 1] = Complex::new(0.0, 0.0);
        // DC and Nyquist are zero, so the transform cannot fail on them.
        let _ = ifft.process_with_scratch(&mut spec, &mut time, &mut scratch);
        let g = (1.0 / total.max(1e-300).sqrt()) as f32;
        time.truncate(frames);
        time.iter_mut().for_each(|v| *v *= g);
        time
    }
}

/// A curve that is smooth on a log-frequency scale (the spectra here), read at rising
/// frequencies bin after bin: evaluated at knots 1/128 octave apart from `from_hz` on and
/// linear in frequency between them. With bumps ≥ 0.25 octave wide (one standard deviation)
/// the interpolation is off by < 0.002 dB; a 60-s recording's 1.3 M bins cost ≈ 1,200
/// evaluations of the curve instead of one per bin (or per 16 bins).
pub struct LogKnots<F: Fn(f64) -> f64> {
    curve: F,
    /// Current knot interval: (frequency, value) at its ends, and the slope between.
    lo: (f64, f64),
    hi: (f64, f64),
    slope: f64,
}

/// Knot spacing of [`LogKnots`]: 2^(1/128).
const KNOT_RATIO: f64 = 1.005_429_901_112_803;

impl<F: Fn(f64) -> f64> LogKnots<F> {
    /// Knots of `curve` from `from_hz` (> 0) up.
    pub fn new(curve: F, from_hz: f64) -> Self {
        let f0 = from_hz.max(1e-3);
        let f1 = f0 * KNOT_RATIO;
        let (v0, v1) = (curve(f0), curve(f1));
        LogKnots {
            curve,
            lo: (f0, v0),
            hi: (f1, v1),
            slope: (v1 - v0) / (f1 - f0),
        }
    }

    /// The curve at `f_hz`, which is ≥ the previous call's (linear outside the first knot).
    pub fn at(&mut self, f_hz: f64) -> f64 {
        while f_hz > self.hi.0 {
            self.lo = self.hi;
            let f = self.hi.0 * KNOT_RATIO;
            self.hi = (f, (self.curve)(f));
            self.slope = (self.hi.1 - self.lo.1) / (self.hi.0 - self.lo.0);
        }
        self.lo.1 + self.slope * (f_hz - self.lo.0)
    }
}

/// `∫₀^f_max g(f) df` for a `g` that is smooth on a log-frequency scale (the spectra here: bumps
/// ≥ 0.25 octave wide, a 20-Hz high-pass): the midpoint rule on 1,024 log-spaced steps
/// from 1 Hz, plus the flat 0–1 Hz strip.
pub fn log_integral(g: impl Fn(f64) -> f64, f_max: f64) -> f64 {
    const STEPS: usize = 1024;
    let r = f_max.max(1.0).ln() / STEPS as f64;
    let mut sum = g(0.5);
    for i in 0..STEPS {
        let (lo, hi) = ((i as f64 * r).exp(), ((i + 1) as f64 * r).exp());
        sum += g((lo * hi).sqrt()) * (hi - lo);
    }
    sum
}

/// A [`Spectrum`]'s power spectral density at unit power ([`Spectrum::density`]).
#[derive(Clone, Debug)]
pub struct Density {
    spectrum: Spectrum,
    /// Broadband PSD per Hz = `broadband_scale · amplitude(f)²`.
    broadband_scale: f64,
    /// Tones: (frequency Hz, share of the power).
    pub tones: Vec<(f64, f64)>,
}

impl Density {
    /// The broadband part's power per Hz at `f_hz`.
    pub fn broadband(&self, f_hz: f64) -> f64 {
        self.broadband_scale * self.spectrum.amplitude(f_hz).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn rms(x: &[f64]) -> f64 {
        (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
    }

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
    fn the_density_integrates_to_one_and_matches_the_render_per_octave() {
        let s = Spectrum {
            tilt_db_per_octave: -4.0,
            corner_hz: 400.0,
            bump_hz: 800.0,
            bump_db: 6.0,
            bump_width_oct: 0.5,
            tones: vec![(300.0, -3.0), (30_000.0, 0.0)],
        };
        let fs = 44_100.0;
        let d = s.density(fs);
        let bb: f64 = (0..22_050).map(|f| d.broadband(f as f64 + 0.5)).sum();
        let tones: f64 = d.tones.iter().map(|t| t.1).sum();
        assert_eq!(
            d.tones.len(),
            1,
            "a tone above 0.45 fs is not rendered, nor counted"
        );
        assert!((bb + tones - 1.0).abs() < 0.01, "total {}", bb + tones);
        let x = s.render(4 * 44_100, fs, &mut ChaCha8Rng::seed_from_u64(3));
        let n = x.len() as f64;
        for (lo, hi) in [(500.0, 1000.0), (1000.0, 2000.0), (2000.0, 4000.0)] {
            // |X|² summed over a band, two-sided, over n²: the band's share of the power.
            let measured = 2.0 * band_power(&x, fs, lo, hi) / (n * n);
            let predicted: f64 = (lo as usize..hi as usize)
                .map(|f| d.broadband(f as f64 + 0.5))
                .sum();
            let r = measured / predicted;
            assert!(
                (0.9..1.1).contains(&r),
                "{lo}-{hi} Hz: rendered / density {r}"
            );
        }
    }

    #[test]
    fn knots_follow_the_curve_to_a_hundredth_of_a_decibel() {
        // The narrowest bump the noise configs draw (0.25 octave) on a tilt.
        let s = Spectrum {
            tilt_db_per_octave: -5.0,
            corner_hz: 300.0,
            bump_hz: 700.0,
            bump_db: 12.0,
            bump_width_oct: 0.25,
            tones: vec![],
        };
        let df = 44_100.0 / 2_621_440.0; // a 59-s recording's bins
        let mut knots = LogKnots::new(|f| s.amplitude(f), 40.0);
        let mut worst = 0.0f64;
        for k in (40.0 / df) as usize..(20_000.0 / df) as usize {
            let f = k as f64 * df;
            let db = 20.0 * (knots.at(f) / s.amplitude(f)).log10();
            worst = worst.max(db.abs());
        }
        assert!(worst < 0.01, "worst {worst} dB");
        assert!(worst > 0.0, "interpolated, not exact");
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
        // Unit power over the FFT's period (49,152 = 3·2^14 samples, a fast length) exactly;
        // a 1-s render is 90 % of that period, its power a draw about 1.
        let period = s.render(49_152, fs, &mut ChaCha8Rng::seed_from_u64(2));
        let r = rms(&period.iter().map(|&v| v as f64).collect::<Vec<_>>());
        assert!((r - 1.0).abs() < 1e-3, "rms over the period {r}");
        let x = s.render(44_100, fs, &mut ChaCha8Rng::seed_from_u64(2));
        let r = rms(&x.iter().map(|&v| v as f64).collect::<Vec<_>>());
        assert!((r - 1.0).abs() < 0.05, "rms {r}");
        // The 300-Hz tone carries about half the power. At −6 dB/octave the PSD quarters per
        // octave while the bandwidth doubles: 1–2 kHz holds about half the power of 0.5–1 kHz.
        let tone = band_power(&x, fs, 295.0, 305.0);
        // (The tone sits in the render's bin, 299.6 Hz: this 1-Hz analysis leaks it a few bins.)
        let near = band_power(&x, fs, 320.0, 330.0);
        // Half the power in the tone, ≈ 1 % of the broadband half in 10 Hz there: ≈ 100×.
        assert!(tone > 20.0 * near, "tone {tone} vs neighbourhood {near}");
        let lo = band_power(&x, fs, 500.0, 1000.0);
        let hi = band_power(&x, fs, 1000.0, 2000.0);
        assert!((0.35..0.7).contains(&(hi / lo)), "octave ratio {}", hi / lo);
    }
}
