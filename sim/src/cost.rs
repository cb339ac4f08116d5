//! What a [`crate::compute_rir`] call will cost, known before any work is done.
//!
//! The image count is bounded, not guessed: the images along one axis of length L are two
//! lattices of period 2L (`±s + 2mL`), so the 3-D images are 8 lattices of cell
//! `2Lx × 2Ly × 2Lz`. Every lattice point inside the sphere of radius R owns a cell that
//! lies inside the sphere grown by that cell (the Minkowski sum of a ball and a box), whose
//! volume is given by Steiner's formula for a box of edges a, b, c (faces, quarter-cylinders
//! along the 12 edges, eighth-balls at the 8 corners):
//!
//! `V(R) = abc + 2R(ab + bc + ca) + πR²(a + b + c) + 4/3 πR³`.
//!
//! Dividing by the cell volume gives an upper bound per lattice that, unlike
//! `4/3 πR³ / V`, holds for thin rooms too (a 0.5 × 0.5 × 10⁴ m "room" has far more images
//! within R = 5 km than the volume ratio says). An order limit N bounds the count by the
//! L1 diamond `1 + 2N(2N² + 3N + 4)/3` as well.
//!
//! The work unit is one multiply-add of a kernel tap into one band lane: images × mics ×
//! taps × lanes, plus the per-sample costs (buffers, crossover, the hybrid tail's bands).
//! At ≈ 1–2·10⁹ units/s per core (measured in BENCHMARKS.md), the default budget
//! [`DEFAULT_WORK_BUDGET`](crate::DEFAULT_WORK_BUDGET) is a few minutes on two cores.

use crate::mic::Mic;
use crate::options::RirOptions;
use crate::room::Room;
use crate::source::Source;

/// Largest accepted [`RirCost::memory_bytes`]: 4 GiB, a sixth of this project's 24-GiB machines.
pub const MAX_MEMORY_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Per-sample cost (work units) of each output sample and lane outside the image loop:
/// buffer zeroing and reduction over the slabs, crossover FFTs, the tail's envelope.
const PER_SAMPLE_LANE: f64 = 16.0;

/// The estimated cost of one RIR set, from the geometry and options alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RirCost {
    /// Radius (m) of the sphere of images kept, around the mic array's centre: the
    /// renderer culls with exactly this value.
    pub radius_m: f64,
    /// The mic array's centre (m), the sphere's centre.
    pub center_m: [f64; 3],
    /// Upper bound on the number of images inside that sphere.
    pub images: f64,
    /// `images × mics`.
    pub image_mic_pairs: f64,
    /// Taps of the fractional-delay kernel.
    pub fd_taps: usize,
    /// Band lanes rendered (1 broadband, 8 per band).
    pub lanes: usize,
    /// Output samples per mic.
    pub samples: usize,
    /// Total work units: `pairs × taps × lanes + samples × mics × lanes × 16`, plus the
    /// hybrid tail's noise banks (`8 × len log₂ len` per mic) where it has them.
    pub work: f64,
    /// Peak memory (bytes) of the buffers: per-slab image buffers, the output, and the
    /// hybrid tail's noise banks.
    pub memory_bytes: f64,
}

impl RirCost {
    /// Estimates the cost of `compute_rir(room, source, mics, opts)` without doing it.
    /// Inputs are not validated here; non-finite inputs give a non-finite estimate.
    pub fn estimate(room: &Room, _source: &Source, mics: &[Mic], opts: &RirOptions) -> Self {
        let n = opts.n_samples();
        let delay = opts.convention.delay_samples(opts.fd_taps);
        let freq_dep = opts.frequency_dependent
            || opts.air_absorption
            || room.is_frequency_dependent()
            || mics.iter().any(|m| m.bands.is_some());
        let lanes = if freq_dep { 8 } else { 1 };
        let t_end = match opts.hybrid {
            Some(h) => (h.transition_s * opts.fs_hz).min(n as f64),
            None => n as f64,
        };
        // The exact expression the renderer culls with (`compute_rir_into` reads radius_m).
        let r_max = ((t_end - delay) / (opts.fs_hz / opts.c_m_s)).max(0.0);
        let center = mean_position(mics);
        let spread = mics
            .iter()
            .map(|m| dist(m.position_m, center))
            .fold(0.0, f64::max);
        let jitter = opts
            .random_ism
            .map_or(0.0, |r| r.max_displacement_m.max(0.0) * 3f64.sqrt());
        let radius_m = r_max + spread + jitter + 1e-9;
        let mut images = lattice_bound(room.size_m, radius_m);
        if let Some(o) = opts.max_order {
            let o = o as f64;
            images = images.min(1.0 + 2.0 * o * (2.0 * o * o + 3.0 * o + 4.0) / 3.0);
        }
        let image_mic_pairs = images * mics.len() as f64;
        let m = mics.len() as f64;
        let mut work = image_mic_pairs * opts.fd_taps as f64 * lanes as f64
            + n as f64 * m * lanes as f64 * PER_SAMPLE_LANE;
        let slabs = if lanes == 1 { 8.0 } else { 4.0 };
        let mut memory_bytes = 4.0 * m * n as f64 * (1.0 + slabs * lanes as f64);
        if opts.hybrid.is_some() {
            let len = crate::details::tail_noise::TailNoise::len_for(n) as f64;
            work += 8.0 * len * len.log2() * m;
            memory_bytes += 8.0 * 4.0 * len * m;
        }
        RirCost {
            radius_m,
            center_m: center,
            images,
            image_mic_pairs,
            fd_taps: opts.fd_taps,
            lanes,
            samples: n,
            work,
            memory_bytes,
        }
    }
}

/// Upper bound on the images within `r` of any point: 8 lattices of cell `2L`, each with at
/// most `Steiner(cell ⊕ ball r) / cell` points.
fn lattice_bound(size: [f64; 3], r: f64) -> f64 {
    let [a, b, c] = size.map(|l| 2.0 * l);
    let pi = std::f64::consts::PI;
    let per_lattice = 1.0
        + r * 2.0 * (1.0 / a + 1.0 / b + 1.0 / c)
        + pi * r * r * (1.0 / (a * b) + 1.0 / (b * c) + 1.0 / (c * a))
        + 4.0 / 3.0 * pi * r.powi(3) / (a * b * c);
    8.0 * per_lattice
}

pub(crate) fn mean_position(mics: &[Mic]) -> [f64; 3] {
    let mut c = [0.0; 3];
    for m in mics {
        for (ca, pa) in c.iter_mut().zip(m.position_m) {
            *ca += pa;
        }
    }
    let k = mics.len().max(1) as f64;
    c.map(|v| v / k)
}

pub(crate) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::details::image::axis_images;

    /// Counts the images inside the sphere exactly, as the renderer enumerates them.
    fn exact(size: [f64; 3], s: [f64; 3], c: [f64; 3], r: f64) -> f64 {
        let mut ax: [Vec<_>; 3] = Default::default();
        for a in 0..3 {
            axis_images(s[a], size[a], c[a], r, u32::MAX, &mut ax[a]);
        }
        let mut n = 0.0;
        for x in &ax[0] {
            for y in &ax[1] {
                for z in &ax[2] {
                    let d2 = (x.coord - c[0]).powi(2)
                        + (y.coord - c[1]).powi(2)
                        + (z.coord - c[2]).powi(2);
                    if d2 < r * r {
                        n += 1.0;
                    }
                }
            }
        }
        n
    }

    #[test]
    fn the_bound_holds_for_ordinary_and_thin_rooms_and_is_tight_for_ordinary_ones() {
        // (size, source, mic-array centre, radius). The second: a source 1 m above the floor
        // of a tall thin shaft, so the floor image doubles the disk of images in reach.
        let cases = [
            ([6.0, 5.0, 3.0], [1.5, 4.0, 1.2], [3.0, 2.5, 1.0], 60.0),
            ([6.0, 5.0, 3.0], [1.5, 4.0, 1.2], [3.0, 2.5, 1.0], 200.0),
            ([0.5, 0.5, 40.0], [0.2, 0.3, 1.0], [0.25, 0.25, 2.0], 30.0),
            (
                [0.2, 30.0, 30.0],
                [0.1, 3.0, 20.0],
                [0.15, 10.0, 10.0],
                15.0,
            ),
            ([3.0, 4.0, 2.5], [1.0, 1.0, 1.0], [2.0, 3.0, 1.5], 0.5),
        ];
        for (size, s, c, r) in cases {
            let n = exact(size, s, c, r);
            let b = lattice_bound(size, r);
            assert!(b >= n, "{size:?} r={r}: bound {b} < exact {n}");
            // The volume ratio alone underestimates thin rooms.
            let naive =
                4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / (size[0] * size[1] * size[2]);
            if size == [0.5, 0.5, 40.0] {
                assert!(naive < 0.6 * n, "naive {naive} vs exact {n}");
            }
            // Conservative by the surface terms, O(L/R): 1.4x at R = 60 m (the 0.175-s
            // default hybrid reach), 1.1x at R = 200 m.
            if size == [6.0, 5.0, 3.0] {
                let slack = if r > 100.0 { 1.15 } else { 1.5 };
                assert!(b < slack * n, "bound {b} vs exact {n}: too loose");
            }
        }
    }
}
