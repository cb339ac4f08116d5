//! Mic pairs of a layout and the delays between them: the geometry every GCC-PHAT and SRP-PHAT
//! computation here starts from.
//!
//! **Lag sign** (the one convention of this crate): for mics i and j, `τ_ij = t_i − t_j`, the
//! time by which mic i hears a sound *after* mic j, in samples. A far-field source in the unit
//! direction u (pointing from the array towards it) reaches the mic at p at `−u·p / c`, so
//!
//! `τ_ij(u) = u·(p_j − p_i) / c · fs`   ([`far_field_lag`]),
//!
//! and `|τ_ij| ≤ |p_j − p_i| / c · fs`, which [`lag_bound`] rounds up to whole samples.
//! [`crate::phat`]'s cross-correlation `g_ij(τ)` peaks at this τ.

use crate::Layout;

/// All pairs (i, j), i < j, of `mics` mics, in lexicographic order: (0,1), (0,2), …, (M−2, M−1).
///
/// ```
/// assert_eq!(sneak_doa::pairs::all_pairs(3), vec![(0, 1), (0, 2), (1, 2)]);
/// ```
pub fn all_pairs(mics: usize) -> Vec<(usize, usize)> {
    (0..mics)
        .flat_map(|i| (i + 1..mics).map(move |j| (i, j)))
        .collect()
}

/// Euclidean distance between two points (m).
pub fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// The largest distance between two mics of `layout` (m; 0 for fewer than two).
pub fn max_distance(layout: &Layout) -> f64 {
    let mut d_max = 0.0f64;
    for a in &layout.mics {
        for b in &layout.mics {
            d_max = d_max.max(distance(a.position, b.position));
        }
    }
    d_max
}

/// The largest delay between two mics `distance_m` apart, rounded up to whole samples:
/// `⌈d / c · fs⌉`.
///
/// ```
/// use sneak_doa::{SPEED_OF_SOUND_M_S, pairs::lag_bound};
/// // 0.34 m at 343 m/s and 44.1 kHz: 43.7 samples.
/// assert_eq!(lag_bound(0.34, 44_100.0, SPEED_OF_SOUND_M_S), 44);
/// ```
pub fn lag_bound(distance_m: f64, fs_hz: f64, c_m_s: f64) -> usize {
    (distance_m / c_m_s * fs_hz).ceil() as usize
}

/// `τ_ij(u) = u·(p_j − p_i) / c · fs` (samples): how much later mic i at `p_i` hears a plane
/// wave from the unit direction `u` than mic j at `p_j` (see the module doc).
///
/// ```
/// use sneak_doa::{SPEED_OF_SOUND_M_S as C, pairs::far_field_lag};
/// // From straight ahead (+x), the front mic hears first: the back one is later.
/// let (front, back) = ([0.1, 0.0, 1.0], [-0.1, 0.0, 1.0]);
/// let tau = far_field_lag([1.0, 0.0, 0.0], back, front, 44_100.0, C);
/// assert!((tau - 0.2 / C * 44_100.0).abs() < 1e-9);
/// ```
pub fn far_field_lag(u: [f64; 3], p_i: [f64; 3], p_j: [f64; 3], fs_hz: f64, c_m_s: f64) -> f64 {
    let d: f64 = (0..3).map(|x| u[x] * (p_j[x] - p_i[x])).sum();
    d / c_m_s * fs_hz
}

/// The unit vector of azimuth `az_rad` (counter-clockwise from +x) and elevation `el_rad`
/// (above the horizontal plane): `(cos el cos az, cos el sin az, sin el)`.
pub fn direction(az_rad: f64, el_rad: f64) -> [f64; 3] {
    [
        el_rad.cos() * az_rad.cos(),
        el_rad.cos() * az_rad.sin(),
        el_rad.sin(),
    ]
}
