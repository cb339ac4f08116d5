//! Octave-band crossover that recombines per-band RIRs into one broadband RIR.
//!
//! Band b (centre 125·2^b Hz) gets the zero-phase spectral weight
//! `W_b(f) = cos²(π/2 · (log2(f/125) − b))` for `|log2(f/125) − b| < 1`, with the first band
//! extended flat down to DC and the last flat up to Nyquist. Neighbouring weights are
//! cos²/sin² pairs, so `Σ_b W_b(f) = 1` at every frequency: if every band holds the same
//! signal, the crossover returns it unchanged (up to FFT rounding, ~1e-7). The filters are
//! zero-phase and therefore slightly non-causal (low bands ring ≈ ±20 ms around each
//! arrival); the FFT is padded by ≥ 4096 samples so that ringing never wraps into the RIR.

use crate::band::N_BANDS;
use crate::details::cache::SharedCache;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealToComplex};
use std::sync::Arc;

/// Octaves above 125 Hz: the crossover's frequency axis (−∞ at and below 0 Hz).
fn octaves(f_hz: f64) -> f64 {
    if f_hz > 0.0 {
        (f_hz / 125.0).log2()
    } else {
        f64::NEG_INFINITY
    }
}

/// Weight of band `b` at `x` octaves above 125 Hz: cos² ramps to the neighbouring bands,
/// flat below the lowest and above the highest.
fn weight_at(x: f64, b: usize) -> f64 {
    let d = x - b as f64;
    if (b == 0 && d <= 0.0) || (b == N_BANDS - 1 && d >= 0.0) {
        return 1.0;
    }
    if d.abs() >= 1.0 {
        0.0
    } else {
        (std::f64::consts::FRAC_PI_2 * d).cos().powi(2)
    }
}

/// Weight of band `b` at frequency `f_hz` (see the module doc).
pub fn band_weight(f_hz: f64, b: usize) -> f64 {
    weight_at(octaves(f_hz), b)
}

/// [`band_weight`] of every band at `f_hz`, with one logarithm (at most two are non-zero).
pub fn band_weights(f_hz: f64) -> [f64; N_BANDS] {
    let x = octaves(f_hz);
    std::array::from_fn(|b| weight_at(x, b))
}

/// FFT plans, weights and scratch for one RIR length; reuse it across calls.
pub struct Crossover {
    n: usize,
    fs: f64,
    fwd: Arc<dyn RealToComplex<f32>>,
    inv: Arc<dyn ComplexToReal<f32>>,
    weights: Arc<Vec<[f32; N_BANDS]>>,
    time: Vec<f32>,
    spec: Vec<Complex<f32>>,
    acc: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
}

impl std::fmt::Debug for Crossover {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Crossover")
            .field("n", &self.n)
            .field("fs", &self.fs)
            .finish()
    }
}

impl Crossover {
    /// Plans for RIRs of `n` samples at `fs` Hz.
    pub fn new(n: usize, fs: f64) -> Self {
        let nfft = (n + 4096).next_power_of_two();
        // Plans and weights are shared by every workspace (a renderer makes one per
        // recording and source group): planning and ~4,000 cos² weights cost a few transforms.
        let (fwd, inv) = crate::render::real_fft_plans(nfft);
        static WEIGHTS: SharedCache<(usize, u64), Vec<[f32; N_BANDS]>> = SharedCache::new(8);
        let weights = WEIGHTS.get_or_build((nfft, fs.to_bits()), || {
            (0..nfft / 2 + 1)
                .map(|k| {
                    let f = k as f64 * fs / nfft as f64;
                    std::array::from_fn(|b| band_weight(f, b) as f32)
                })
                .collect()
        });
        let bins = nfft / 2 + 1;
        let scratch_len = fwd.get_scratch_len().max(inv.get_scratch_len());
        Crossover {
            n,
            fs,
            fwd,
            inv,
            weights,
            time: vec![0.0; nfft],
            spec: vec![Complex::default(); bins],
            acc: vec![Complex::default(); bins],
            scratch: vec![Complex::default(); scratch_len],
        }
    }

    /// Whether this crossover was planned for `n` samples at `fs`.
    pub fn fits(&self, n: usize, fs: f64) -> bool {
        self.n == n && self.fs == fs
    }

    /// Combines the 8-lane interleaved band signals (lanes 0..7 = bands, lane 7 unused) into
    /// `out` (length n).
    pub fn apply(&mut self, lanes: &[[f32; 8]], out: &mut [f32]) {
        let nfft = self.time.len();
        self.acc.iter_mut().for_each(|c| *c = Complex::default());
        for b in 0..N_BANDS {
            if lanes.iter().all(|l| l[b] == 0.0) {
                continue;
            }
            for (t, l) in self.time.iter_mut().zip(lanes) {
                *t = l[b];
            }
            self.time[lanes.len()..].iter_mut().for_each(|t| *t = 0.0);
            // Lengths are fixed by construction, so the FFT cannot fail.
            let _ =
                self.fwd
                    .process_with_scratch(&mut self.time, &mut self.spec, &mut self.scratch);
            for ((a, s), w) in self.acc.iter_mut().zip(&self.spec).zip(self.weights.iter()) {
                *a += *s * w[b];
            }
        }
        // realfft requires real DC and Nyquist bins for the inverse.
        self.acc[0].im = 0.0;
        if let Some(last) = self.acc.last_mut() {
            last.im = 0.0;
        }
        let _ = self
            .inv
            .process_with_scratch(&mut self.acc, &mut self.time, &mut self.scratch);
        let scale = 1.0 / nfft as f32;
        for (o, t) in out.iter_mut().zip(&self.time) {
            *o = t * scale;
        }
    }
}
