//! Hann-windowed sinc fractional delay, tabulated over fractional offsets.
//!
//! An arrival at fractional time τ (samples) with amplitude A adds, to every sample i with
//! `|i − τ| < N/2` (exactly N samples), `A · w(i − τ) · sinc(i − τ)`, where
//! `sinc(t) = sin(πt)/(πt)` and `w(t) = ½ (1 + cos(2πt/N))` is a Hann window of width N
//! (N = `taps`). For even N this is, tap for tap, rir-generator's kernel
//! (`Tw = N`, centred on τ, Fc = fs/2); pyroomacoustics evaluates a width-(N−1) window at
//! integer taps instead, a difference of order 1e-3 of the kernel energy.
//!
//! **Table.** Evaluating sin and cos per tap costs ~2×N transcendental calls per image and
//! mic. Instead the kernel is tabulated at [`OVERSAMPLE`] = 512 fractional offsets per sample
//! (513 rows, the last = the first shifted by one sample) and linearly interpolated between
//! two rows. The interpolation error is bounded by `h²/8 · max|k''|` with h = 1/512 and
//! |k''| ≤ π²/3 + O(1/N²): ≤ 1.6e-6 of the peak, i.e. a relative L2 error of ~1e-6 (measured
//! in the tests: max abs error < 2e-6 over all offsets for 81 and 352 taps).
//!
//! **Accuracy of a short kernel vs the exact (infinite) sinc.** Truncating and windowing
//! the sinc rolls the response off near Nyquist: 81 taps are flat to < 0.1 dB up to
//! ≈ 18 kHz at 44.1 kHz, 352 taps to ≈ 21 kHz (see `docs/bench/sim.md` for the measured
//! residuals against rir-generator's 352-tap kernel).

use crate::details::cache::SharedCache;
use std::f64::consts::PI;
use std::sync::Arc;

/// Fractional offsets per sample in the table.
pub const OVERSAMPLE: usize = 512;

/// `sin(πt)/(πt)`, 1 at t = 0.
#[inline]
pub fn sinc(t: f64) -> f64 {
    if t.abs() < 1e-12 {
        1.0
    } else {
        (PI * t).sin() / (PI * t)
    }
}

/// Exact kernel value `w(t) sinc(t)` for a width-`taps` Hann window (0 for |t| ≥ taps/2).
pub fn exact(taps: usize, t: f64) -> f64 {
    let half = taps as f64 / 2.0;
    if t.abs() >= half {
        0.0
    } else {
        0.5 * (1.0 + (2.0 * PI * t / taps as f64).cos()) * sinc(t)
    }
}

/// The tabulated kernel for one tap count.
#[derive(Debug)]
pub struct FdKernel {
    /// Number of taps N.
    pub taps: usize,
    /// Index of the first tap relative to `floor(τ + offset)`.
    half: isize,
    /// 0 for even N (taps straddle τ), 0.5 for odd N (taps centred on round(τ)).
    offset: f64,
    /// `(OVERSAMPLE + 1) × taps` values, row j for fractional part u = j / OVERSAMPLE.
    table: Vec<f32>,
    /// Whether the AVX2 code path may be used (same arithmetic, wider registers).
    avx2: bool,
}

impl FdKernel {
    /// Builds the table for `taps` taps (≥ 2).
    pub fn new(taps: usize) -> Self {
        let taps = taps.max(2);
        let (half, offset) = if taps.is_multiple_of(2) {
            (taps as isize / 2 - 1, 0.0)
        } else {
            ((taps as isize - 1) / 2, 0.5)
        };
        let mut table = Vec::with_capacity((OVERSAMPLE + 1) * taps);
        for j in 0..=OVERSAMPLE {
            let u = j as f64 / OVERSAMPLE as f64;
            for k in 0..taps {
                let t = k as f64 - half as f64 + offset - u;
                table.push(exact(taps, t) as f32);
            }
        }
        FdKernel {
            taps,
            half,
            offset,
            table,
            avx2: avx2_available(),
        }
    }

    /// A shared kernel for `taps`, built once per process (the table costs ~1 ms); the last 16
    /// tap counts are kept.
    pub fn shared(taps: usize) -> Arc<FdKernel> {
        static CACHE: SharedCache<usize, FdKernel> = SharedCache::new(16);
        CACHE.get_or_build(taps.max(2), || FdKernel::new(taps))
    }

    /// For an arrival at `tau` (samples, ≥ 0): index of the first tap, table row and
    /// interpolation weight of the next row.
    #[inline(always)]
    pub fn locate(&self, tau: f64) -> (isize, usize, f32) {
        let x = tau + self.offset;
        let fl = x.floor();
        let pos = (x - fl) * OVERSAMPLE as f64;
        let j = (pos as usize).min(OVERSAMPLE - 1);
        (fl as isize - self.half, j, (pos - j as f64) as f32)
    }

    /// Row `j` of the table.
    #[inline(always)]
    pub fn row(&self, j: usize) -> &[f32] {
        &self.table[j * self.taps..(j + 1) * self.taps]
    }

    /// Interpolated tap `k` for an arrival at `tau` (for tests).
    pub fn tap(&self, tau: f64, k: usize) -> (isize, f32) {
        let (first, j, f) = self.locate(tau);
        (
            first + k as isize,
            (1.0 - f) * self.row(j)[k] + f * self.row(j + 1)[k],
        )
    }

    /// Adds `amp · kernel(i − tau)` into `out` (samples outside `out` are dropped).
    #[inline]
    pub fn add(&self, out: &mut [f32], tau: f64, amp: f32) {
        let (first, j, f) = self.locate(tau);
        let (lo, hi) = clip(first, self.taps, out.len());
        if lo >= hi {
            return;
        }
        let r0 = &self.row(j)[lo..hi];
        let r1 = &self.row(j + 1)[lo..hi];
        let o = &mut out[(first + lo as isize) as usize..(first + hi as isize) as usize];
        let (g0, g1) = (amp * (1.0 - f), amp * f);
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: AVX2 presence was checked at construction.
            unsafe { add_avx2(o, r0, r1, g0, g1) };
            return;
        }
        add_scalar(o, r0, r1, g0, g1);
    }

    /// Adds `amp[b] · kernel(i − tau)` into lane b of the 8-lane interleaved `out`. Inlined
    /// always: it sits in the image loop (the SIMD choice is made inside, per call).
    #[inline(always)]
    pub fn add_lanes(&self, out: &mut [[f32; 8]], tau: f64, amp: &[f32; 8]) {
        let (first, j, f) = self.locate(tau);
        let (lo, hi) = clip(first, self.taps, out.len());
        if lo >= hi {
            return;
        }
        let r0 = &self.row(j)[lo..hi];
        let r1 = &self.row(j + 1)[lo..hi];
        let o = &mut out[(first + lo as isize) as usize..(first + hi as isize) as usize];
        add_lanes_dispatch(self.avx2, o, r0, r1, 1.0 - f, f, amp);
    }

    /// [`FdKernel::add`] without the SIMD dispatch: inlined into the caller so that it
    /// takes the caller's target features (used inside the AVX2 image loop).
    #[inline(always)]
    pub fn add_inline(&self, out: &mut [f32], tau: f64, amp: f32) {
        let (first, j, f) = self.locate(tau);
        let (lo, hi) = clip(first, self.taps, out.len());
        if lo >= hi {
            return;
        }
        let r0 = &self.row(j)[lo..hi];
        let r1 = &self.row(j + 1)[lo..hi];
        let o = &mut out[(first + lo as isize) as usize..(first + hi as isize) as usize];
        add_body(o, r0, r1, amp * (1.0 - f), amp * f);
    }

    /// Whether the AVX2 path is used.
    pub fn simd(&self) -> bool {
        self.avx2
    }

    /// Disables the AVX2 path (to compare it with the portable one).
    pub fn without_simd(mut self) -> Self {
        self.avx2 = false;
        self
    }
}

/// Tap range `[lo, hi)` of a kernel starting at `first` that lands inside `0..n`.
#[inline(always)]
fn clip(first: isize, taps: usize, n: usize) -> (usize, usize) {
    let lo = (-first).max(0) as usize;
    let hi = ((n as isize - first).max(0) as usize).min(taps);
    (lo.min(taps), hi)
}

fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

// The same body compiled twice: the portable twin and an AVX2 one. No `mul_add`, so both
// round identically and give bit-identical results (tested).
#[inline(always)]
fn add_body(o: &mut [f32], r0: &[f32], r1: &[f32], g0: f32, g1: f32) {
    for ((o, &a), &b) in o.iter_mut().zip(r0).zip(r1) {
        *o += g0 * a + g1 * b;
    }
}

#[inline(always)]
fn add_lanes_body(o: &mut [[f32; 8]], r0: &[f32], r1: &[f32], w0: f32, w1: f32, amp: &[f32; 8]) {
    for ((o, &a), &b) in o.iter_mut().zip(r0).zip(r1) {
        let h = w0 * a + w1 * b;
        for l in 0..8 {
            o[l] += h * amp[l];
        }
    }
}

#[inline(always)]
fn add_lanes_dispatch(
    avx2: bool,
    o: &mut [[f32; 8]],
    r0: &[f32],
    r1: &[f32],
    w0: f32,
    w1: f32,
    amp: &[f32; 8],
) {
    #[cfg(target_arch = "x86_64")]
    if avx2 {
        // SAFETY: AVX2 presence was checked when the kernel was built.
        unsafe { add_lanes_avx2(o, r0, r1, w0, w1, amp) };
        return;
    }
    let _ = avx2;
    add_lanes_scalar(o, r0, r1, w0, w1, amp);
}

fn add_scalar(o: &mut [f32], r0: &[f32], r1: &[f32], g0: f32, g1: f32) {
    add_body(o, r0, r1, g0, g1)
}

fn add_lanes_scalar(o: &mut [[f32; 8]], r0: &[f32], r1: &[f32], w0: f32, w1: f32, amp: &[f32; 8]) {
    add_lanes_body(o, r0, r1, w0, w1, amp)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn add_avx2(o: &mut [f32], r0: &[f32], r1: &[f32], g0: f32, g1: f32) {
    add_body(o, r0, r1, g0, g1)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn add_lanes_avx2(
    o: &mut [[f32; 8]],
    r0: &[f32],
    r1: &[f32],
    w0: f32,
    w1: f32,
    amp: &[f32; 8],
) {
    // Explicit intrinsics: left alone, LLVM vectorises across taps with shuffles; the
    // natural vector here is the 8 lanes. Same mul-then-add as the portable body.
    use std::arch::x86_64::*;
    // SAFETY: AVX2 is enabled for this function; all pointers come from in-bounds slices of
    // `[f32; 8]` (32 bytes, unaligned loads/stores).
    unsafe {
        let a = _mm256_loadu_ps(amp.as_ptr());
        // Interpolate the taps first (vectorised over taps), then one 8-lane mul+add per tap.
        let mut h = [0.0f32; 512];
        let len = o.len();
        for (start, chunk) in (0..len).step_by(512).map(|s| (s, (len - s).min(512))) {
            add_body_into(
                &mut h[..chunk],
                &r0[start..start + chunk],
                &r1[start..start + chunk],
                w0,
                w1,
            );
            for (k, o) in o[start..start + chunk].iter_mut().enumerate() {
                let p = o.as_mut_ptr();
                let hk = _mm256_set1_ps(h[k]);
                _mm256_storeu_ps(p, _mm256_add_ps(_mm256_loadu_ps(p), _mm256_mul_ps(hk, a)));
            }
        }
    }
}

/// `h[k] = w0 r0[k] + w1 r1[k]` (the same expression as the portable body).
#[inline(always)]
fn add_body_into(h: &mut [f32], r0: &[f32], r1: &[f32], w0: f32, w1: f32) {
    for ((h, &a), &b) in h.iter_mut().zip(r0).zip(r1) {
        *h = w0 * a + w1 * b;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_exact_kernel() {
        for taps in [81usize, 352, 32] {
            let k = FdKernel::new(taps);
            let mut worst = 0.0f64;
            for i in 0..997 {
                let tau = 500.0 + i as f64 * 0.001003;
                for t in 0..taps {
                    let (idx, v) = k.tap(tau, t);
                    let e = exact(taps, idx as f64 - tau);
                    worst = worst.max((v as f64 - e).abs());
                }
            }
            assert!(worst < 2e-6, "taps {taps}: {worst}");
        }
    }

    #[test]
    fn taps_are_the_n_nearest_samples() {
        let k = FdKernel::new(352);
        let (first, _, _) = k.locate(274.553);
        assert_eq!(first, 274 - 176 + 1); // rir-generator: floor(τ) − Tw/2 + 1
        let k = FdKernel::new(81);
        let (first, _, _) = k.locate(274.553);
        assert_eq!(first, 275 - 40);
    }

    #[test]
    fn simd_and_portable_paths_are_bit_identical() {
        let a = FdKernel::new(81);
        let b = FdKernel::new(81).without_simd();
        let (mut x, mut y) = (vec![0.0f32; 2000], vec![0.0f32; 2000]);
        let (mut xl, mut yl) = (vec![[0.0f32; 8]; 2000], vec![[0.0f32; 8]; 2000]);
        let amp = [0.3, -0.2, 0.1, 1.0, 0.5, 0.25, 0.125, 0.0];
        for i in 0..500 {
            let tau = -30.0 + i as f64 * 4.1237;
            a.add(&mut x, tau, 0.37);
            b.add(&mut y, tau, 0.37);
            a.add_lanes(&mut xl, tau, &amp);
            b.add_lanes(&mut yl, tau, &amp);
        }
        assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
        assert!(
            xl.iter()
                .flatten()
                .zip(yl.iter().flatten())
                .all(|(p, q)| p.to_bits() == q.to_bits())
        );
    }
}
