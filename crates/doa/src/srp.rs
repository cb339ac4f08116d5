//! Steered-response power maps for learning: the segment-pooled GCC-PHAT of
//! [`crate::gcc::GccSegments`] steered to a grid of far-field directions (SRP-PHAT, DiBiase
//! 2000), the input of SRP-DNN and Cross3D. Where GCC-PHAT is a function of mic pairs and lags,
//! the map is a function of direction, so a network reading it need not learn the array's
//! geometry, and a rotation of the layout is a shift of the azimuth axis.
//!
//! `P(e, a, s) = (1/P) Σ_pairs g_ij(τ_ij(e, a), s)` over the P pairs, with
//! `τ_ij = u(e, a)·(p_j − p_i)/c · fs` (the lag at which mic i hears a plane wave from
//! direction u after mic j, the sign of [`crate::pairs`]), linearly interpolated between lags
//! ([`crate::steer`]). Azimuth bin k is `k · 360°/A` counter-clockwise from forward, elevation
//! rows are [`ELEVATIONS_DEG`]; stored `[elevation][azimuth][segment]`.

use crate::Layout;
use crate::gcc::GccSegments;
use crate::pairs::direction;
use crate::steer::Steering;
use crate::stft::Stft;
use crate::symmetry::{Symmetry, Transform};
use std::f64::consts::TAU;

/// Elevations of the map's rows (deg above the mic plane): footsteps 1–4 m from mics ~1 m up
/// arrive from 15–45° below; 0° for sounds at head height.
pub const ELEVATIONS_DEG: [f64; 4] = [-50.0, -30.0, -15.0, 0.0];

/// The steering of a layout's pairs to a direction grid.
#[derive(Clone, Debug, PartialEq)]
pub struct SrpMap {
    /// The pooled GCC-PHAT it steers.
    pub gcc: GccSegments,
    /// Azimuth bins over 360° (a multiple of 8 keeps the stretch4 symmetries on the grid).
    pub azimuths: usize,
    /// Per (elevation, azimuth) cell, where each pair's lags are read.
    steering: Steering,
}

impl SrpMap {
    /// The map of `gcc` (from `layout`, speed of sound `c_m_s`) on `azimuths` bins.
    pub fn new(gcc: GccSegments, layout: &Layout, azimuths: usize, c_m_s: f64) -> Self {
        let g = &gcc.geometry;
        let fs = f64::from(crate::SAMPLE_RATE);
        let cells = ELEVATIONS_DEG.iter().flat_map(|el| {
            let el = el.to_radians();
            (0..azimuths).map(move |k| direction(k as f64 * TAU / azimuths as f64, el))
        });
        let lags = vec![g.max_lag; g.pairs.len()];
        let steering = Steering::new(layout, &g.pairs, lags, cells, fs, c_m_s);
        SrpMap {
            gcc,
            azimuths,
            steering,
        }
    }

    /// Floats per clip.
    pub fn len(&self) -> usize {
        ELEVATIONS_DEG.len() * self.azimuths * self.gcc.segments
    }

    /// Whether the map is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The map of a clip (RMS-normalised channels): `[elevation][azimuth][segment]`.
    pub fn compute(&self, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
        let g = self.gcc.compute(channels, stft);
        let (lags, s) = (self.gcc.geometry.lags(), self.gcc.segments);
        let np = self.steering.pairs() as f64;
        let mut out = vec![0.0f32; self.len()];
        for cell in 0..self.steering.directions() {
            for seg in 0..s {
                let v = self
                    .steering
                    .power(cell, |p, q| g[(p * lags + q) * s + seg]);
                out[cell * s + seg] = (v / np) as f32;
            }
        }
        out
    }

    /// The map of the clip turned by `sym`: azimuth bins moved by its transform (rotations and
    /// reflections of the layout's group keep the grid when `azimuths` is a multiple of 8).
    pub fn permute(&self, feat: &[f32], sym: &Symmetry) -> Vec<f32> {
        let (a, s) = (self.azimuths, self.gcc.segments);
        let step = TAU / a as f64;
        let mut out = vec![0.0f32; feat.len()];
        for e in 0..ELEVATIONS_DEG.len() {
            for k in 0..a {
                let to = sym.transform.map_azimuth(k as f64 * step);
                let kk = ((to / step).round() as usize) % a;
                let (src, dst) = ((e * a + k) * s, (e * a + kk) * s);
                out[dst..dst + s].copy_from_slice(&feat[src..src + s]);
            }
        }
        out
    }
}

/// Whether `sym` maps the grid of `azimuths` bins onto itself.
pub fn on_grid(sym: &Symmetry, azimuths: usize) -> bool {
    let step = TAU / azimuths as f64;
    let x = match sym.transform {
        Transform::Rotation { angle_rad } => angle_rad,
        Transform::Reflection { axis_rad } => 2.0 * axis_rad,
    } / step;
    (x - x.round()).abs() < 1e-6
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SPEED_OF_SOUND_M_S;
    use crate::angle::wrap_deg;
    use crate::gcc::PairGeometry;
    use crate::symmetry::find_symmetries;
    use crate::test_signals::*;

    fn plane_wave(l: &Layout, az: f64, el: f64, n: usize) -> Vec<Vec<f32>> {
        // Broadband noise delayed per mic by whole samples (a far-field source).
        let mut x = 0x9E37_79B9_7F4A_7C15u64;
        let s: Vec<f32> = (0..n + 200)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 40) as f32 / (1u64 << 24) as f32 - 0.5
            })
            .collect();
        let u = [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()];
        l.mics
            .iter()
            .map(|m| {
                let t = -(0..3).map(|k| u[k] * m.position[k]).sum::<f64>() / SPEED_OF_SOUND_M_S
                    * 44_100.0;
                let d = (100.0 - t).round() as usize; // x_m[n] = s[n − t_m]
                s[d..d + n].to_vec()
            })
            .collect()
    }

    fn map(l: &Layout) -> SrpMap {
        let g = GccSegments {
            geometry: PairGeometry::from_layout(l, 44_100.0, SPEED_OF_SOUND_M_S),
            segments: 2,
            levels: None,
            elevation: None,
        };
        SrpMap::new(g, l, 72, SPEED_OF_SOUND_M_S)
    }

    #[test]
    fn a_plane_wave_peaks_at_its_azimuth() {
        let l = Layout::square4(0.12, 1.0);
        let m = map(&l);
        for az_deg in [0.0f64, 35.0, 150.0, 290.0] {
            let x = plane_wave(&l, az_deg.to_radians(), (-30f64).to_radians(), 8192);
            let f = m.compute(&x, &mut Stft::new());
            let (best, _) = (0..m.len() / 2)
                .map(|c| (c % 72, f[c * 2]))
                .fold((0, f32::MIN), |b, (k, v)| if v > b.1 { (k, v) } else { b });
            let err = wrap_deg((best as f64 * 5.0).to_radians(), az_deg.to_radians());
            assert!(err <= 7.5, "{az_deg}: peak at {} deg", best * 5);
        }
    }

    #[test]
    fn permuting_the_map_equals_the_map_of_permuted_channels() {
        let l = Layout::square4(0.12, 1.0);
        let m = map(&l);
        let x = plane_wave(&l, 0.7, -0.4, 4096);
        let mut stft = Stft::new();
        let f = m.compute(&x, &mut stft);
        for sym in find_symmetries(&l) {
            assert!(on_grid(&sym, 72));
            let direct = m.compute(&sym.permute(&x), &mut stft);
            let moved = m.permute(&f, &sym);
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-3, "{sym:?}: {err}");
        }
    }
}
