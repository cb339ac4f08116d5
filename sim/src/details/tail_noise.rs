//! Stationary noise banks for the hybrid tail: white, and split into the seven octave bands.
//!
//! The hybrid tail of band b is `N_b(t) σ_b(t)`: band-limited Gaussian noise times a slowly
//! varying envelope (Schroeder's noise model of late reverberation; gpuRIR's diffuse tail).
//! Filtering an enveloped white noise per RIR costs one FFT per band and RIR; instead each
//! mic index gets one bank, filtered once per process, and every RIR reads it from its own
//! seeded offset. The bank is filtered circularly, so it is exactly periodic with period
//! `len` and any offset is a valid start. Envelopes are sampled every 64 samples (1.5 ms)
//! and change on the scale of RT60/60 dB ≥ 2 ms, far slower than the lowest band's
//! bandwidth (≈ 125 Hz), so enveloping after the filter equals filtering after the envelope
//! to within the envelope's own bandwidth.
//!
//! `N_b = IFFT(W_b · FFT(w))` with the crossover weights `W_b` of
//! [`crate::details::crossover::band_weight`] and one white sequence `w` per mic, so
//! `Σ_b N_b = w` exactly: equal envelopes in every band give white noise.

use crate::band::N_BANDS;
use crate::details::cache::SharedCache;
use crate::details::crossover::band_weight;
use crate::seed::{TAIL_BANK, TAIL_OFFSET};
use rand::RngExt;
use realfft::RealFftPlanner;
use std::sync::Arc;

/// Shortest bank (samples): 2^17, about 3 s at 44.1 kHz.
const MIN_LEN: usize = 1 << 17;
/// Seed of the white sequences (mixed with the mic index); fixed, so banks are a pure
/// function of (fs, length, mic) and may be cached and shared.
const BANK_SEED: u64 = 0x7a11_5eed_0000_0001;

/// 0, 1, …, 63 (see [`TailNoise::add_enveloped`]).
const RAMP: [f32; 64] = {
    let mut r = [0.0f32; 64];
    let mut i = 0;
    while i < 64 {
        r[i] = i as f32;
        i += 1;
    }
    r
};

/// One mic's noise bank: unit-variance white noise and its seven octave-band parts.
#[derive(Debug)]
pub struct TailNoise {
    white: Vec<f32>,
    bands: Vec<Vec<f32>>,
}

impl TailNoise {
    /// The bank length for RIR tails of up to `n` samples: a power of two ≥ max(2^17, 2n).
    pub fn len_for(n: usize) -> usize {
        (2 * n).next_power_of_two().max(MIN_LEN)
    }

    /// Builds the bank of mic index `mic` with `len` samples (a power of two) at `fs` Hz.
    pub fn new(fs: f64, len: usize, mic: usize) -> Self {
        let mut rng = sneak_seed::rng(BANK_SEED, TAIL_BANK, &[mic as u64]);
        // Box–Muller: two unit normals per pair of uniforms.
        let mut white = Vec::with_capacity(len + 1);
        while white.len() < len {
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            let r = (-2.0 * u1.ln()).sqrt();
            let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
            white.push(r * c);
            white.push(r * s);
        }
        white.truncate(len);
        let mut planner = RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(len);
        let inv = planner.plan_fft_inverse(len);
        let mut time = white.clone();
        let mut spec = fwd.make_output_vec();
        // Lengths match the plans, so the transforms cannot fail.
        let _ = fwd.process(&mut time, &mut spec);
        let mut band_spec = spec.clone();
        let bands = (0..N_BANDS)
            .map(|b| {
                for (k, (o, s)) in band_spec.iter_mut().zip(&spec).enumerate() {
                    *o = *s * (band_weight(k as f64 * fs / len as f64, b) / len as f64);
                }
                // realfft wants exactly real DC and Nyquist bins.
                band_spec[0].im = 0.0;
                if let Some(l) = band_spec.last_mut() {
                    l.im = 0.0;
                }
                let _ = inv.process(&mut band_spec, &mut time);
                time.iter().map(|&v| v as f32).collect()
            })
            .collect();
        TailNoise {
            white: white.into_iter().map(|v| v as f32).collect(),
            bands,
        }
    }

    /// The bank of mic index `mic` for tails of up to `n` samples at `fs`, built once per
    /// process and shared (≈ 10 ms and 4 MB per mic at 44.1 kHz); the last 32 banks are kept.
    pub fn shared(fs: f64, n: usize, mic: usize) -> Arc<TailNoise> {
        // Bounded (≈ 4 MB a bank at the usual length): enough for every mic of a few rigs at
        // one or two rates, without growing forever in a process that tries many rates.
        static CACHE: SharedCache<(u64, usize, usize), TailNoise> = SharedCache::new(32);
        let len = Self::len_for(n);
        CACHE.get_or_build((fs.to_bits(), len, mic), || TailNoise::new(fs, len, mic))
    }

    /// Period of the bank (samples).
    pub fn len(&self) -> usize {
        self.white.len()
    }

    /// Whether the bank is empty (never, for a built bank).
    pub fn is_empty(&self) -> bool {
        self.white.is_empty()
    }

    /// The white sequence (`band = None`) or octave band `b`.
    pub fn sequence(&self, band: Option<usize>) -> &[f32] {
        match band {
            None => &self.white,
            Some(b) => &self.bands[b.min(N_BANDS - 1)],
        }
    }

    /// The start offset that seed `seed` gives mic `m`: uniform over the period.
    pub fn offset(&self, seed: u64, m: usize) -> usize {
        (sneak_seed::derive(seed, TAIL_OFFSET, &[m as u64]) % self.len() as u64) as usize
    }

    /// Adds `seq[(offset + j) mod len] · env(j)` to `out[j]` for every j; `env` is evaluated
    /// at the first and last sample of each 64-sample block and linearly interpolated in
    /// between (envelopes are smooth on that scale).
    pub fn add_enveloped(
        &self,
        band: Option<usize>,
        offset: usize,
        out: &mut [f32],
        env: impl Fn(usize) -> f32,
    ) {
        let seq = self.sequence(band);
        let len = seq.len();
        for (q, chunk) in out.chunks_mut(64).enumerate() {
            let j0 = 64 * q;
            let s0 = env(j0);
            let s1 = env(j0 + chunk.len() - 1);
            let d = (s1 - s0) / (chunk.len() as f32 - 1.0).max(1.0);
            let start = (offset + j0) % len;
            let first = chunk.len().min(len - start);
            let (a, b) = chunk.split_at_mut(first);
            // `RAMP[t] = t` as a table keeps the loop free of int→float conversions, so it
            // vectorises.
            for ((o, v), t) in a.iter_mut().zip(&seq[start..]).zip(&RAMP) {
                *o += v * (s0 + d * t);
            }
            for ((o, v), t) in b.iter_mut().zip(seq).zip(&RAMP[first..]) {
                *o += v * (s0 + d * t);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_sum_to_the_white_sequence_and_split_the_power() {
        let t = TailNoise::new(44_100.0, 1 << 14, 0);
        let w = t.sequence(None);
        let var = w.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / w.len() as f64;
        assert!((var - 1.0).abs() < 0.05, "white variance {var}");
        for i in (0..w.len()).step_by(97) {
            let s: f32 = (0..N_BANDS).map(|b| t.sequence(Some(b))[i]).sum();
            assert!((s - w[i]).abs() < 1e-4, "sample {i}: {s} vs {}", w[i]);
        }
        // The 8 kHz band (4–16 kHz after the cos² skirts) carries far more power than the
        // 125 Hz band (DC–250 Hz), in proportion to their bandwidths.
        let p = |b: usize| {
            t.sequence(Some(b))
                .iter()
                .map(|v| (*v as f64).powi(2))
                .sum::<f64>()
        };
        assert!(p(6) > 20.0 * p(0), "{} vs {}", p(6), p(0));
    }

    #[test]
    fn shared_banks_are_identical_to_fresh_ones_and_differ_per_mic() {
        let a = TailNoise::shared(44_100.0, 1000, 1);
        let b = TailNoise::new(44_100.0, TailNoise::len_for(1000), 1);
        assert_eq!(a.sequence(Some(3)), b.sequence(Some(3)));
        let c = TailNoise::shared(44_100.0, 1000, 2);
        assert_ne!(a.sequence(None)[..64], c.sequence(None)[..64]);
    }

    #[test]
    fn enveloped_reads_wrap_around_the_period() {
        let t = TailNoise::new(44_100.0, 1 << 10, 0);
        let mut out = vec![0.0f32; 200];
        t.add_enveloped(None, 1000, &mut out, |_| 1.0);
        let w = t.sequence(None);
        assert_eq!(out[0], w[1000]);
        assert_eq!(out[30], w[(1000 + 30) % 1024]);
        assert_eq!(out[199], w[(1000 + 199) % 1024]);
    }
}
