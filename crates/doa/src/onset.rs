//! Step onsets: the frames that carry a sound's direct path.
//!
//! A footstep's first few milliseconds reach the mics straight from the floor; its
//! reflections (the ceiling from above, the walls near the horizon) follow within tens of
//! milliseconds and, in a reverberant room, carry as much energy as the direct sound. The ear
//! localises by the first wavefront (the precedence effect; Litovsky et al. 1999, "The
//! precedence effect", JASA 106(4)); so does this weighting. A frame's weight is how much its
//! level rises over the two frames before it,
//!
//! `r_t = max(0, ℓ_t − max(ℓ_{t−1}, ℓ_{t−2}))`, `ℓ_t = ln Σ_m Σ_{k ≥ k₀} |X_m(k, t)|²`
//!
//! (nepers of power; k₀ the GCC-PHAT floor bin, `r_0 = 0`): steady fans and HVAC rise by
//! nothing, a decaying tail by nothing, a step's onset by its level over what was sounding
//! before. With the STFT's 2.9-ms hop the rise spans 6–9 ms, shorter than a footstep's
//! early reflections from a wall a metre or more away.
//!
//! Measured (issue 24, a Python prototype of a clip-level SRP-PHAT over the floor on the
//! transient-masked cross-spectra): onset weights brought the other generator's held-out near/far
//! from 72 to 81 % at the 1.7-m threshold and its azimuth error from 20° to 15°.

use realfft::num_complex::Complex;

use crate::stft::N_BINS;

/// Onset weights `r_t` (nepers) of a clip's frames (`frames[m]` laid out `[frame][bin]`, `t`
/// frames), from bin `min_bin` up.
pub fn onset_weights(frames: &[Vec<Complex<f32>>], t: usize, min_bin: usize) -> Vec<f32> {
    let k0 = min_bin.min(N_BINS);
    let level: Vec<f64> = (0..t)
        .map(|f| {
            let p: f64 = frames
                .iter()
                .map(|ch| {
                    ch[f * N_BINS + k0..(f + 1) * N_BINS]
                        .iter()
                        .map(|x| x.norm_sqr() as f64)
                        .sum::<f64>()
                })
                .sum();
            // Digital silence: −∞ would make the next frame's rise infinite.
            (p + 1e-30).ln()
        })
        .collect();
    (0..t)
        .map(|f| {
            let before = match f {
                0 => return 0.0,
                1 => level[0],
                _ => level[f - 1].max(level[f - 2]),
            };
            (level[f] - before).max(0.0) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stft::{HOP, Stft};
    use crate::test_signals::noise;

    fn frames(x: &[f32]) -> (Vec<Vec<Complex<f32>>>, usize) {
        let (re, im) = Stft::new().process(x);
        let t = re.len() / N_BINS;
        let mut v = vec![Complex::new(0.0f32, 0.0); t * N_BINS];
        for k in 0..N_BINS {
            for f in 0..t {
                v[f * N_BINS + k] = Complex::new(re[k * t + f], im[k * t + f]);
            }
        }
        (vec![v], t)
    }

    /// Steady noise with a 40-dB burst from sample 20,000: the weights peak within four hops of
    /// the burst's start, and neither the steady noise nor the burst's decay weighs a hundredth
    /// of it per frame.
    #[test]
    fn a_burst_onset_is_weighted_and_steady_noise_and_decay_are_not() {
        let n = 44_100;
        let bed = noise(n, 3);
        let burst = noise(n, 4);
        let start = 20_000;
        let x: Vec<f32> = (0..n)
            .map(|i| {
                let b = if i >= start {
                    10.0 * (-((i - start) as f32) / 2_000.0).exp() * burst[i]
                } else {
                    0.0
                };
                0.1 * bed[i] + b
            })
            .collect();
        let (fr, t) = frames(&x);
        let r = onset_weights(&fr, t, 4);
        let peak = (0..t).max_by(|&a, &b| r[a].total_cmp(&r[b])).unwrap();
        let onset_frame = start / HOP;
        assert!(
            peak.abs_diff(onset_frame) <= 4,
            "peak at frame {peak}, onset at {onset_frame}"
        );
        assert!(r[peak] > 3.0, "rise {} Np", r[peak]);
        // Noise frames fluctuate by a few per cent; the burst rises by several nepers.
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
        let steady = mean(&r[10..onset_frame - 8]);
        let decay = mean(&r[onset_frame + 8..t - 8]);
        assert!(steady < 0.01 * r[peak], "steady {steady} per frame");
        assert!(decay < 0.01 * r[peak], "decay {decay} per frame");
    }
}
