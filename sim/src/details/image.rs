//! Image-source enumeration for a shoebox (Allen & Berkley 1979).
//!
//! Along one axis of length L with the source at s, the images sit at
//! `x(m, q) = (1 − 2q) s + 2 m L` for m ∈ ℤ, q ∈ {0, 1}. The path to image (m, q) reflects
//! `|m − q|` times on the wall at 0 and `|m|` times on the wall at L, `|2m − q|` in total
//! (rir-generator's and pyroomacoustics' order). A 3-D image is one choice per axis, so the
//! images are enumerated as a product of three per-axis lists, each sorted by distance to
//! the mic-array centre: the nested loops then stop at the first entry outside the sphere
//! of radius R, visiting exactly the images inside it (no cube, no L1 diamond).

/// One image coordinate along one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisImage {
    /// Image coordinate (m).
    pub coord: f64,
    /// Lattice index m.
    pub m: i32,
    /// Mirror flag q (1 = odd number of reflections on this axis).
    pub q: u8,
    /// Reflections on the wall at 0.
    pub n_lo: u32,
    /// Reflections on the wall at L.
    pub n_hi: u32,
    /// Total reflections on this axis, `|2m − q|`.
    pub order: u32,
}

/// Fills `out` with the images along one axis (wall length `l`, source coordinate `s`)
/// whose coordinate is within `radius` of `center` and whose order on this axis is at most
/// `max_order`, sorted by that distance.
pub fn axis_images(
    s: f64,
    l: f64,
    center: f64,
    radius: f64,
    max_order: u32,
    out: &mut Vec<AxisImage>,
) {
    out.clear();
    // Saturating: an absurd radius (e.g. c = 1e213 m/s with an order limit) must not overflow.
    let m_max = (((radius + center.abs() + s.abs()) / (2.0 * l)).ceil() as i64)
        .saturating_add(1)
        .min(max_order as i64 / 2 + 1);
    for m in -m_max..=m_max {
        for q in 0..2u8 {
            let coord = (1.0 - 2.0 * q as f64) * s + 2.0 * m as f64 * l;
            if (coord - center).abs() < radius
                && (2 * m - q as i64).unsigned_abs() <= max_order as u64
            {
                out.push(AxisImage {
                    coord,
                    m: m as i32,
                    q,
                    n_lo: (m - q as i64).unsigned_abs() as u32,
                    n_hi: m.unsigned_abs() as u32,
                    order: (2 * m - q as i64).unsigned_abs() as u32,
                });
            }
        }
    }
    // Ties broken by (m, q) so the order never depends on anything but the geometry.
    out.sort_by(|a, b| {
        (a.coord - center)
            .abs()
            .total_cmp(&(b.coord - center).abs())
            .then(a.m.cmp(&b.m))
            .then(a.q.cmp(&b.q))
    });
}

/// Splits the sorted x-images (those with `dx² < r2`) into `k` contiguous slabs of about
/// equal work, a slab's work being the disk area `r2 − dx²` it spans. Returns `k + 1`
/// boundaries. Depends only on the geometry, so results never depend on thread count.
pub fn slab_bounds(xs: &[AxisImage], center: f64, r2: f64, k: usize, out: &mut Vec<usize>) {
    out.clear();
    let n = xs
        .iter()
        .take_while(|e| (e.coord - center).powi(2) < r2)
        .count();
    let w = |e: &AxisImage| (r2 - (e.coord - center).powi(2)).max(0.0);
    let total: f64 = xs[..n].iter().map(w).sum();
    out.push(0);
    let mut acc = 0.0;
    let mut next = 1;
    for (i, e) in xs[..n].iter().enumerate() {
        acc += w(e);
        while next < k && acc >= total * next as f64 / k as f64 {
            out.push(i + 1);
            next += 1;
        }
    }
    while out.len() < k + 1 {
        out.push(n);
    }
    out[k] = n;
}

/// Uniform draw in [−1, 1) from a hash.
#[inline]
pub fn unit_signed(h: u64) -> f64 {
    (h >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
}
