//! Allen & Berkley (1979)'s DC-blocking high-pass, as in rir-generator.
//!
//! With W = 2π·100/fs, R = e^(−W), B1 = 2R cos W, B2 = −R², A1 = −(1 + R):
//! `y0[n] = B1 y0[n−1] + B2 y0[n−2] + x[n]`, output `y0[n] + A1 y0[n−1] + R y0[n−2]`
//! (a causal 2nd-order IIR with a double zero near DC), computed in f64.

/// Filters `x` in place at sample rate `fs` (Hz), cut-off 100 Hz.
pub fn allen_berkley(x: &mut [f32], fs: f64) {
    let w = 2.0 * std::f64::consts::PI * 100.0 / fs;
    let r1 = (-w).exp();
    let b1 = 2.0 * r1 * w.cos();
    let b2 = -r1 * r1;
    let a1 = -(1.0 + r1);
    let (mut y1, mut y2) = (0.0f64, 0.0f64);
    for v in x.iter_mut() {
        let y0 = b1 * y1 + b2 * y2 + *v as f64;
        *v = (y0 + a1 * y1 + r1 * y2) as f32;
        y2 = y1;
        y1 = y0;
    }
}

/// `|H(f)|²` of [`allen_berkley`] at `f_hz`:
/// `H(z) = (1 + A1 z⁻¹ + R z⁻²) / (1 − B1 z⁻¹ − B2 z⁻²)` on the unit circle.
pub fn allen_berkley_power_gain(f_hz: f64, fs: f64) -> f64 {
    use realfft::num_complex::Complex;
    let w = 2.0 * std::f64::consts::PI * 100.0 / fs;
    let r1 = (-w).exp();
    let (b1, b2, a1) = (2.0 * r1 * w.cos(), -r1 * r1, -(1.0 + r1));
    let z1 = Complex::from_polar(1.0, -2.0 * std::f64::consts::PI * f_hz / fs);
    let z2 = z1 * z1;
    let num = Complex::new(1.0, 0.0) + z1 * a1 + z2 * r1;
    let den = Complex::new(1.0, 0.0) - z1 * b1 - z2 * b2;
    (num / den).norm_sqr()
}
