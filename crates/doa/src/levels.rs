//! Per-mic transient band levels: the level cue of a rig of directional mics, beside the timing
//! cue of GCC-PHAT.
//!
//! The stretch4 rig's four cardioids face outward along the diagonals, so a source at azimuth φ
//! reaches the mic looking at ψ with gain ½(1 + cos(φ − ψ)): 0 dB facing it, −6 dB at 90°, far
//! less behind. PHAT throws that away (it whitens every bin), yet it is the cue that stays when a
//! footstep is too faint for a clean cross-correlation peak. Room noise, fans and HVAC are
//! steady, footsteps are transients, so the level is taken of each frame's power *above the
//! mic's own noise floor* (spectral subtraction), not of the frame's power:
//!
//! `P_m(b, t) = Σ_{k∈b} |X_m(k, t)|²`, `N_m(b) = median_t P_m(b, t)`,
//! `E_m(b, s) = Σ_{t∈s} max(P_m(b, t) − κ N_m(b), 0)`,
//! `ℓ_m(b, s) = log₁₀(E_m(b, s) + ε_b(s))`, `ε_b(s) = 0.1 · |s| · mean_m N_m(b)`,
//!
//! with κ = [`FLOOR_MARGIN`] (a steady band's power rarely exceeds 4× its median, a footstep's
//! does by far), and the feature is `ℓ_m(b, s) − mean_m ℓ_m(b, s)` (bels; clamped to ±3): a level *difference*
//! between mics, so neither the source's loudness nor the room's colour enters, and a segment
//! without a transient reads ≈ 0 at every mic. Bands are `bands` log-spaced runs of bins from
//! the GCC-PHAT floor ([`crate::gcc::PairGeometry::min_bin`]) to 16 kHz.
//!
//! A layout symmetry maps mics (with their look directions) onto mics, so it moves whole rows
//! ([`MicLevels::permute`]).

use crate::stft::{N_BINS, N_FFT};
use crate::symmetry::Symmetry;
use realfft::num_complex::Complex;

/// Highest frequency of the level bands (Hz): above it footsteps carry little energy at 1–3 m.
pub const LEVEL_MAX_HZ: f64 = 16_000.0;

/// Power over the floor (× median) a frame must exceed to count as transient.
pub const FLOOR_MARGIN: f64 = 4.0;

/// Per-mic transient band levels, pooled into time segments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MicLevels {
    /// Mic count.
    pub mics: usize,
    /// Bin ranges `[lo, hi)` of the bands.
    pub bands: Vec<(usize, usize)>,
    /// Also the transients' spectral shape: per band and segment the mean over mics of
    /// `ℓ_m(b, s)`, minus its mean over bands (bels, clamped to ±3) — how bright the steps are,
    /// whatever their loudness; one more row after the mics' (`features.level_spectrum`).
    pub spectrum: bool,
    /// Also the transients' prominence: per band and segment the mean over mics of
    /// `log₁₀((E_m(b, s) + ε_b(s)) / ε_b(s))` (bels over the floor, clamped to 0…3) — how far the
    /// steps rise above the clip's own steady noise, the cue of an energy detector, which the mic
    /// differences and the spectral shape both cancel; one more row after the others
    /// (`features.level_prominence`). A symmetry leaves it as it is.
    pub prominence: bool,
}

impl MicLevels {
    /// `bands` log-spaced bands from `min_bin` (at least bin 1) to [`LEVEL_MAX_HZ`] at `fs_hz`;
    /// bands that would be empty are merged, so there may be fewer.
    pub fn new(mics: usize, bands: usize, min_bin: usize, fs_hz: f64) -> Self {
        let lo = min_bin.max(1) as f64;
        let hi = ((LEVEL_MAX_HZ / fs_hz * N_FFT as f64).round() as usize).clamp(2, N_BINS) as f64;
        let n = bands.max(1);
        let mut edges: Vec<usize> = (0..=n)
            .map(|i| (lo * (hi / lo).powf(i as f64 / n as f64)).round() as usize)
            .collect();
        edges.dedup();
        let bands = edges
            .windows(2)
            .filter(|w| w[1] > w[0])
            .map(|w| (w[0], w[1]))
            .collect();
        MicLevels {
            mics,
            bands,
            spectrum: false,
            prominence: false,
        }
    }

    /// Rows: one per mic, then the spectrum's and the prominence's where asked for.
    pub fn rows(&self) -> usize {
        self.mics + usize::from(self.spectrum) + usize::from(self.prominence)
    }

    /// Levels of the mics' STFTs (`frames[mic]` laid out `[frame][bin]`, `t` frames) in `segments` equal runs
    /// of frames: `[mic][band][segment]`, then with [`MicLevels::spectrum`] `[band][segment]`,
    /// then with [`MicLevels::prominence`] `[band][segment]`.
    pub fn compute(&self, frames: &[Vec<Complex<f32>>], t: usize, segments: usize) -> Vec<f32> {
        let (nb, s) = (self.bands.len(), segments.max(1));
        let rows = self.rows();
        let mut out = vec![0.0f32; rows * nb * s];
        if t == 0 || frames.len() != self.mics {
            return out;
        }
        let mut shape = vec![0.0f64; nb * s];
        let prominence_base = (self.mics + usize::from(self.spectrum)) * nb * s;
        // power[m][b][frame]
        let power: Vec<Vec<Vec<f64>>> = frames
            .iter()
            .map(|ch| {
                self.bands
                    .iter()
                    .map(|&(lo, hi)| {
                        ch.chunks_exact(N_BINS)
                            .take(t)
                            .map(|frame| {
                                frame[lo..hi]
                                    .iter()
                                    .map(|x| {
                                        let (a, b) = (x.re as f64, x.im as f64);
                                        a * a + b * b
                                    })
                                    .sum()
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let floor: Vec<Vec<f64>> = power
            .iter()
            .map(|bands| bands.iter().map(|p| median(p)).collect())
            .collect();
        for b in 0..nb {
            let mean_floor = floor.iter().map(|f| f[b]).sum::<f64>() / self.mics as f64;
            for seg in 0..s {
                let (lo, hi) = (seg * t / s, ((seg + 1) * t / s).max(seg * t / s + 1).min(t));
                let eps = 0.1 * (hi - lo) as f64 * mean_floor + 1e-30;
                let level: Vec<f64> = (0..self.mics)
                    .map(|m| {
                        let e: f64 = power[m][b][lo..hi]
                            .iter()
                            .map(|p| (p - FLOOR_MARGIN * floor[m][b]).max(0.0))
                            .sum();
                        (e + eps).log10()
                    })
                    .collect();
                let mean = level.iter().sum::<f64>() / self.mics as f64;
                for (m, l) in level.iter().enumerate() {
                    out[(m * nb + b) * s + seg] = (l - mean).clamp(-3.0, 3.0) as f32;
                }
                shape[b * s + seg] = mean;
                if self.prominence {
                    out[prominence_base + b * s + seg] =
                        (mean - eps.log10()).clamp(0.0, 3.0) as f32;
                }
            }
        }
        if self.spectrum && nb > 0 {
            let base = self.mics * nb * s;
            for seg in 0..s {
                let avg = (0..nb).map(|b| shape[b * s + seg]).sum::<f64>() / nb as f64;
                for b in 0..nb {
                    out[base + b * s + seg] = (shape[b * s + seg] - avg).clamp(-3.0, 3.0) as f32;
                }
            }
        }
        out
    }

    /// The levels of the clip whose channels were permuted by `sym` (input channel i is output
    /// channel `perm[i]`), from those of the clip: row i moves to row `perm[i]`. `feat` is
    /// `[mic][row_len]` with any row length.
    pub fn permute(&self, feat: &[f32], sym: &Symmetry) -> Vec<f32> {
        let row = feat.len() / self.mics.max(1);
        let mut out = vec![0.0f32; feat.len()];
        for (i, &p) in sym.perm.iter().enumerate().take(self.mics) {
            out[p * row..(p + 1) * row].copy_from_slice(&feat[i * row..(i + 1) * row]);
        }
        out
    }
}

/// The element at index `len / 2` of `x` sorted by `total_cmp`, 0 for none.
fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stft::{Stft, n_frames};
    use crate::test_signals::*;

    #[test]
    fn bands_are_ordered_nonempty_and_within_range() {
        let l = MicLevels::new(4, 16, 4, 44_100.0);
        assert_eq!(l.bands.len(), 16);
        assert_eq!(l.bands[0].0, 4);
        assert!(l.bands.windows(2).all(|w| w[0].1 == w[1].0));
        assert_eq!(l.bands.last().unwrap().1, 186); // 16 kHz of 44.1 kHz at n_fft 512
        // Too many bands for the bins: merged, none empty.
        let l = MicLevels::new(2, 200, 4, 44_100.0);
        assert!(l.bands.iter().all(|&(a, b)| b > a) && l.bands.len() < 200);
    }

    #[test]
    fn a_transient_louder_at_one_mic_reads_positive_there_and_steady_noise_reads_zero() {
        let n = 8192;
        let t = n_frames(n);
        // Steady noise of different levels per mic (a fan nearer mic 3), plus a burst in the
        // second half that mic 0 hears 10 dB louder than the others.
        let burst: Vec<f32> = noise(n, 7)
            .iter()
            .enumerate()
            .map(|(i, v)| {
                if (5000..5600).contains(&i) {
                    4.0 * v
                } else {
                    0.0
                }
            })
            .collect();
        let gains = [3.16f32, 1.0, 1.0, 1.0];
        let floors = [1.0f32, 1.0, 1.0, 3.0];
        let ch: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                noise(n, 20 + m as u64)
                    .iter()
                    .zip(&burst)
                    .map(|(z, b)| 0.05 * floors[m] * z + gains[m] * b)
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let spectra: Vec<_> = ch.iter().map(|c| stft.process_frames(c)).collect();
        let l = MicLevels::new(4, 8, 7, 44_100.0);
        let v = l.compute(&spectra, t, 2);
        let nb = l.bands.len();
        let at = |m: usize, b: usize, s: usize| v[(m * nb + b) * 2 + s];
        for b in 0..nb {
            // The burst segment: mic 0 about +1 bel re the mean of the others' (−0.25 re all).
            let d = at(0, b, 1) - at(1, b, 1);
            assert!((0.8..1.2).contains(&d), "band {b}: {d}");
            // The quiet segment: the louder fan at mic 3 is subtracted with its floor.
            assert!(at(3, b, 0).abs() < 0.15, "band {b}: {}", at(3, b, 0));
        }
    }

    /// The spectrum row reads a bright burst as bright: in its segment the band holding its
    /// 9-kHz tone stands highest; the mics' rows are unchanged by asking for it.
    #[test]
    fn the_spectrum_row_reads_the_bursts_colour() {
        let n = 8192;
        let t = n_frames(n);
        let ch: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                noise(n, 30 + m as u64)
                    .iter()
                    .enumerate()
                    .map(|(i, z)| {
                        let tone =
                            (2.0 * std::f32::consts::PI * 9_000.0 * i as f32 / 44_100.0).sin();
                        0.05 * z + if (5000..5600).contains(&i) { tone } else { 0.0 }
                    })
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let spectra: Vec<_> = ch.iter().map(|c| stft.process_frames(c)).collect();
        let plain = MicLevels::new(4, 8, 7, 44_100.0);
        let with = MicLevels {
            spectrum: true,
            ..plain.clone()
        };
        let (a, b) = (plain.compute(&spectra, t, 2), with.compute(&spectra, t, 2));
        let nb = plain.bands.len();
        assert_eq!(&b[..a.len()], &a[..]);
        let shape: Vec<f32> = (0..nb).map(|k| b[a.len() + k * 2 + 1]).collect();
        let k9 = plain
            .bands
            .iter()
            .position(|&(lo, hi)| (lo..hi).contains(&((9_000.0 / 44_100.0 * 512.0) as usize)))
            .unwrap();
        let top = (0..nb)
            .max_by(|&i, &j| shape[i].total_cmp(&shape[j]))
            .unwrap();
        assert_eq!(top, k9, "{shape:?}");
        assert!(shape[k9] > 0.5 && shape[0] < 0.0, "{shape:?}");
    }

    /// The prominence row rises where a burst rises over the steady noise, reads 0 where there
    /// is none, does not change with the clip's gain, and leaves the other rows as they were.
    #[test]
    fn the_prominence_row_reads_how_far_a_burst_rises_over_the_floor() {
        let n = 8192;
        let t = n_frames(n);
        let clip = |gain: f32, burst: f32| -> Vec<Vec<f32>> {
            (0..4)
                .map(|m| {
                    noise(n, 40 + m as u64)
                        .iter()
                        .zip(noise(n, 50))
                        .enumerate()
                        .map(|(i, (z, b))| {
                            let on = (5000..5600).contains(&i);
                            gain * (0.05 * z + if on { burst * b } else { 0.0 })
                        })
                        .collect()
                })
                .collect()
        };
        let mut stft = Stft::new();
        let mut levels = |l: &MicLevels, ch: &[Vec<f32>]| {
            let spectra: Vec<_> = ch.iter().map(|c| stft.process_frames(c)).collect();
            l.compute(&spectra, t, 2)
        };
        let plain = MicLevels {
            spectrum: true,
            ..MicLevels::new(4, 8, 7, 44_100.0)
        };
        let with = MicLevels {
            prominence: true,
            ..plain.clone()
        };
        let nb = plain.bands.len();
        let (a, loud) = (
            levels(&plain, &clip(1.0, 1.0)),
            levels(&with, &clip(1.0, 1.0)),
        );
        assert_eq!(&loud[..a.len()], &a[..]);
        assert_eq!(loud.len(), a.len() + nb * 2);
        let row = |v: &[f32]| v[a.len()..].to_vec();
        let (loud, faint) = (row(&loud), row(&levels(&with, &clip(1.0, 0.1))));
        let louder = row(&levels(&with, &clip(10.0, 1.0)));
        for b in 0..nb {
            let (quiet_seg, burst_seg) = (loud[b * 2], loud[b * 2 + 1]);
            assert!(quiet_seg < 0.1, "band {b}: {quiet_seg}");
            assert!(burst_seg > 1.0, "band {b}: {burst_seg}");
            assert!(faint[b * 2 + 1] < burst_seg - 0.5, "band {b}: {faint:?}");
            assert!((louder[b * 2 + 1] - burst_seg).abs() < 1e-3, "band {b}");
        }
    }

    #[test]
    fn permuting_rows_equals_levels_of_permuted_channels() {
        let layout = crate::Layout::square4(0.12, 1.0);
        let n = 4096;
        let ch: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                noise(n, 3 + m as u64)
                    .iter()
                    .map(|v| v * (1.0 + m as f32))
                    .collect()
            })
            .collect();
        let l = MicLevels::new(4, 8, 7, 44_100.0);
        let mut stft = Stft::new();
        let t = n_frames(n);
        let of = |c: &[Vec<f32>], stft: &mut Stft| {
            let s: Vec<_> = c.iter().map(|x| stft.process_frames(x)).collect();
            l.compute(&s, t, 4)
        };
        let base = of(&ch, &mut stft);
        for sym in crate::symmetry::find_symmetries(&layout) {
            let direct = of(&sym.permute(&ch), &mut stft);
            let moved = l.permute(&base, &sym);
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-4, "{sym:?}: {err}");
        }
    }
}
