//! Clothing rustle: a quiet, broadband, crackly body sound for very quiet gait.

use super::analysis::db_spl_to_pa;
use super::filter::{Biquad, BiquadKind};
use super::synth::{gauss, rms};
use rand::{Rng, RngExt};

/// Mean rate of rustle micro-events, 1/s.
const EVENT_RATE_HZ: f64 = 40.0;

/// `duration_s` of clothing rustle with RMS `rms_db` (dB SPL re 20 µPa at 1 m), at `fs_hz`.
///
/// A crumpling-type process (Fontana & Bresin 2003; Cook's PhISEM): micro-events arrive as a
/// Poisson process at 40 /s; each is a Gaussian-noise burst with an exponential decay of
/// 3–15 ms and an amplitude drawn from a power law (`u^(−1/1.5)`, clipped at 8×). The sum is
/// band-passed to 600–6000 Hz (2nd-order high- and low-pass) and scaled to `rms_db` over the
/// whole duration. Typical levels: 25–35 dB SPL at 1 m (below a sneaky scuff). Radiate it from
/// 0.5–1.5 m height, not from the floor.
///
/// Returns an empty vector for `duration_s <= 0`.
///
/// - Allocates: the output.
///
/// ```
/// use rand::SeedableRng;
/// use sneak_footsteps::sound::{clothing_rustle, pa_to_db_spl};
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
/// let r = clothing_rustle(1.0, 30.0, 44_100.0, &mut rng);
/// assert_eq!(r.len(), 44_100);
/// let rms = (r.iter().map(|v| v * v).sum::<f32>() / r.len() as f32).sqrt();
/// assert!((pa_to_db_spl(rms) - 30.0).abs() < 0.01);
/// ```
pub fn clothing_rustle<R: Rng + ?Sized>(
    duration_s: f64,
    rms_db: f32,
    fs_hz: f64,
    rng: &mut R,
) -> Vec<f32> {
    if !(duration_s > 0.0 && fs_hz > 0.0) {
        return Vec::new();
    }
    let n = (duration_s * fs_hz).round() as usize;
    let mut out = vec![0f32; n];
    let mut t_s = 0.0;
    loop {
        let u: f64 = rng.random_range(f64::EPSILON..1.0);
        t_s += -u.ln() / EVENT_RATE_HZ;
        let start = (t_s * fs_hz) as usize;
        if start >= n {
            break;
        }
        let tau_s = rng.random_range(0.003..=0.015);
        let a = rng
            .random_range(f32::EPSILON..1.0)
            .powf(-1.0 / 1.5)
            .min(8.0);
        let len = ((5.0 * tau_s * fs_hz) as usize).min(n - start);
        for (i, o) in out[start..start + len].iter_mut().enumerate() {
            *o += a * gauss(rng) * (-(i as f64) / (tau_s * fs_hz)).exp() as f32;
        }
    }
    Biquad::new(
        BiquadKind::Highpass,
        600.0,
        std::f64::consts::FRAC_1_SQRT_2,
        fs_hz,
    )
    .process(&mut out);
    Biquad::new(
        BiquadKind::Lowpass,
        6000.0,
        std::f64::consts::FRAC_1_SQRT_2,
        fs_hz,
    )
    .process(&mut out);
    let r = rms(&out);
    if r > 0.0 {
        let g = db_spl_to_pa(rms_db) / r;
        for v in &mut out {
            *v *= g;
        }
    }
    out
}
