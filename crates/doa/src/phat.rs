//! GCC-PHAT, once: the generalised cross-correlation with the phase transform (Knapp & Carter
//! 1976, "The generalized correlation method for estimation of time delay", IEEE TASSP 24(4)).
//!
//! For two spectra X_a, X_b of an N-point real FFT (bins k = 0 … N/2):
//!
//! `G_ab(k) = X_a(k) X_b*(k) / |X_a(k) X_b*(k)|`  (0 where `|X_a X_b*|` ≤ the floor, or k below
//! the lowest bin kept),
//!
//! `g_ab(τ) = (1/N) Σ_{k=0}^{N−1} G_ab(k) e^{+2πi k τ / N}`  (G over the negative bins is the
//! conjugate mirror, so g is real), for τ = −L … L.
//!
//! `X_a X_b*` is the spectrum of the cross-correlation `r_ab(τ) = Σ_t x_a(t + τ) x_b(t)`: if
//! mic a hears the sound d samples after mic b (`x_a(t) = x_b(t − d)`), `r_ab` and `g_ab` peak
//! at **τ = +d = t_a − t_b** — the lag sign of [`crate::pairs`] — and `g_ba(τ) = g_ab(−τ)`.
//! PHAT keeps only the phase of every bin, so a pure delay gives a peak of height ≈ 1 (exactly 1
//! for a circular one) whatever the spectrum's colour: the peak is sharp in reverberant rooms,
//! and its height is comparable across clips and pairs.
//!
//! [`Correlator`] computes g for one pair of spectra; it serves the per-frame maps of
//! [`crate::gcc::PairGeometry`] (512-point STFT frames) and the whole-clip correlations of
//! [`ClipGcc`] (one FFT of the zero-padded clip) that the classical baselines steer.

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner};
use std::sync::Arc;

/// Which bins the whitening keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weighting {
    /// Bins below this one are left out (0: all). Room noise, fans and HVAC put most of their
    /// power below a few hundred hertz, footsteps are broadband, and PHAT gives every bin the
    /// same weight whatever its SNR.
    pub min_bin: usize,
    /// A bin whose `|X_a X_b*|` is at most this carries no phase worth whitening (digital
    /// silence, a band the signal does not reach) and counts 0. An absolute level of the
    /// product of the two spectra, so it depends on the FFT length and the signals' scale.
    pub floor: f32,
}

/// A spectrum prepared for PHAT once per mic: per bin the unit phasor `X / |X|` (0 where X
/// is 0) and `|X|`. A pair's whitened cross-spectrum is then `u_a ū_b` wherever
/// `|X_a| |X_b|` (= `|X_a X_b*|`) clears the floor: one square root and division per bin and
/// mic instead of per bin and pair ([`accumulate_units`]).
pub struct UnitSpectrum {
    /// `X / |X|` per bin.
    pub unit: Vec<Complex<f32>>,
    /// `|X|` per bin.
    pub mag: Vec<f32>,
}

impl UnitSpectrum {
    /// Of the bins `x` (any layout: bin by bin).
    pub fn new(x: &[Complex<f32>]) -> UnitSpectrum {
        let mag: Vec<f32> = x.iter().map(|c| c.norm_sqr().sqrt()).collect();
        let unit = x
            .iter()
            .zip(&mag)
            .map(|(c, &m)| {
                if m > 0.0 {
                    c / m
                } else {
                    Complex::new(0.0, 0.0)
                }
            })
            .collect();
        UnitSpectrum { unit, mag }
    }
}

/// The same bins of a [`UnitSpectrum`]: (unit phasors, magnitudes).
pub type UnitBins<'a> = (&'a [Complex<f32>], &'a [f32]);

/// GCC-PHAT of pairs of N-point spectra, with its inverse FFT and buffers (reusable).
pub struct Correlator {
    n: usize,
    ifft: Arc<dyn ComplexToReal<f32>>,
    spec: Vec<Complex<f32>>,
    time: Vec<f32>,
    scratch: Vec<Complex<f32>>,
    /// A weight of 1 per bin: [`Correlator::correlate`]'s weights.
    ones: Vec<f32>,
}

impl Correlator {
    /// For N-point spectra (N even).
    pub fn new(n: usize) -> Self {
        Correlator::with_plan(RealFftPlanner::<f32>::new().plan_fft_inverse(n))
    }

    /// With an inverse FFT planned already (its length is N).
    pub fn with_plan(ifft: Arc<dyn ComplexToReal<f32>>) -> Self {
        Correlator {
            n: ifft.len(),
            spec: ifft.make_input_vec(),
            time: ifft.make_output_vec(),
            scratch: ifft.make_scratch_vec(),
            ones: vec![1.0; ifft.len() / 2 + 1],
            ifft,
        }
    }

    /// `g_ab(τ)` for τ = −L … L (`max_lag` = L < N/2), in that order, of the spectra `a` and
    /// `b` (bins 0 … N/2; see the module doc).
    pub fn correlate(
        &mut self,
        a: &[Complex<f32>],
        b: &[Complex<f32>],
        w: Weighting,
        max_lag: usize,
    ) -> impl Iterator<Item = f32> + '_ {
        let ones = std::mem::take(&mut self.ones);
        self.whiten(a, b, w, &ones);
        self.ones = ones;
        self.lags(max_lag)
    }

    /// [`Correlator::correlate`] with bin k's whitened cross-spectrum scaled by `bin_weights[k]`
    /// (e.g. the share of the bin's power that is a transient's; bins 0 … N/2).
    pub fn correlate_weighted(
        &mut self,
        a: &[Complex<f32>],
        b: &[Complex<f32>],
        w: Weighting,
        bin_weights: &[f32],
        max_lag: usize,
    ) -> impl Iterator<Item = f32> + '_ {
        self.whiten(a, b, w, bin_weights);
        self.lags(max_lag)
    }

    /// `Σ_f s_f g_ab,f(τ)` for τ = −L … L: the whitened cross-spectra of several frames
    /// `(a_f, b_f, bin weights_f, s_f)` summed (each as in [`Correlator::correlate_weighted`],
    /// scaled by `s_f`) before one inverse transform — the frames' maps pooled for the cost of
    /// one.
    pub fn correlate_pooled<'f>(
        &mut self,
        frames: impl IntoIterator<Item = (&'f [Complex<f32>], &'f [Complex<f32>], &'f [f32], f32)>,
        w: Weighting,
        max_lag: usize,
    ) -> impl Iterator<Item = f32> + '_ {
        self.clear();
        for (a, b, bw, scale) in frames {
            self.accumulate(a, b, w, bw, scale);
        }
        self.transform();
        self.lags(max_lag)
    }

    /// `g(τ)` for τ = −L … L of a cross-spectrum summed elsewhere (bins 0 … N/2, e.g. by
    /// [`accumulate_units`]).
    pub fn correlate_spectrum(
        &mut self,
        spec: &[Complex<f32>],
        max_lag: usize,
    ) -> impl Iterator<Item = f32> + '_ {
        assert_eq!(
            spec.len(),
            self.spec.len(),
            "a spectrum of {} bins for a {}-point correlator",
            spec.len(),
            self.n
        );
        self.spec.copy_from_slice(spec);
        self.transform();
        self.lags(max_lag)
    }

    /// Fills `spec` with the weighted, whitened cross-spectrum of `a` and `b` and transforms it.
    fn whiten(
        &mut self,
        a: &[Complex<f32>],
        b: &[Complex<f32>],
        w: Weighting,
        bin_weights: &[f32],
    ) {
        self.clear();
        self.accumulate(a, b, w, bin_weights, 1.0);
        self.transform();
    }

    /// Zeroes `spec`.
    fn clear(&mut self) {
        self.spec
            .iter_mut()
            .for_each(|s| *s = Complex::new(0.0, 0.0));
    }

    /// Adds `scale` × the weighted, whitened cross-spectrum of `a` and `b` to `spec`.
    fn accumulate(
        &mut self,
        a: &[Complex<f32>],
        b: &[Complex<f32>],
        w: Weighting,
        bin_weights: &[f32],
        scale: f32,
    ) {
        let n = self.n;
        assert!(
            a.len() == self.spec.len()
                && b.len() == self.spec.len()
                && bin_weights.len() == a.len(),
            "spectra of {} and {} bins and {} weights for a {n}-point correlator",
            a.len(),
            b.len(),
            bin_weights.len()
        );
        let kept = w.min_bin.min(self.spec.len());
        let high = &mut self.spec[kept..];
        for (((s, x), y), bw) in high
            .iter_mut()
            .zip(&a[kept..])
            .zip(&b[kept..])
            .zip(&bin_weights[kept..])
        {
            let c = x * y.conj();
            // |c| as √(re² + im²): libm's overflow-safe hypot costs more than the whole
            // transform here, and a product of audio spectra is far from f32's range.
            let m = c.norm_sqr().sqrt();
            // (Branch-free, so the loop vectorises; a bin at or under the floor counts 0.)
            let g = if m > w.floor {
                scale * bw / (m * n as f32)
            } else {
                0.0
            };
            *s += c * g;
        }
    }

    /// The inverse transform of `spec` into `time`.
    fn transform(&mut self) {
        // realfft wants exactly real DC and Nyquist bins.
        self.spec[0].im = 0.0;
        if let Some(last) = self.spec.last_mut() {
            last.im = 0.0;
        }
        // Lengths are the plan's own, so this cannot fail.
        let _ = self
            .ifft
            .process_with_scratch(&mut self.spec, &mut self.time, &mut self.scratch);
    }

    /// The transform's lags −L … L.
    fn lags(&self, max_lag: usize) -> impl Iterator<Item = f32> + '_ {
        let n = self.n;
        let l = max_lag as isize;
        let time = &self.time;
        (-l..=l).map(move |tau| time[tau.rem_euclid(n as isize) as usize])
    }
}

/// Adds `scale` × the weighted, whitened cross-spectrum of one frame of two mics to `spec`
/// (bins 0 … N/2 of an `n`-point transform): `a`, `b` are the frame's bins of their
/// [`UnitSpectrum`]s (unit phasors, magnitudes), `bin_weights` each bin's weight (none: 1).
/// A bin at or under `w.floor` counts 0, bins under `w.min_bin` are left alone. What
/// [`Correlator::correlate_pooled`] sums, from spectra whitened once per mic: a frame of M
/// mics is whitened M times, not once per pair.
pub fn accumulate_units(
    spec: &mut [Complex<f32>],
    (ua, ma): UnitBins,
    (ub, mb): UnitBins,
    bin_weights: Option<&[f32]>,
    scale: f32,
    n: usize,
    w: Weighting,
) {
    assert!(
        ua.len() == spec.len()
            && ub.len() == ua.len()
            && bin_weights.is_none_or(|b| b.len() == ua.len()),
        "spectra of {} and {} bins for {} accumulated bins",
        ua.len(),
        ub.len(),
        spec.len(),
    );
    let g0 = scale / n as f32;
    let kept = w.min_bin.min(spec.len());
    let bins = spec[kept..]
        .iter_mut()
        .zip(&ua[kept..])
        .zip(&ub[kept..])
        .zip(&ma[kept..])
        .zip(&mb[kept..]);
    // (Branch-free, so the loops vectorise; a bin at or under the floor counts 0. A weight
    // of 1 is left out: g0 · 1 is g0.)
    match bin_weights {
        Some(bw) => {
            for (((((s, x), y), mx), my), b) in bins.zip(&bw[kept..]) {
                let g = if mx * my > w.floor { g0 * b } else { 0.0 };
                *s += x * y.conj() * g;
            }
        }
        None => {
            for ((((s, x), y), mx), my) in bins {
                let g = if mx * my > w.floor { g0 } else { 0.0 };
                *s += x * y.conj() * g;
            }
        }
    }
}

/// A bin of whole-clip spectra below this `|X_a X_b*|` counts 0 in [`ClipGcc`] (the clip's
/// FFT is ~256 times longer than a frame's and reads the audio as recorded, not normalised,
/// so its floor sits higher than [`crate::gcc::FRAME_FLOOR`]).
pub const CLIP_FLOOR: f32 = 1e-12;

/// Whole-clip GCC-PHAT of every pair of a clip's channels: each channel's spectrum computed
/// once (size N: the next power of two ≥ 2 × length, so the correlation does not wrap), then
/// `g_ab(τ)` per pair on demand ([`ClipGcc::xcorr`]).
pub struct ClipGcc {
    spectra: Vec<Vec<Complex<f32>>>,
    ifft: Arc<dyn ComplexToReal<f32>>,
}

impl ClipGcc {
    /// The spectra of `channels` (equal lengths).
    pub fn new(channels: &[Vec<f32>]) -> ClipGcc {
        let len = channels.first().map_or(1, Vec::len);
        let n = (2 * len).next_power_of_two();
        let mut planner = RealFftPlanner::<f32>::new();
        let fft = planner.plan_fft_forward(n);
        let spectra = channels
            .iter()
            .map(|c| {
                let mut inp = vec![0.0; n];
                inp[..c.len()].copy_from_slice(c);
                let mut out = fft.make_output_vec();
                let _ = fft.process(&mut inp, &mut out);
                out
            })
            .collect();
        ClipGcc {
            spectra,
            ifft: planner.plan_fft_inverse(n),
        }
    }

    /// `g_ab(τ)` for τ = −L … L (index τ + L), all bins, [`CLIP_FLOOR`]: peaks at
    /// τ = t_a − t_b.
    pub fn xcorr(&self, a: usize, b: usize, max_lag: usize) -> Vec<f32> {
        let (sa, sb) = (&self.spectra[a], &self.spectra[b]);
        let w = Weighting {
            min_bin: 0,
            floor: CLIP_FLOOR,
        };
        Correlator::with_plan(self.ifft.clone())
            .correlate(sa, sb, w, max_lag)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_signals::noise;

    #[test]
    fn a_pure_delay_peaks_at_plus_the_delay_with_height_one() {
        let s = noise(4000, 5);
        // Mic a hears the sound 7 samples after mic b.
        let a: Vec<f32> = (0..4000)
            .map(|i| if i >= 7 { s[i - 7] } else { 0.0 })
            .collect();
        let g = ClipGcc::new(&[a, s]);
        let r = g.xcorr(0, 1, 20);
        let peak = (0..r.len()).max_by(|&i, &j| r[i].total_cmp(&r[j])).unwrap();
        assert_eq!(peak as isize - 20, 7);
        assert!(r[peak] > 0.9 && r[peak] <= 1.0 + 1e-4, "{}", r[peak]);
        // Swapping the pair mirrors the lags: g_ba(τ) = g_ab(−τ).
        let back = g.xcorr(1, 0, 20);
        for (q, v) in back.iter().enumerate() {
            assert!((v - r[40 - q]).abs() < 1e-5, "{q}: {v} {}", r[40 - q]);
        }
    }
}
