//! FFT convolution and overlap-add rendering of time-stamped events.

use crate::details::cache::SharedCache;
use crate::error::{Result, SimError};
use crate::rir::RirSet;
use rayon::prelude::*;
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// A forward and an inverse real-FFT plan of one length.
pub type RealFftPlans = (Arc<dyn RealToComplex<f32>>, Arc<dyn ComplexToReal<f32>>);

/// The real-FFT plans of length `n`, planned once per process and shared by all threads
/// (planning computes ~n twiddle factors, as costly as a few transforms); the last 32 lengths
/// are kept (a render uses one or two).
pub fn real_fft_plans(n: usize) -> RealFftPlans {
    static CACHE: SharedCache<usize, RealFftPlans> = SharedCache::new(32);
    let p = CACHE.get_or_build(n, || {
        let mut planner = RealFftPlanner::<f32>::new();
        (planner.plan_fft_forward(n), planner.plan_fft_inverse(n))
    });
    (p.0.clone(), p.1.clone())
}

/// Smallest `2^a · 3^b · {1, 5}` ≥ n: a length on rustfft's fast radix-2/3 paths (a real
/// inverse FFT of 110,592 = 2¹²·3³ points costs 2.2 ns per point here, as 131,072 = 2¹⁷ does),
/// at most a few % above n where `2^a · {1, 3, 5}` wasted up to 25 %: a 2.5-s recording's
/// noise draws 110,592 bins' worth instead of 131,072.
pub fn fast_fft_len(n: usize) -> usize {
    let n = n.max(1);
    let mut best = n.next_power_of_two();
    let mut odd = 1usize; // 3^b, up to the first above n
    while odd < 3 * n {
        for base in [odd, 5 * odd] {
            if base > n {
                best = best.min(base);
                continue;
            }
            // The smallest base · 2^a ≥ n.
            let m = base << (n.div_ceil(base)).next_power_of_two().trailing_zeros();
            best = best.min(m);
        }
        odd *= 3;
    }
    best
}

/// Linear convolution `signal * rir` (length `signal.len() + rir.len() − 1`) by real FFT.
pub fn fft_convolve(signal: &[f32], rir: &[f32]) -> Vec<f32> {
    let mut c = Convolver::new();
    let mut out = Vec::new();
    c.convolve(signal, rir, &mut out);
    out
}

/// FFT convolution with reusable buffers (keep one per thread); plans are shared.
#[derive(Default)]
pub struct Convolver {
    time: Vec<f32>,
    spec: Vec<Complex<f32>>,
    signal_spec: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
}

impl std::fmt::Debug for Convolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Convolver").finish_non_exhaustive()
    }
}

impl Convolver {
    /// A convolver with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Writes `signal * rir` into `out` (resized to `signal.len() + rir.len() − 1`, or 0).
    pub fn convolve(&mut self, signal: &[f32], rir: &[f32], out: &mut Vec<f32>) {
        out.clear();
        if signal.is_empty() || rir.is_empty() {
            return;
        }
        let nfft = fast_fft_len(signal.len() + rir.len() - 1);
        let mut spec = std::mem::take(&mut self.signal_spec);
        self.spectrum(signal, nfft, &mut spec);
        self.convolve_spectrum(&spec, nfft, signal.len(), rir, out);
        self.signal_spec = spec;
    }

    /// The `nfft`-point spectrum of `x` zero-padded, scaled by 1/nfft (ready for
    /// [`Convolver::convolve_spectrum`]).
    pub fn spectrum(&mut self, x: &[f32], nfft: usize, spec: &mut Vec<Complex<f32>>) {
        let (fwd, _) = real_fft_plans(nfft);
        self.time.clear();
        self.time.extend_from_slice(&x[..x.len().min(nfft)]);
        self.time.resize(nfft, 0.0);
        spec.resize(nfft / 2 + 1, Complex::default());
        self.scratch
            .resize(fwd.get_scratch_len(), Complex::default());
        // Lengths match the plan, so the transform cannot fail.
        let _ = fwd.process_with_scratch(&mut self.time, spec, &mut self.scratch);
        let scale = 1.0 / nfft as f32;
        spec.iter_mut().for_each(|c| *c *= scale);
    }

    /// Writes `signal * rir` into `out` given the signal's scaled spectrum `signal_spec` at
    /// `nfft` ≥ `signal_len + rir.len() − 1` points: one forward and one inverse transform.
    pub fn convolve_spectrum(
        &mut self,
        signal_spec: &[Complex<f32>],
        nfft: usize,
        signal_len: usize,
        rir: &[f32],
        out: &mut Vec<f32>,
    ) {
        out.clear();
        if signal_len == 0 || rir.is_empty() {
            return;
        }
        let len = (signal_len + rir.len() - 1).min(nfft);
        let (fwd, inv) = real_fft_plans(nfft);
        self.time.clear();
        self.time.extend_from_slice(&rir[..rir.len().min(nfft)]);
        self.time.resize(nfft, 0.0);
        self.spec.resize(nfft / 2 + 1, Complex::default());
        self.scratch.resize(
            fwd.get_scratch_len().max(inv.get_scratch_len()),
            Complex::default(),
        );
        let _ = fwd.process_with_scratch(&mut self.time, &mut self.spec, &mut self.scratch);
        for (x, y) in self.spec.iter_mut().zip(signal_spec) {
            *x *= *y;
        }
        // realfft wants exactly real DC (and Nyquist) bins; rounding leaves ~1e-8 there.
        self.spec[0].im = 0.0;
        if nfft.is_multiple_of(2)
            && let Some(l) = self.spec.last_mut()
        {
            l.im = 0.0;
        }
        let _ = inv.process_with_scratch(&mut self.spec, &mut self.time, &mut self.scratch);
        out.extend_from_slice(&self.time[..len]);
    }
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
///
/// Each event's dry spectrum is computed once and shared by its channels (two transforms
/// per channel instead of three). Spectra are computed in parallel over events, then
/// channels in parallel, each summing its events in input order, so the result does not
/// depend on the thread count.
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
    let spectra: Vec<Option<(usize, Vec<Complex<f32>>)>> = events
        .par_iter()
        .map_init(Convolver::new, |conv, e| {
            let rir_len = e.rirs.rirs.iter().map(|r| r.samples.len()).max()?;
            if e.onset >= n_samples || e.signal.is_empty() || rir_len == 0 {
                return None;
            }
            let nfft = fast_fft_len(e.signal.len() + rir_len - 1);
            let mut spec = Vec::new();
            conv.spectrum(&e.signal, nfft, &mut spec);
            Some((nfft, spec))
        })
        .collect();
    Ok((0..n_channels)
        .into_par_iter()
        .map_init(
            || (Convolver::new(), Vec::new()),
            |(conv, tmp), k| {
                let mut out = vec![0.0f32; n_samples];
                for (e, s) in events.iter().zip(&spectra) {
                    let Some((nfft, spec)) = s else { continue };
                    conv.convolve_spectrum(
                        spec,
                        *nfft,
                        e.signal.len(),
                        &e.rirs.rirs[k].samples,
                        tmp,
                    );
                    for (o, v) in out[e.onset..].iter_mut().zip(tmp.iter()) {
                        *o += *v;
                    }
                }
                out
            },
        )
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `m` is `2^a · 3^b · {1, 5}`.
    fn smooth(mut m: usize) -> bool {
        for p in [2, 3] {
            while m.is_multiple_of(p) {
                m /= p;
            }
        }
        m == 1 || m == 5
    }

    #[test]
    fn fast_lengths_are_the_smallest_smooth_ones_and_near_n() {
        for n in 1..6_000 {
            let m = fast_fft_len(n);
            assert!(m >= n && smooth(m), "{n} -> {m}");
            assert!(!(n..m).any(smooth), "{n} -> {m}: a smaller one exists");
        }
        // A 2.5-s recording plus an early RIR, a 25-s one: within 3 % (2^a·{1,3,5}: 14–19 %).
        for n in [114_550, 110_250, 1_102_500] {
            let m = fast_fft_len(n);
            assert!((m as f64) < 1.03 * n as f64, "{n} -> {m}");
        }
    }
}
