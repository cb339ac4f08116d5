//! A stationary source's power spectrum at unit power, drawn or measured: the shape its late
//! field takes ([`super::Field`]) and the weights of its expected wet power.

use crate::noise::Density;
use crate::noise::spectrum::LogKnots;
use realfft::num_complex::Complex;

/// A source's power spectrum at unit power: drawn ([`Density`]) or measured.
pub(in crate::render) enum Psd {
    /// A [`Spectrum`]'s density.
    Drawn(Density),
    /// Power per bin of spacing `df` (Hz), summing to 1.
    Measured { per_bin: Vec<f64>, df: f64 },
}

impl Psd {
    /// The broadband power per Hz at `f_hz`.
    pub(super) fn broadband(&self, f_hz: f64) -> f64 {
        match self {
            Psd::Drawn(d) => d.broadband(f_hz),
            Psd::Measured { per_bin, df } => {
                let k = ((f_hz / df).round() as usize).min(per_bin.len().saturating_sub(1));
                per_bin.get(k).copied().unwrap_or(0.0) / df
            }
        }
    }

    /// Lines: (frequency Hz, share of the power).
    pub(super) fn tones(&self) -> &[(f64, f64)] {
        match self {
            Psd::Drawn(d) => &d.tones,
            Psd::Measured { .. } => &[],
        }
    }

    /// Power per bin of an `nfft`-point grid at `fs` (lines in their nearest bin).
    pub(super) fn per_bin(&self, bins: usize, df: f64) -> Vec<f64> {
        if let Psd::Measured { per_bin, df: d } = self
            && *d == df
            && per_bin.len() == bins
        {
            return per_bin.clone();
        }
        // Every bin across the 20-Hz high-pass, then from knots 1/128 octave apart.
        let exact_below = (40.0 / df) as usize;
        let mut knots = LogKnots::new(|f| self.broadband(f), exact_below.max(1) as f64 * df);
        let mut pi: Vec<f64> = (0..bins)
            .map(|k| {
                let f = k as f64 * df;
                df * if k < exact_below {
                    self.broadband(f)
                } else {
                    knots.at(f)
                }
            })
            .collect();
        pi[0] = 0.0;
        for &(f, share) in self.tones() {
            let k = ((f / df).round() as usize).min(bins - 1);
            pi[k] += share;
        }
        pi
    }
}

/// The power per bin of `x` on an `nfft`-point grid (Welch: Hann-windowed halves-overlapping
/// segments, averaged), normalised to sum to 1: a signal's shape for its late field.
pub(super) fn measured_psd(
    x: &[f32],
    nfft: usize,
    fs: f64,
    fwd: &dyn realfft::RealToComplex<f32>,
) -> Psd {
    let bins = nfft / 2 + 1;
    let df = fs / nfft as f64;
    let mut acc = vec![0.0f64; bins];
    let window: Vec<f32> = (0..nfft)
        .map(|i| (0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / nfft as f64).cos()) as f32)
        .collect();
    let (mut time, mut spec) = (vec![0.0f32; nfft], vec![Complex::default(); bins]);
    let mut scratch = vec![Complex::default(); fwd.get_scratch_len()];
    let mut start = 0;
    loop {
        let seg = &x[start.min(x.len())..(start + nfft).min(x.len())];
        for (i, t) in time.iter_mut().enumerate() {
            *t = seg.get(i).map_or(0.0, |v| v * window[i]);
        }
        let _ = fwd.process_with_scratch(&mut time, &mut spec, &mut scratch);
        acc.iter_mut()
            .zip(&spec)
            .for_each(|(a, c)| *a += c.norm_sqr() as f64);
        start += nfft / 2;
        if start + nfft / 2 >= x.len() {
            break;
        }
    }
    acc[0] = 0.0;
    let total: f64 = acc.iter().sum::<f64>().max(1e-300);
    acc.iter_mut().for_each(|a| *a /= total);
    Psd::Measured { per_bin: acc, df }
}
