//! Per-frame GCC-PHAT over every mic pair, limited to the array's lag range: the room-robust
//! phase input of the DCASE SELD baseline for microphone arrays (Politis et al. 2021) and of
//! Cross3D / SRP-DNN. Unlike a spectrogram it keeps only inter-mic timing, which is what
//! generalises across rooms (the spectra's colour is the room's and the floor's).
//!
//! For frame t and pair (i, j) with i < j, from the same centred STFT as the spectrogram
//! features (n_fft N = 512, hop 128, [`crate::stft::Stft`]), the GCC-PHAT of [`crate::phat`]:
//!
//! `g_ij(τ, t) = (1/N) Σ_k  X_i(k, t) X_j*(k, t) / |X_i X_j*| · e^{+2πi k τ / N}`,  |τ| ≤ L,
//!
//! so a sound that reaches mic i τ samples after mic j peaks at +τ (≈ 1 for a pure delay), and
//! `g_ji(τ) = g_ij(−τ)`. L is the largest mic distance in samples plus [`LAG_MARGIN`]. Stored as
//! `[pair][lag][frame]` (lag index τ + L), pairs in the order (0,1), (0,2), …, (M−2, M−1).
//!
//! A layout symmetry ([`crate::symmetry`]) permutes the channels; [`PairGeometry::permute`]
//! applies it to the features directly (pairs reordered, lags reversed where a pair's order
//! flips), so augmented features never need recomputing.

use crate::Layout;
use crate::elevation::ElevationProfile;
use crate::levels::MicLevels;
use crate::pairs::{all_pairs, lag_bound, max_distance};
use crate::phat::{Correlator, UnitSpectrum, Weighting, accumulate_units};
use crate::stft::{N_BINS, N_FFT, Stft, n_frames};
use crate::symmetry::Symmetry;
use realfft::num_complex::Complex;

/// Extra lags beyond the geometric maximum: the windowed frames smear a delay by ±1 sample
/// and mounted mics sit a few mm off their nominal place.
pub const LAG_MARGIN: usize = 2;

/// A frame's bin whose `|X_i X_j*|` is at most this counts 0 ([`Weighting::floor`]): frames of
/// RMS-normalised clips, where only digital silence comes near it.
pub const FRAME_FLOOR: f32 = 1e-20;

/// The mic pairs of a layout and the lag range of their GCC-PHAT.
#[derive(Clone, Debug, PartialEq)]
pub struct PairGeometry {
    /// Mic count.
    pub mics: usize,
    /// Pairs (i, j), i < j, in lexicographic order.
    pub pairs: Vec<(usize, usize)>,
    /// Largest lag L kept (samples); each pair has 2L + 1 lags.
    pub max_lag: usize,
    /// Bins below this one are left out of the cross-spectrum (0: all; [`Weighting::min_bin`]).
    pub min_bin: usize,
    /// κ > 0: weight each bin of each frame by its transient share `max(P − κN, 0)/P` before
    /// the inverse transform ([`transient_shares`]), so that the steady noise in the bins of a
    /// footstep's frames (a fan, an HVAC diffuser: PHAT gives them a full vote) counts little.
    /// 0: every bin counts fully (plain GCC-PHAT).
    pub transient_margin: f32,
}

impl PairGeometry {
    /// All pairs of `layout`, with L = ⌈max distance / c · fs⌉ + [`LAG_MARGIN`].
    pub fn from_layout(layout: &Layout, fs_hz: f64, c_m_per_s: f64) -> Self {
        let m = layout.mics.len();
        let max_lag =
            (lag_bound(max_distance(layout), fs_hz, c_m_per_s) + LAG_MARGIN).min(N_FFT / 2 - 1);
        PairGeometry {
            mics: m,
            pairs: all_pairs(m),
            max_lag,
            min_bin: 0,
            transient_margin: 0.0,
        }
    }

    /// Lags per pair, 2L + 1.
    pub fn lags(&self) -> usize {
        2 * self.max_lag + 1
    }

    /// Floats per clip of `samples` samples.
    pub fn len(&self, samples: usize) -> usize {
        self.pairs.len() * self.lags() * n_frames(samples)
    }

    /// Whether there is no pair (a one-mic layout).
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Per-frame GCC-PHAT of `channels` (one per mic, equal lengths): `[pair][lag][frame]`.
    pub fn compute(&self, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
        let n = channels.first().map_or(0, Vec::len);
        if self.pairs.is_empty() {
            return Vec::new();
        }
        let frames: Vec<_> = channels.iter().map(|c| stft.process_frames(c)).collect();
        self.from_frames(&frames, n_frames(n))
    }

    /// What every correlation of a clip shares: the correlator, the weighting and, with
    /// [`PairGeometry::transient_margin`] > 0, the bins' transient shares.
    fn correlation_setup(
        &self,
        frames: &[Vec<Complex<f32>>],
        t: usize,
    ) -> (Correlator, Weighting, Option<Vec<f32>>) {
        let w = Weighting {
            min_bin: self.min_bin,
            floor: FRAME_FLOOR,
        };
        let shares = (self.transient_margin > 0.0)
            .then(|| transient_shares(frames, t, self.transient_margin));
        (frame_correlator(), w, shares)
    }

    /// [`PairGeometry::compute`] from the mics' STFTs (`frames[mic]` laid out `[frame][bin]`,
    /// [`Stft::process_frames`], `t` frames).
    pub fn from_frames(&self, frames: &[Vec<Complex<f32>>], t: usize) -> Vec<f32> {
        let lags = self.lags();
        let mut out = vec![0.0f32; self.pairs.len() * lags * t];
        if self.pairs.is_empty() {
            return out;
        }
        let (mut corr, w, shares) = self.correlation_setup(frames, t);
        for (p, &(i, j)) in self.pairs.iter().enumerate() {
            let (si, sj) = (&frames[i], &frames[j]);
            let base = p * lags * t;
            for f in 0..t {
                let bins = f * N_BINS..(f + 1) * N_BINS;
                let (a, b) = (&si[bins.clone()], &sj[bins.clone()]);
                let put = |out: &mut [f32], g: &mut dyn Iterator<Item = f32>| {
                    for (q, v) in g.enumerate() {
                        out[base + q * t + f] = v;
                    }
                };
                match &shares {
                    Some(m) => put(
                        &mut out,
                        &mut corr.correlate_weighted(a, b, w, &m[bins], self.max_lag),
                    ),
                    None => put(&mut out, &mut corr.correlate(a, b, w, self.max_lag)),
                }
            }
        }
        out
    }

    /// [`PairGeometry::from_frames`] pooled into `segments` equal runs of frames, frame `f`
    /// weighted by `frame_w[f]` over its segment's sum (`[pair][lag][segment]`; a segment whose
    /// weights sum to ≤ 0 is all zeros). The inverse transform is linear, so each segment's
    /// weighted, whitened cross-spectra are summed before one transform per pair: 48 inverse
    /// FFTs for a 1-s clip's 6 pairs and 8 segments instead of 2,070, the same maps up to
    /// rounding (test `pooling_the_spectra_equals_pooling_the_frames_maps`).
    pub fn pooled_segments(
        &self,
        frames: &[Vec<Complex<f32>>],
        t: usize,
        frame_w: &[f64],
        segments: usize,
    ) -> Vec<f32> {
        let (lags, s) = (self.lags(), segments.max(1));
        let mut out = vec![0.0f32; self.pairs.len() * lags * s];
        if self.pairs.is_empty() || t == 0 {
            return out;
        }
        let (mut corr, w, shares) = self.correlation_setup(frames, t);
        let units: Vec<UnitSpectrum> = frames.iter().map(|f| UnitSpectrum::new(f)).collect();
        // Every pair's sum at once, frame by frame: a frame's four spectra stay in the cache
        // for the six pairs (per bin the same sums in the same order as pair by pair).
        let mut acc = vec![vec![Complex::new(0.0f32, 0.0); N_BINS]; self.pairs.len()];
        for seg in 0..s {
            let (lo, hi) = segment_frames(seg, t, s);
            let wsum: f64 = frame_w[lo..hi].iter().sum();
            if wsum <= 0.0 {
                continue; // digital silence: no evidence, all zeros
            }
            acc.iter_mut()
                .flatten()
                .for_each(|v| *v = Complex::new(0.0, 0.0));
            for (f, fw) in (lo..hi).zip(&frame_w[lo..hi]) {
                let bins = f * N_BINS..(f + 1) * N_BINS;
                let bw = shares.as_ref().map(|m| &m[bins.clone()]);
                let scale = (fw / wsum) as f32;
                for (a, &(i, j)) in acc.iter_mut().zip(&self.pairs) {
                    let (ui, uj) = (&units[i], &units[j]);
                    accumulate_units(
                        a,
                        (&ui.unit[bins.clone()], &ui.mag[bins.clone()]),
                        (&uj.unit[bins.clone()], &uj.mag[bins.clone()]),
                        bw,
                        scale,
                        N_FFT,
                        w,
                    );
                }
            }
            for (p, a) in acc.iter().enumerate() {
                for (q, v) in corr.correlate_spectrum(a, self.max_lag).enumerate() {
                    out[(p * lags + q) * s + seg] = v;
                }
            }
        }
        out
    }

    /// One map per pair for the whole clip (`[pair][lag]`) from its STFTs (re, im;
    /// `[frame][bin]`, `t` frames): every frame's whitened cross-spectrum, each bin weighted by
    /// its transient share ([`transient_shares`], κ = [`crate::levels::FLOOR_MARGIN`]) and each
    /// frame by its onset weight ([`crate::onset::onset_weights`]), summed and normalised by
    /// the weights' sum: the correlations of the steps' direct sound. All zeros when no frame
    /// rises.
    pub fn onset_pooled(&self, frames: &[Vec<Complex<f32>>], t: usize) -> Vec<f32> {
        let lags = self.lags();
        let mut out = vec![0.0f32; self.pairs.len() * lags];
        if t == 0 {
            return out;
        }
        let shares = transient_shares(frames, t, crate::levels::FLOOR_MARGIN as f32);
        let onsets = crate::onset::onset_weights(frames, t, self.min_bin);
        let total: f32 = onsets.iter().sum();
        if total <= 0.0 {
            return out;
        }
        let w = Weighting {
            min_bin: self.min_bin,
            floor: FRAME_FLOOR,
        };
        let mut corr = frame_correlator();
        for (p, &(i, j)) in self.pairs.iter().enumerate() {
            let (si, sj) = (&frames[i], &frames[j]);
            let rising = (0..t).filter(|&f| onsets[f] > 0.0).map(|f| {
                let bins = f * N_BINS..(f + 1) * N_BINS;
                (
                    &si[bins.clone()],
                    &sj[bins.clone()],
                    &shares[bins],
                    onsets[f] / total,
                )
            });
            for (o, v) in out[p * lags..(p + 1) * lags]
                .iter_mut()
                .zip(corr.correlate_pooled(rising, w, self.max_lag))
            {
                *o = v;
            }
        }
        out
    }

    /// The features of the clip whose channels were permuted by `sym` (input channel i is
    /// output channel `perm[i]`), from the features `feat` of the original clip.
    pub fn permute(&self, feat: &[f32], frames: usize, sym: &Symmetry) -> Vec<f32> {
        let lags = self.lags();
        let plane = lags * frames;
        let mut inv = vec![0usize; self.mics];
        for (i, &p) in sym.perm.iter().enumerate() {
            inv[p] = i;
        }
        let mut out = vec![0.0f32; feat.len()];
        for (q, &(a, b)) in self.pairs.iter().enumerate() {
            let (i, j) = (inv[a], inv[b]);
            let (src, flip) = if i < j {
                ((i, j), false)
            } else {
                ((j, i), true)
            };
            let Some(s) = self.pairs.iter().position(|&x| x == src) else {
                continue;
            };
            let (dst, from) = (
                &mut out[q * plane..(q + 1) * plane],
                &feat[s * plane..(s + 1) * plane],
            );
            for lag in 0..lags {
                let l_src = if flip { lags - 1 - lag } else { lag };
                dst[lag * frames..(lag + 1) * frames]
                    .copy_from_slice(&from[l_src * frames..(l_src + 1) * frames]);
            }
        }
        out
    }
}

/// A correlator for STFT frames, its inverse FFT planned once per process (a clip's features
/// need two; planning costs about as much as a few of its transforms).
fn frame_correlator() -> Correlator {
    Correlator::with_plan(sneak_sim::render::real_fft_plans(N_FFT).1)
}

/// Frames `[lo, hi)` of segment `seg` of `s` equal runs of `t` frames (at least one frame
/// each, so short clips repeat frames rather than leave a segment empty).
fn segment_frames(seg: usize, t: usize, s: usize) -> (usize, usize) {
    let lo = seg * t / s;
    (lo, ((seg + 1) * t / s).max(lo + 1).min(t))
}

/// The element at index `len / 2` of `x` sorted by `total_cmp` (what sorting and indexing would
/// give, without the sort), 0 for none; `x` is reordered.
pub(crate) fn median_of(x: &mut [f32]) -> f32 {
    if x.is_empty() {
        return 0.0;
    }
    let mid = x.len() / 2;
    *x.select_nth_unstable_by(mid, f32::total_cmp).1
}

/// Per frame and bin (`frames` laid out `[frame][bin]`, `t` frames), the share of the bin's
/// power summed over mics `P_k(t)` that stands above the steady floor:
/// `max(P_k(t) − κ N_k, 0) / P_k(t)` with `N_k = median_t P_k(t)` and κ = `margin` (the level
/// rows' transient test uses [`crate::levels::FLOOR_MARGIN`] = 4). 0 where `P` is 0.
pub fn transient_shares(frames: &[Vec<Complex<f32>>], t: usize, margin: f32) -> Vec<f32> {
    let mut power = vec![0.0f32; t * N_BINS];
    for ch in frames {
        for (p, x) in power.iter_mut().zip(ch) {
            *p += x.norm_sqr();
        }
    }
    let mut column = vec![0.0f32; t];
    let mut shares = vec![0.0f32; t * N_BINS];
    for k in 0..N_BINS {
        for (f, c) in column.iter_mut().enumerate() {
            *c = power[f * N_BINS + k];
        }
        let floor = margin * median_of(&mut column);
        for f in 0..t {
            let p = power[f * N_BINS + k];
            shares[f * N_BINS + k] = if p > 0.0 {
                (p - floor).max(0.0) / p
            } else {
                0.0
            };
        }
    }
    shares
}

/// Clip-level GCC-PHAT for learning: the per-frame maps of [`PairGeometry::compute`] pooled
/// into `segments` equal runs of frames, each a weighted mean `Σ_t w_t g(τ, t) / Σ_t w_t` with
/// `w_t = max(E_t − median E, 0) + 10⁻³ median E`, `E_t` the frame's energy summed over mics
/// and bins: the energy of the clip's transients above its steady floor.
/// PHAT whitens every frame to unit weight, so without this a footstep's few loud frames would
/// count no more than the silence between steps (the prototype of issue 12 found the weighting
/// essential). Stored as `[pair][lag][segment]`, so [`PairGeometry::permute`] applies with
/// `frames = segments`.
#[derive(Clone, Debug, PartialEq)]
pub struct GccSegments {
    /// Pairs and lag range.
    pub geometry: PairGeometry,
    /// Time segments per clip (≥ 1).
    pub segments: usize,
    /// Per-mic transient band levels appended as one row per mic after the pairs
    /// (`features.mic_level_bands`; bands fill the first lags of the row, the rest are 0).
    pub levels: Option<MicLevels>,
    /// The elevation profile appended as one row after the levels (`features.elevation_profile`;
    /// its elevations fill the first lags of the row, the rest are 0).
    pub elevation: Option<ElevationProfile>,
}

impl GccSegments {
    /// Rows of the map: pairs, then one per mic with levels, then one with the elevation
    /// profile.
    pub fn rows(&self) -> usize {
        self.geometry.pairs.len()
            + self.levels.as_ref().map_or(0, MicLevels::rows)
            + usize::from(self.elevation.is_some())
    }

    /// Floats per clip.
    pub fn len(&self) -> usize {
        self.rows() * self.geometry.lags() * self.segments
    }

    /// The features of the clip whose channels were permuted by `sym`, from those of the clip:
    /// pairs re-paired ([`PairGeometry::permute`]), level rows moved with their mic.
    pub fn permute(&self, feat: &[f32], sym: &Symmetry) -> Vec<f32> {
        let split = self.geometry.pairs.len() * self.geometry.lags() * self.segments;
        let mut out = self.geometry.permute(&feat[..split], self.segments, sym);
        let level_end = split
            + self
                .levels
                .as_ref()
                .map_or(0, |l| l.mics * self.geometry.lags() * self.segments);
        if let Some(l) = &self.levels {
            out.extend(l.permute(&feat[split..level_end], sym));
        }
        // The spectrum and prominence rows are means over mics and the profile a maximum over
        // every azimuth: a symmetry leaves them as they are.
        out.extend_from_slice(&feat[level_end..]);
        out
    }

    /// Whether the feature is empty (one mic: no pair).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The pooled features of `channels`: `[pair][lag][segment]`.
    pub fn compute(&self, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
        let g = &self.geometry;
        let n = channels.first().map_or(0, Vec::len);
        let t = n_frames(n);
        let frames: Vec<_> = channels.iter().map(|c| stft.process_frames(c)).collect();
        let mut energy = vec![0.0f64; t];
        for ch in &frames {
            for (e, frame) in energy.iter_mut().zip(ch.chunks_exact(N_BINS)) {
                for x in frame {
                    let (a, b) = (x.re as f64, x.im as f64);
                    *e += a * a + b * b;
                }
            }
        }
        // Footsteps are transients over steady noise: weight a frame by its energy above the
        // clip's median frame energy (the noise floor), not by its energy, which fans and HVAC
        // spread evenly over every frame.
        let mut sorted = energy.clone();
        let floor = if sorted.is_empty() {
            0.0
        } else {
            let mid = sorted.len() / 2;
            *sorted.select_nth_unstable_by(mid, f64::total_cmp).1
        };
        for e in &mut energy {
            *e = (*e - floor).max(0.0) + 1e-3 * floor;
        }
        let s = self.segments.max(1);
        let lags = g.lags();
        let mut out = g.pooled_segments(&frames, t, &energy, s);
        out.resize(self.rows() * lags * s, 0.0);
        if let Some(l) = &self.levels {
            let v = l.compute(&frames, t, s);
            let (nb, base) = (l.bands.len().min(lags), g.pairs.len() * lags * s);
            for m in 0..l.rows() {
                for b in 0..nb {
                    let (src, dst) = ((m * l.bands.len() + b) * s, base + (m * lags + b) * s);
                    out[dst..dst + s].copy_from_slice(&v[src..src + s]);
                }
            }
        }
        if let Some(e) = &self.elevation {
            let q = if e.onsets {
                // One profile for the clip, from its steps' onsets, in every segment.
                let clip = e.standardised(&e.compute(&g.onset_pooled(&frames, t), lags, 1));
                clip.iter()
                    .flat_map(|&v| std::iter::repeat_n(v, s))
                    .collect()
            } else {
                e.compute(&out, lags, s)
            };
            let base = (self.rows() - 1) * lags * s;
            let n = e.elevations().min(lags) * s;
            out[base..base + n].copy_from_slice(&q[..n]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SPEED_OF_SOUND_M_S;
    use crate::symmetry::find_symmetries;
    use crate::test_signals::*;

    /// Steady bins carry no transient share, a burst over them nearly all of it; a bin that
    /// never sounds carries none.
    #[test]
    fn transient_shares_keep_the_burst_and_drop_the_floor() {
        let t = 40;
        let mut ch = vec![Complex::new(0.0f32, 0.0); t * N_BINS];
        for f in 0..t {
            for k in 1..N_BINS {
                // A steady floor of unit power in every bin but the last, with a small ripple.
                let a = if k + 1 == N_BINS {
                    0.0
                } else {
                    1.0 + 0.01 * (f % 3) as f32
                };
                ch[f * N_BINS + k] = Complex::new(a, 0.0);
            }
        }
        ch[17 * N_BINS + 60] = Complex::new(10.0, 0.0); // a burst 20 dB over the floor
        let m = transient_shares(&[ch.clone(), ch], t, 4.0);
        assert!(m[17 * N_BINS + 60] > 0.9, "{}", m[17 * N_BINS + 60]);
        let rest_max = (0..t * N_BINS)
            .filter(|&i| i != 17 * N_BINS + 60)
            .map(|i| m[i])
            .fold(0.0f32, f32::max);
        assert_eq!(rest_max, 0.0);
    }

    /// x delayed by d samples (d ≥ 0).
    fn delayed(x: &[f32], d: usize) -> Vec<f32> {
        let mut y = vec![0.0; x.len()];
        y[d..].copy_from_slice(&x[..x.len() - d]);
        y
    }

    #[test]
    fn a_delay_peaks_at_its_lag_with_the_documented_sign() {
        let l = Layout::square4(0.12, 1.0); // diagonal 0.34 m: 44 samples at 44.1 kHz
        let g = PairGeometry::from_layout(&l, 44_100.0, SPEED_OF_SOUND_M_S);
        assert_eq!(g.max_lag, 44 + LAG_MARGIN);
        assert_eq!(g.pairs.len(), 6);
        let s = noise(8192, 3);
        // Mic 0 hears the sound 5 samples after mic 1, mic 2 at the same time as mic 1,
        // mic 3 12 samples before mic 1.
        let ch = vec![delayed(&s, 17), delayed(&s, 12), delayed(&s, 12), s.clone()];
        let f = g.compute(&ch, &mut Stft::new());
        let t = n_frames(8192);
        let peak = |pair: usize| {
            let frame = t / 2;
            (0..g.lags())
                .max_by(|&a, &b| {
                    f[(pair * g.lags() + a) * t + frame]
                        .total_cmp(&f[(pair * g.lags() + b) * t + frame])
                })
                .map(|k| k as isize - g.max_lag as isize)
                .unwrap()
        };
        assert_eq!(peak(0), 5); // (0, 1)
        assert_eq!(peak(1), 5); // (0, 2)
        assert_eq!(peak(2), 17); // (0, 3)
        assert_eq!(peak(3), 0); // (1, 2)
        assert_eq!(peak(5), 12); // (2, 3)
        let v = f[(g.max_lag + 5) * t + t / 2];
        assert!(v > 0.5 && v <= 1.0 + 1e-4, "{v}");
    }

    #[test]
    fn permuting_features_equals_features_of_permuted_channels() {
        let l = Layout::square4(0.12, 1.0);
        let g = PairGeometry::from_layout(&l, 44_100.0, SPEED_OF_SOUND_M_S);
        let s = noise(4096, 9);
        let ch = vec![delayed(&s, 3), delayed(&s, 20), s.clone(), delayed(&s, 9)];
        let mut stft = Stft::new();
        let f = g.compute(&ch, &mut stft);
        let t = n_frames(4096);
        let syms = find_symmetries(&l);
        assert_eq!(syms.len(), 8);
        for sym in &syms {
            let direct = g.compute(&sym.permute(&ch), &mut stft);
            let moved = g.permute(&f, t, sym);
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-5, "{sym:?}: {err}");
        }
    }

    #[test]
    fn pooling_the_spectra_equals_pooling_the_frames_maps() {
        let l = Layout::square4(0.12, 1.0);
        // Noise with two bursts 18 dB over it, so the transient shares have something to keep.
        let mut s = noise(9000, 4);
        for (i, v) in s.iter_mut().enumerate() {
            if (3000..3300).contains(&i) || (6000..6300).contains(&i) {
                *v *= 8.0;
            }
        }
        let ch = [delayed(&s, 3), delayed(&s, 20), s.clone(), delayed(&s, 9)];
        let mut stft = Stft::new();
        let spectra: Vec<_> = ch.iter().map(|c| stft.process_frames(c)).collect();
        let t = n_frames(9000);
        // Uneven weights, one segment silent.
        let w: Vec<f64> = (0..t)
            .map(|f| if f < t / 8 { 0.0 } else { 1.0 + (f % 7) as f64 })
            .collect();
        for margin in [0.0, 4.0] {
            let mut g = PairGeometry::from_layout(&l, 44_100.0, SPEED_OF_SOUND_M_S);
            g.transient_margin = margin;
            let (lags, segs) = (g.lags(), 8);
            let frames = g.from_frames(&spectra, t);
            let pooled = g.pooled_segments(&spectra, t, &w, segs);
            let mut worst = 0.0f64;
            for seg in 0..segs {
                let (lo, hi) = segment_frames(seg, t, segs);
                let wsum: f64 = w[lo..hi].iter().sum();
                for row in 0..g.pairs.len() * lags {
                    let r = &frames[row * t..(row + 1) * t];
                    let want = if wsum > 0.0 {
                        (lo..hi).map(|f| w[f] * r[f] as f64).sum::<f64>() / wsum
                    } else {
                        0.0
                    };
                    worst = worst.max((pooled[row * segs + seg] as f64 - want).abs());
                }
            }
            assert!(worst < 1e-5, "margin {margin}: {worst}");
            assert!(
                pooled.iter().any(|v| v.abs() > 0.1),
                "margin {margin}: a correlation peak is in there"
            );
        }
    }

    #[test]
    fn one_mic_has_no_pairs_and_an_empty_feature() {
        let l = Layout {
            name: None,
            frame: None,
            mics: vec![Layout::square4(0.1, 1.0).mics[0].clone()],
        };
        let g = PairGeometry::from_layout(&l, 44_100.0, SPEED_OF_SOUND_M_S);
        assert!(g.is_empty());
        assert!(g.compute(&[noise(1000, 1)], &mut Stft::new()).is_empty());
    }
}
