//! Level conversions and band energies, for calibrating and testing footstep sounds.

use realfft::RealFftPlanner;

/// Reference pressure of dB SPL, Pa.
pub const P_REF_PA: f32 = 20e-6;

/// dB SPL (re 20 µPa) to pressure in Pa: `p = 20 µPa · 10^(L/20)`.
///
/// ```
/// use sneak_footsteps::sound::db_spl_to_pa;
/// assert!((db_spl_to_pa(94.0) - 1.0).abs() < 0.003);
/// ```
pub fn db_spl_to_pa(level_db: f32) -> f32 {
    P_REF_PA * 10f32.powf(level_db / 20.0)
}

/// Pressure in Pa to dB SPL (re 20 µPa): `L = 20 log10(p / 20 µPa)`.
pub fn pa_to_db_spl(p_pa: f32) -> f32 {
    20.0 * (p_pa.abs().max(1e-30) / P_REF_PA).log10()
}

/// Energy of `x` (Pa) between `lo_hz` and `hi_hz`, in Pa²·s.
///
/// Computed with a real FFT of `x` zero-padded to the next power of two and Parseval's
/// theorem: `E = (1 / (N fs)) Σ_k w_k |X_k|²` over the bins with `lo_hz ≤ f_k < hi_hz`, where
/// `w_k = 2` except for the DC and Nyquist bins (`w = 1`). Over `0..∞` it equals
/// `Σ x² / fs`.
///
/// - Allocates: the FFT buffers.
///
/// ```
/// use sneak_footsteps::sound::band_energy;
/// let fs = 44_100.0;
/// let tone: Vec<f32> = (0..4410).map(|n| (2.0 * std::f64::consts::PI * 1000.0 * n as f64 / fs).sin() as f32).collect();
/// let total = band_energy(&tone, fs, 0.0, f64::INFINITY);
/// assert!((total - 0.05).abs() < 1e-3); // 0.1 s of a unit sine: 0.5 × 0.1 Pa²·s
/// assert!(band_energy(&tone, fs, 900.0, 1100.0) > 0.95 * total);
/// ```
pub fn band_energy(x: &[f32], fs_hz: f64, lo_hz: f64, hi_hz: f64) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len().next_power_of_two().max(2);
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut input = fft.make_input_vec();
    for (i, v) in input.iter_mut().zip(x) {
        *i = f64::from(*v);
    }
    let mut spec = fft.make_output_vec();
    fft.process(&mut input, &mut spec)
        .expect("buffers come from the same plan");
    let df = fs_hz / n as f64;
    let mut e = 0.0;
    for (k, c) in spec.iter().enumerate() {
        let f = k as f64 * df;
        if f >= lo_hz && f < hi_hz {
            let w = if k == 0 || k == n / 2 { 1.0 } else { 2.0 };
            e += w * c.norm_sqr();
        }
    }
    e / (n as f64 * fs_hz)
}
