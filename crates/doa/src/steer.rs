//! Steered response power (SRP-PHAT; DiBiase 2000, "A high-accuracy, low-latency technique for
//! talker localization in reverberant environments using microphone arrays", PhD thesis,
//! Brown University): pair correlations read at the lags a far-field source in a given
//! direction would cause, and summed over the pairs,
//!
//! `P(u) = Σ_pairs g_ij(τ_ij(u))`,  `τ_ij(u) = u·(p_j − p_i)/c · fs`  ([`crate::pairs`]),
//!
//! between integer lags by linear interpolation ([`interpolate`]). [`Steering`] tabulates the
//! fractional lag index of every (direction, pair) once per layout and grid; the classical
//! SRP-PHAT baseline ([`crate::estimate::srp_phat`]) and the maps for learning
//! ([`crate::srp::SrpMap`]) both steer through it.

use crate::Layout;
use crate::pairs::far_field_lag;

/// `r` at the fractional index `k` of its `len` (≥ 2) values, linearly interpolated:
/// `r(i)(1 − f) + r(i + 1) f` with `i = ⌊k⌋` and `f = k − i`, both clamped to the ends (so `k`
/// outside `[0, len − 1]` reads the end value).
///
/// ```
/// let r = [0.0f32, 1.0, 3.0];
/// assert_eq!(sneak_doa::steer::interpolate(3, 1.25, |i| r[i]), 1.5);
/// assert_eq!(sneak_doa::steer::interpolate(3, 7.0, |i| r[i]), 3.0);
/// ```
pub fn interpolate(len: usize, k: f64, r: impl Fn(usize) -> f32) -> f64 {
    let i = k.floor().clamp(0.0, (len - 2) as f64) as usize;
    let f = (k - i as f64).clamp(0.0, 1.0);
    r(i) as f64 * (1.0 - f) + r(i + 1) as f64 * f
}

/// Where each pair's correlation is read for each direction of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Steering {
    /// Lags L_p of each pair (its correlation holds 2L_p + 1 values, τ = −L_p … L_p).
    max_lags: Vec<usize>,
    /// Per (direction, pair), direction-major: the fractional lag index `τ + L_p`, τ clamped
    /// to ±L_p.
    index: Vec<f64>,
}

impl Steering {
    /// The steering of `pairs` of `layout` (pair p's lags ±`max_lags[p]`) to the unit
    /// `directions`, at `fs_hz` and `c_m_s`.
    pub fn new(
        layout: &Layout,
        pairs: &[(usize, usize)],
        max_lags: Vec<usize>,
        directions: impl IntoIterator<Item = [f64; 3]>,
        fs_hz: f64,
        c_m_s: f64,
    ) -> Self {
        assert_eq!(pairs.len(), max_lags.len(), "one lag range per pair");
        let mut index = Vec::new();
        for u in directions {
            for (&(i, j), &l) in pairs.iter().zip(&max_lags) {
                let (pi, pj) = (layout.mics[i].position, layout.mics[j].position);
                let l = l as f64;
                index.push(far_field_lag(u, pi, pj, fs_hz, c_m_s).clamp(-l, l) + l);
            }
        }
        Steering { max_lags, index }
    }

    /// Directions of the grid.
    pub fn directions(&self) -> usize {
        self.index.len() / self.max_lags.len().max(1)
    }

    /// Pairs steered.
    pub fn pairs(&self) -> usize {
        self.max_lags.len()
    }

    /// `P` of direction `cell`: the sum over pairs p, in order, of pair p's correlation
    /// `r(p, q)` (q = τ + L_p, 0 … 2L_p) interpolated at the direction's lag.
    pub fn power(&self, cell: usize, r: impl Fn(usize, usize) -> f32) -> f64 {
        let np = self.max_lags.len();
        let mut v = 0.0f64;
        for (p, &k) in self.index[cell * np..(cell + 1) * np].iter().enumerate() {
            v += interpolate(2 * self.max_lags[p] + 1, k, |q| r(p, q));
        }
        v
    }
}
