//! The few filters the footstep model needs: RBJ biquads and a two-pole modal resonator.
//!
//! Both keep their state in `f64` and take and return `f32` samples (the crate's convention:
//! f64 for rates and coefficients, f32 for sample buffers). Neither allocates.

use std::f64::consts::PI;

/// Which response a [`Biquad`] has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BiquadKind {
    /// Second-order low-pass.
    Lowpass,
    /// Second-order high-pass.
    Highpass,
    /// Band-pass with 0 dB gain at the centre frequency ("constant 0 dB peak gain").
    Bandpass,
}

/// A second-order IIR section with coefficients from R. Bristow-Johnson's *Audio EQ Cookbook*.
///
/// With `w0 = 2π f0 / fs` and `α = sin(w0) / (2 Q)`:
///
/// | kind | b0 | b1 | b2 |
/// |---|---|---|---|
/// | low-pass | (1 − cos w0)/2 | 1 − cos w0 | (1 − cos w0)/2 |
/// | high-pass | (1 + cos w0)/2 | −(1 + cos w0) | (1 + cos w0)/2 |
/// | band-pass (0 dB peak) | α | 0 | −α |
///
/// and `a0 = 1 + α`, `a1 = −2 cos w0`, `a2 = 1 − α` for all three; every coefficient is divided
/// by `a0`. The section runs in transposed direct form II. The corner frequency is clamped to
/// `[1 Hz, 0.49 fs]` so that a jittered corner can never make the filter unstable.
///
/// - Allocates: nothing.
///
/// ```
/// use sneak_footsteps::sound::filter::{Biquad, BiquadKind};
/// let mut lp = Biquad::new(BiquadKind::Lowpass, 1000.0, 0.707, 44_100.0);
/// // DC passes a low-pass unchanged once it has settled.
/// let mut y = 0.0;
/// for _ in 0..2000 { y = lp.tick(1.0); }
/// assert!((y - 1.0).abs() < 1e-4);
/// ```
#[derive(Clone, Debug)]
pub struct Biquad {
    b0: f64,
    b1: f64,
    b2: f64,
    a1: f64,
    a2: f64,
    z1: f64,
    z2: f64,
}

impl Biquad {
    /// A biquad of the given kind at corner/centre frequency `f0_hz` and quality `q`, for sample
    /// rate `fs_hz`. State starts at zero.
    pub fn new(kind: BiquadKind, f0_hz: f64, q: f64, fs_hz: f64) -> Biquad {
        let f0 = f0_hz.clamp(1.0, 0.49 * fs_hz);
        let w0 = 2.0 * PI * f0 / fs_hz;
        let (sin_w0, cos_w0) = w0.sin_cos();
        let alpha = sin_w0 / (2.0 * q.max(1e-3));
        let (b0, b1, b2) = match kind {
            BiquadKind::Lowpass => ((1.0 - cos_w0) / 2.0, 1.0 - cos_w0, (1.0 - cos_w0) / 2.0),
            BiquadKind::Highpass => ((1.0 + cos_w0) / 2.0, -(1.0 + cos_w0), (1.0 + cos_w0) / 2.0),
            BiquadKind::Bandpass => (alpha, 0.0, -alpha),
        };
        let a0 = 1.0 + alpha;
        Biquad {
            b0: b0 / a0,
            b1: b1 / a0,
            b2: b2 / a0,
            a1: -2.0 * cos_w0 / a0,
            a2: (1.0 - alpha) / a0,
            z1: 0.0,
            z2: 0.0,
        }
    }

    /// Filters one sample.
    #[inline]
    pub fn tick(&mut self, x: f32) -> f32 {
        let x = f64::from(x);
        let y = self.b0 * x + self.z1;
        self.z1 = self.b1 * x - self.a1 * y + self.z2;
        self.z2 = self.b2 * x - self.a2 * y;
        y as f32
    }

    /// Filters a buffer in place.
    pub fn process(&mut self, buf: &mut [f32]) {
        for s in buf {
            *s = self.tick(*s);
        }
    }
}

/// A two-pole resonator: one decaying mode of a floor or a shoe.
///
/// `y[n] = sin θ · x[n] + 2 r cos θ · y[n−1] − r² · y[n−2]` with `θ = 2π f / fs` and
/// `r = 10^(−3 / (t60 · fs))`, so that a unit impulse rings as `r^n sin((n+1) θ)`: a sinusoid
/// of unit amplitude at `f` that falls by 60 dB in `t60` seconds (J. O. Smith, *Introduction to
/// Digital Filters*, "two-pole resonator"; the same element P. Cook's PhISEM drives).
///
/// - Allocates: nothing.
#[derive(Clone, Debug)]
pub struct Resonator {
    g: f64,
    c1: f64,
    c2: f64,
    y1: f64,
    y2: f64,
}

impl Resonator {
    /// A resonator at `freq_hz` whose impulse response decays by 60 dB in `t60_s`.
    pub fn new(freq_hz: f64, t60_s: f64, fs_hz: f64) -> Resonator {
        let theta = 2.0 * PI * freq_hz.clamp(1.0, 0.49 * fs_hz) / fs_hz;
        let r = 10f64.powf(-3.0 / (t60_s.max(1e-4) * fs_hz));
        Resonator {
            g: theta.sin(),
            c1: 2.0 * r * theta.cos(),
            c2: -r * r,
            y1: 0.0,
            y2: 0.0,
        }
    }

    /// Filters one sample.
    #[inline]
    pub fn tick(&mut self, x: f32) -> f32 {
        let y = self.g * f64::from(x) + self.c1 * self.y1 + self.c2 * self.y2;
        self.y2 = self.y1;
        self.y1 = y;
        y as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resonator_impulse_rings_at_its_frequency_and_decays_60_db_in_t60() {
        let fs = 44_100.0;
        let mut r = Resonator::new(441.0, 0.1, fs);
        let n = 4410; // 0.1 s
        let y: Vec<f32> = (0..=n)
            .map(|i| r.tick(if i == 0 { 1.0 } else { 0.0 }))
            .collect();
        // First period's peak is ~1, and after t60 the envelope is ~1e-3.
        let first = y[..100].iter().fold(0f32, |m, v| m.max(v.abs()));
        let last = y[n - 100..].iter().fold(0f32, |m, v| m.max(v.abs()));
        // (The first peak, a quarter period in, has already decayed by r^24 ≈ 0.96.)
        assert!((first - 0.963).abs() < 0.01, "first-period peak {first}");
        assert!((last / first - 1e-3).abs() < 3e-4, "decay {}", last / first);
        // Zero crossings: 441 Hz gives 2 crossings every 100 samples.
        let crossings = y
            .windows(2)
            .filter(|w| w[0].signum() != w[1].signum())
            .count();
        assert!((crossings as i64 - 88).abs() <= 2, "{crossings} crossings");
    }

    #[test]
    fn highpass_blocks_dc_and_bandpass_peaks_at_zero_db() {
        let fs = 44_100.0;
        let mut hp = Biquad::new(BiquadKind::Highpass, 500.0, 0.707, fs);
        let mut y = 1.0;
        for _ in 0..5000 {
            y = hp.tick(1.0);
        }
        assert!(y.abs() < 1e-4);
        let mut bp = Biquad::new(BiquadKind::Bandpass, 1000.0, 2.0, fs);
        let peak = (0..20_000)
            .map(|n| bp.tick((2.0 * PI * 1000.0 * n as f64 / fs).sin() as f32))
            .skip(10_000)
            .fold(0f32, |m, v| m.max(v.abs()));
        assert!((peak - 1.0).abs() < 0.01, "band-pass peak gain {peak}");
    }
}
