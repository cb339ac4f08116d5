//! The poses of a driving robot's recording and the overlap-save grid that convolves every
//! stationary source with its early RIRs, pose by pose, crossfaded between poses.

use crate::config::FS_HZ;
use crate::render::cost::{CostSheet, Factor};
use realfft::num_complex::Complex;
use sneak_sim::render::real_fft_plans;
use sneak_sim::{LateField, RirSet};

/// Pose blocks while driving (samples at 44.1 kHz): 2 s, joined by 0.1-s crossfades.
const POSE_HOP: usize = 2 * FS_HZ as usize;
const POSE_FADE: usize = FS_HZ as usize / 10;

/// The robot poses of a recording: `(first sample, end)` of each block including its fades.
pub(super) fn pose_spans(frames: usize, moving: bool) -> Vec<(usize, usize)> {
    if !moving {
        return vec![(0, frames)];
    }
    let n = frames.div_ceil(POSE_HOP).max(1);
    (0..n)
        .map(|k| {
            let lo = (k * POSE_HOP).saturating_sub(POSE_FADE / 2);
            let hi = ((k + 1) * POSE_HOP + POSE_FADE / 2).min(frames);
            (lo, hi)
        })
        .collect()
}

/// Weight of pose block `k` of `n` at sample `t`: sin² ramps that sum to one across blocks.
fn pose_weight(k: usize, n: usize, t: usize) -> f64 {
    let ramp = |t0: usize| {
        let x = (t as f64 - t0 as f64 + 0.5) / POSE_FADE as f64;
        match x {
            x if x <= 0.0 => 0.0,
            x if x >= 1.0 => 1.0,
            x => (std::f64::consts::FRAC_PI_2 * x).sin().powi(2),
        }
    };
    let up = if k == 0 {
        1.0
    } else {
        ramp(k * POSE_HOP - POSE_FADE / 2)
    };
    let down = if k + 1 == n {
        1.0
    } else {
        1.0 - ramp((k + 1) * POSE_HOP - POSE_FADE / 2)
    };
    up * down
}

/// Per source and pose block: the early RIR set and the late fields per mic.
pub(super) type EarlyRirs = Vec<Vec<(RirSet, Vec<LateField>)>>;

/// One source's RIRs: per pose block, the early RIR spectra per mic and the late fields.
pub(super) struct Heard {
    pub(super) spectra: Vec<Vec<Vec<Complex<f32>>>>,
    pub(super) late: Vec<Vec<LateField>>,
}

/// The overlap-save grid: FFT length, hop and the plans.
pub(super) struct Grid {
    pub(super) nfft: usize,
    /// Output samples per block: `nfft − early_len + 1`.
    hop: usize,
    /// Input samples before each output block: `early_len − 1`.
    pub(super) history: usize,
    pub(super) df: f64,
    pub(super) fwd: std::sync::Arc<dyn realfft::RealToComplex<f32>>,
    inv: std::sync::Arc<dyn realfft::ComplexToReal<f32>>,
}

impl Grid {
    /// The grid for RIRs of up to `early_len` samples, `frames` of output, `poses` pose
    /// blocks, `sources` sources and `mics` mics: the power of two from 2 to 8 × early_len that
    /// costs the fewest butterflies. Every pose's RIRs are transformed once (`poses · sources
    /// · mics` transforms), every block once per source and mic (`(sources + mics)` per
    /// block of `nfft − early_len + 1` samples); a transform costs ∝ nfft · log₂ nfft. A
    /// standing robot's minute wants 4 × (32,768 points for the 4,300-sample early RIRs), a
    /// driving robot's 2-s poses 2 ×.
    pub(super) fn new(
        early_len: usize,
        frames: usize,
        poses: usize,
        sources: usize,
        mics: usize,
    ) -> Grid {
        let cost = |nfft: usize| {
            let hop = (nfft - early_len + 1) as f64;
            let transforms = (poses * sources * mics) as f64
                + (frames as f64 / hop).ceil() * (sources + mics) as f64;
            transforms * nfft as f64 * (nfft as f64).log2()
        };
        let smallest = (2 * early_len).next_power_of_two().max(1024);
        let nfft = [smallest, 2 * smallest, 4 * smallest]
            .into_iter()
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
            .unwrap_or(smallest);
        let (fwd, inv) = real_fft_plans(nfft);
        Grid {
            nfft,
            hop: nfft - early_len + 1,
            history: early_len - 1,
            df: FS_HZ as f64 / nfft as f64,
            fwd,
            inv,
        }
    }

    pub(super) fn bins(&self) -> usize {
        self.nfft / 2 + 1
    }

    /// The spectrum of `x` zero-padded to `nfft` into `spec` (`time` and `scratch` reused).
    fn spectrum(
        &self,
        x: &[f32],
        time: &mut [f32],
        spec: &mut [Complex<f32>],
        scratch: &mut [Complex<f32>],
    ) {
        time[..x.len()].copy_from_slice(x);
        time[x.len()..].iter_mut().for_each(|v| *v = 0.0);
        // Lengths match the plan, so the transform cannot fail.
        let _ = self.fwd.process_with_scratch(time, spec, scratch);
    }

    fn scratch(&self) -> Vec<Complex<f32>> {
        let n = self.fwd.get_scratch_len().max(self.inv.get_scratch_len());
        vec![Complex::default(); n]
    }

    /// Per pose, the early RIRs' spectra (per mic) and the late fields.
    pub(super) fn hear(&self, per_pose: Vec<(RirSet, Vec<LateField>)>) -> Heard {
        let (mut time, mut scratch) = (vec![0.0f32; self.nfft], self.scratch());
        let (spectra, late) = per_pose
            .into_iter()
            .map(|(set, l)| {
                let per_mic = set
                    .rirs
                    .iter()
                    .map(|r| {
                        let mut spec = vec![Complex::default(); self.bins()];
                        self.spectrum(&r.samples, &mut time, &mut spec, &mut scratch);
                        spec
                    })
                    .collect();
                (per_mic, l)
            })
            .unzip();
        Heard { spectra, late }
    }

    /// Σ over sources of `dry * early RIR` per mic, `frames` samples: output block [t0, t0 + hop)
    /// from input [t0, t0 + nfft) of the dry signals (time t0 − history …), each pose's field
    /// weighted by its crossfade. `heard`'s spectra carry the amplitudes and the 1/nfft.
    ///
    /// The forward transforms are charged to each source's factor in `factors`; the inverse
    /// ones, shared by every source, are split evenly among the sources.
    #[allow(clippy::too_many_arguments)] // the signals, their RIRs, the grid's spans, the costs
    pub(super) fn overlap_save(
        &self,
        dry: &[Vec<f32>],
        heard: &[Heard],
        spans: &[(usize, usize)],
        frames: usize,
        n_mics: usize,
        factors: &[Factor],
        costs: &mut CostSheet,
    ) -> Vec<Vec<f32>> {
        let mut forward = vec![std::time::Duration::ZERO; dry.len()];
        let mut shared = std::time::Duration::ZERO;
        let bins = self.bins();
        let (mut time, mut scratch) = (vec![0.0f32; self.nfft], self.scratch());
        let mut early = vec![vec![0.0f32; frames]; n_mics];
        let mut x = vec![Complex::default(); bins];
        let mut fade: Vec<f32> = Vec::with_capacity(self.hop);
        // One accumulator per pose active in the block (one, or two across a crossfade).
        let mut acc: Vec<Vec<Vec<Complex<f32>>>> = Vec::new();
        let mut t0 = 0;
        while t0 < frames {
            let len = self.hop.min(frames - t0);
            let active: Vec<usize> = (0..spans.len())
                .filter(|&k| spans[k].0 < t0 + len && spans[k].1 > t0)
                .collect();
            let start = std::time::Instant::now();
            if acc.len() < active.len() {
                acc.resize_with(active.len(), || {
                    vec![vec![Complex::default(); bins]; n_mics]
                });
            }
            for slot in &mut acc[..active.len()] {
                slot.iter_mut()
                    .flatten()
                    .for_each(|v| *v = Complex::default());
            }
            shared += start.elapsed();
            for ((signal, h), spent) in dry.iter().zip(heard).zip(forward.iter_mut()) {
                let start = std::time::Instant::now();
                let seg = &signal[t0..(t0 + self.nfft).min(signal.len())];
                self.spectrum(seg, &mut time, &mut x, &mut scratch);
                for (slot, &k) in acc.iter_mut().zip(&active) {
                    for (acc_m, h_m) in slot.iter_mut().zip(&h.spectra[k]) {
                        for ((o, xv), hv) in acc_m.iter_mut().zip(&x).zip(h_m) {
                            *o += *xv * *hv;
                        }
                    }
                }
                *spent += start.elapsed();
            }
            let start = std::time::Instant::now();
            for (slot, &k) in acc.iter_mut().zip(&active) {
                // The pose's crossfade over the block, the same for every mic.
                if spans.len() > 1 {
                    fade.clear();
                    fade.extend((t0..t0 + len).map(|t| pose_weight(k, spans.len(), t) as f32));
                }
                for (acc_m, out_m) in slot.iter_mut().zip(early.iter_mut()) {
                    // realfft wants exactly real DC and Nyquist bins.
                    acc_m[0].im = 0.0;
                    if let Some(l) = acc_m.last_mut() {
                        l.im = 0.0;
                    }
                    let _ = self
                        .inv
                        .process_with_scratch(acc_m, &mut time, &mut scratch);
                    let valid = &time[self.history..self.history + len];
                    let out = &mut out_m[t0..t0 + len];
                    if spans.len() == 1 {
                        out.iter_mut().zip(valid).for_each(|(o, v)| *o += v);
                    } else {
                        for ((o, v), w) in out.iter_mut().zip(valid).zip(&fade) {
                            *o += w * v;
                        }
                    }
                }
            }
            shared += start.elapsed();
            t0 += self.hop;
        }
        let share = shared / dry.len().max(1) as u32;
        for (f, d) in factors.iter().zip(forward) {
            costs.charge(*f, d + share);
        }
        early
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_weights_sum_to_one_across_blocks() {
        let frames = 5 * FS_HZ as usize + 123;
        let spans = pose_spans(frames, true);
        assert_eq!(spans.len(), 3);
        for t in (0..frames).step_by(97) {
            let s: f64 = (0..spans.len())
                .filter(|&k| spans[k].0 <= t && t < spans[k].1)
                .map(|k| pose_weight(k, spans.len(), t))
                .sum();
            assert!((s - 1.0).abs() < 1e-9, "t {t}: {s}");
        }
        assert_eq!(pose_spans(frames, false), vec![(0, frames)]);
    }
}
