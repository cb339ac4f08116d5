//! FFT convolution and overlap-add rendering of time-stamped events.

use crate::error::{Result, SimError};
use crate::rir::RirSet;
use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::collections::HashMap;
use std::sync::Arc;

/// Linear convolution `signal * rir` (length `signal.len() + rir.len() − 1`) by real FFT.
pub fn fft_convolve(signal: &[f32], rir: &[f32]) -> Vec<f32> {
    let mut c = Convolver::new();
    let mut out = Vec::new();
    c.convolve(signal, rir, &mut out);
    out
}

/// Convolution with cached FFT plans and scratch buffers (one per thread).
#[derive(Default)]
pub struct Convolver {
    planner: RealFftPlanner<f32>,
    plans: HashMap<usize, (Arc<dyn RealToComplex<f32>>, Arc<dyn ComplexToReal<f32>>)>,
    a: Vec<f32>,
    b: Vec<f32>,
    sa: Vec<Complex<f32>>,
    sb: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
}

impl std::fmt::Debug for Convolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Convolver")
            .field("plans", &self.plans.len())
            .finish()
    }
}

impl Convolver {
    /// A convolver with no plans yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes `signal * rir` into `out` (resized to `signal.len() + rir.len() − 1`, or 0).
    pub fn convolve(&mut self, signal: &[f32], rir: &[f32], out: &mut Vec<f32>) {
        out.clear();
        if signal.is_empty() || rir.is_empty() {
            return;
        }
        let len = signal.len() + rir.len() - 1;
        // Power-of-two-times-small-prime sizes keep rustfft on its fast radix paths.
        let nfft = fast_len(len);
        let planner = &mut self.planner;
        let (fwd, inv) = self
            .plans
            .entry(nfft)
            .or_insert_with(|| {
                (
                    planner.plan_fft_forward(nfft),
                    planner.plan_fft_inverse(nfft),
                )
            })
            .clone();
        let bins = nfft / 2 + 1;
        self.a.clear();
        self.a.extend_from_slice(signal);
        self.a.resize(nfft, 0.0);
        self.b.clear();
        self.b.extend_from_slice(rir);
        self.b.resize(nfft, 0.0);
        self.sa.resize(bins, Complex::default());
        self.sb.resize(bins, Complex::default());
        self.scratch.resize(
            fwd.get_scratch_len().max(inv.get_scratch_len()),
            Complex::default(),
        );
        let _ = fwd.process_with_scratch(&mut self.a, &mut self.sa, &mut self.scratch);
        let _ = fwd.process_with_scratch(&mut self.b, &mut self.sb, &mut self.scratch);
        let scale = 1.0 / nfft as f32;
        for (x, y) in self.sa.iter_mut().zip(&self.sb) {
            *x = *x * *y * scale;
        }
        // realfft wants exactly real DC (and Nyquist) bins; rounding leaves ~1e-8 there.
        self.sa[0].im = 0.0;
        if nfft % 2 == 0 {
            if let Some(l) = self.sa.last_mut() {
                l.im = 0.0;
            }
        }
        let _ = inv.process_with_scratch(&mut self.sa, &mut self.a, &mut self.scratch);
        out.extend_from_slice(&self.a[..len]);
    }
}

/// Smallest `2^a · {1, 3, 5}` ≥ n.
fn fast_len(n: usize) -> usize {
    let p = n.next_power_of_two();
    [p, p / 4 * 3, p / 8 * 5]
        .into_iter()
        .filter(|&m| m >= n)
        .min()
        .unwrap_or(p)
}

/// A dry sound starting at sample `onset` of the output, heard through its own RIR set.
#[derive(Debug, Clone)]
pub struct Event {
    /// Start (samples) in the output buffer.
    pub onset: usize,
    /// Dry signal (f32 samples at the RIR sample rate).
    pub signal: Vec<f32>,
    /// One RIR per output channel.
    pub rirs: RirSet,
}

/// Renders `events` into `n_channels` buffers of `n_samples`: channel k is the sum over
/// events of `signal * rirs[k]`, placed at `onset` (overlap-add, truncated at the end).
/// Channels are computed in parallel, each summing its events in input order, so the result
/// does not depend on the thread count.
pub fn render_events(
    events: &[Event],
    n_channels: usize,
    n_samples: usize,
) -> Result<Vec<Vec<f32>>> {
    for (i, e) in events.iter().enumerate() {
        if e.rirs.n_channels() != n_channels {
            return Err(SimError::Mismatch {
                field: format!("events[{i}].rirs.rirs"),
                expected: n_channels,
                actual: e.rirs.n_channels(),
            });
        }
    }
    Ok((0..n_channels)
        .into_par_iter()
        .map_init(
            || (Convolver::new(), Vec::new()),
            |(conv, tmp), k| {
                let mut out = vec![0.0f32; n_samples];
                for e in events {
                    if e.onset >= n_samples {
                        continue;
                    }
                    conv.convolve(&e.signal, &e.rirs.rirs[k].samples, tmp);
                    for (o, v) in out[e.onset..].iter_mut().zip(tmp.iter()) {
                        *o += *v;
                    }
                }
                out
            },
        )
        .collect())
}
