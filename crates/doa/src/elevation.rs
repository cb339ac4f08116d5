//! The elevation profile of the pooled GCC-PHAT: a distance cue for sounds on the floor.
//!
//! A footstep sounds at the floor; mics h ≈ 0.95 m up hear it from the elevation
//! `e = −atan(h / r)` at horizontal distance r (0.5 m: −62°, 1.7 m: −29°, 3 m: −18°). For a
//! horizontal array every pair's delay scales with cos e, so how far below the horizon the
//! correlations' peaks fit best is a cue to distance that comes from the rig's geometry, not
//! from the room's reverberation or from anyone's level convention. The profile is, per time
//! segment s and elevation e of [`PROFILE_ELEVATIONS_DEG`], the best steered response over
//! azimuth,
//!
//! `Q(e, s) = max_a (1/P) Σ_pairs g_ij(τ_ij(e, a), s)`
//!
//! on a 1° azimuth grid ([`crate::srp`]'s steering of [`crate::gcc::GccSegments`]' pooled maps;
//! linear interpolation between lags). A layout symmetry (a rotation or reflection about the
//! vertical axis, multiples of 1°) maps the azimuth grid onto itself and leaves `Q` unchanged.

use crate::Layout;
use crate::pairs::direction;
use crate::steer::Steering;
use std::f64::consts::TAU;

/// Elevations of the profile (deg above the mic plane): the horizon down to 80° below it in
/// 2.5° steps, i.e. floor distances from ∞ to 0.18 h. At −50° a 5° step moves the 0.34-m
/// diagonal pair's lag by 3 samples, more than a PHAT peak is wide: hence the finer grid.
pub const PROFILE_ELEVATIONS_DEG: [f64; 33] = {
    let mut e = [0.0; 33];
    let mut i = 0;
    while i < 33 {
        e[i] = -2.5 * i as f64;
        i += 1;
    }
    e
};

/// Bound of a standardised profile's values ([`ElevationProfile::standardised`]).
pub const PROFILE_CLAMP: f32 = 4.0;

/// Azimuths searched per elevation: 1° over 360°.
pub const PROFILE_AZIMUTHS: usize = 360;

/// The steering of a layout's pairs to the profile's grid.
#[derive(Clone, Debug, PartialEq)]
pub struct ElevationProfile {
    steering: Steering,
    /// One profile per clip from its steps' onsets ([`crate::gcc::PairGeometry::onset_pooled`]:
    /// the direct sound, transient-masked), standardised over elevations and repeated in every
    /// segment, instead of one per segment of the energy-weighted maps
    /// (`features.elevation_onsets`).
    pub onsets: bool,
}

impl ElevationProfile {
    /// The profile of `pairs` of `layout`, each correlated over lags ±`max_lag` (a
    /// [`crate::gcc::PairGeometry`]'s), at `fs_hz` and `c_m_s`.
    pub fn new(
        layout: &Layout,
        pairs: &[(usize, usize)],
        max_lag: usize,
        fs_hz: f64,
        c_m_s: f64,
    ) -> Self {
        let cells = PROFILE_ELEVATIONS_DEG.iter().flat_map(|el| {
            let el = el.to_radians();
            (0..PROFILE_AZIMUTHS)
                .map(move |k| direction(k as f64 * TAU / PROFILE_AZIMUTHS as f64, el))
        });
        let lags = vec![max_lag; pairs.len()];
        let steering = Steering::new(layout, pairs, lags, cells, fs_hz, c_m_s);
        ElevationProfile {
            steering,
            onsets: false,
        }
    }

    /// Values per segment: one per elevation.
    pub fn elevations(&self) -> usize {
        PROFILE_ELEVATIONS_DEG.len()
    }

    /// A profile (`[elevation]`) as `(Q(e) − mean_e Q) / sd_e Q`, clamped to ±[`PROFILE_CLAMP`]:
    /// its shape, whatever the correlations' height (all zeros if flat).
    pub fn standardised(&self, q: &[f32]) -> Vec<f32> {
        let n = q.len().max(1) as f64;
        let mean = q.iter().map(|&v| v as f64).sum::<f64>() / n;
        let sd = (q.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n).sqrt();
        q.iter()
            .map(|&v| {
                if sd > 1e-9 {
                    (((v as f64 - mean) / sd) as f32).clamp(-PROFILE_CLAMP, PROFILE_CLAMP)
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// `Q(e, s)` from the pooled GCC-PHAT `pooled` (`[pair][lag][segment]`, `lags` lags per
    /// pair, `segments` segments): `[elevation][segment]`.
    pub fn compute(&self, pooled: &[f32], lags: usize, segments: usize) -> Vec<f32> {
        let np = self.steering.pairs().max(1) as f64;
        let mut out = vec![f32::NEG_INFINITY; self.elevations() * segments];
        for e in 0..self.elevations() {
            for a in 0..PROFILE_AZIMUTHS {
                let cell = e * PROFILE_AZIMUTHS + a;
                for seg in 0..segments {
                    let v = self
                        .steering
                        .power(cell, |p, q| pooled[(p * lags + q) * segments + seg]);
                    let o = &mut out[e * segments + seg];
                    *o = o.max((v / np) as f32);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SPEED_OF_SOUND_M_S;
    use crate::gcc::{GccSegments, PairGeometry};
    use crate::stft::Stft;

    /// A plane wave from (az, el) at the mics of `l`: 300 tones at random frequencies over
    /// 0.3-20 kHz, each mic's copy delayed exactly (fractional delays, as in a room).
    fn plane_wave(l: &Layout, az: f64, el: f64, n: usize) -> Vec<Vec<f32>> {
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        };
        let tones: Vec<(f64, f64)> = (0..300)
            .map(|_| (300.0 + 19_700.0 * next(), TAU * next()))
            .collect();
        let u = direction(az, el);
        l.mics
            .iter()
            .map(|m| {
                let delay = -(0..3).map(|k| u[k] * m.position[k]).sum::<f64>() / SPEED_OF_SOUND_M_S;
                (0..n)
                    .map(|i| {
                        let t = i as f64 / 44_100.0 - delay;
                        tones
                            .iter()
                            .map(|(f, ph)| (TAU * f * t + ph).sin())
                            .sum::<f64>() as f32
                    })
                    .collect()
            })
            .collect()
    }

    /// A plane wave from 50° below the horizon peaks the profile there, one from the horizon
    /// at the horizon, whatever the azimuth: the profile tells the two apart.
    #[test]
    fn the_profile_peaks_at_the_arrival_elevation() {
        let l = Layout::square4(0.12, 0.95);
        let fs = 44_100.0;
        let gcc = GccSegments {
            geometry: PairGeometry::from_layout(&l, fs, SPEED_OF_SOUND_M_S),
            segments: 2,
            levels: None,
            elevation: None,
        };
        let g = &gcc.geometry;
        let prof = ElevationProfile::new(&l, &g.pairs, g.max_lag, fs, SPEED_OF_SOUND_M_S);
        let mut stft = Stft::new();
        for (az_deg, el_deg) in [
            (30.0f64, -50.0f64),
            (200.0, -50.0),
            (75.0, 0.0),
            (300.0, -20.0),
        ] {
            let x = plane_wave(&l, az_deg.to_radians(), el_deg.to_radians(), 11_025);
            let pooled = gcc.compute(&x, &mut stft);
            let q = prof.compute(&pooled, gcc.geometry.lags(), gcc.segments);
            for seg in 0..2 {
                let best = (0..prof.elevations())
                    .max_by(|&a, &b| q[a * 2 + seg].total_cmp(&q[b * 2 + seg]))
                    .unwrap();
                let got = PROFILE_ELEVATIONS_DEG[best];
                assert!(
                    (got - el_deg).abs() <= 5.0,
                    "az {az_deg} el {el_deg}: peak at {got}"
                );
            }
        }
    }

    /// Footsteps from 30° below the horizon under a steady fan from 80° below (the robot's
    /// base fan, under the mics; per bin about half the steps' power): the onset profile peaks at the
    /// steps' elevation — the fan never rises — and is one profile per clip, where the
    /// segments' energy-weighted profile peaks at the fan.
    #[test]
    fn the_onset_profile_finds_the_steps_under_a_steady_fan() {
        let l = Layout::square4(0.12, 0.95);
        let fs = 44_100.0;
        let n = 44_100;
        let steps = plane_wave(&l, 40f64.to_radians(), -30f64.to_radians(), n);
        let fan = plane_wave(&l, 200f64.to_radians(), -80f64.to_radians(), n);
        // Four steps: a 3-ms raised-cosine attack, a 25-ms decay.
        let env = |i: usize| -> f32 {
            let k = i % 11_025;
            if !(2_000..6_000).contains(&k) {
                return 0.0;
            }
            let t = (k - 2_000) as f32 / 44.1; // ms
            let attack = if t < 3.0 {
                0.5 - 0.5 * (std::f32::consts::PI * t / 3.0).cos()
            } else {
                1.0
            };
            attack * (-(t - 3.0).max(0.0) / 25.0).exp()
        };
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..n)
                    .map(|i| env(i) * steps[m][i] + 0.7 * fan[m][i])
                    .collect()
            })
            .collect();
        let mut gcc = GccSegments {
            geometry: PairGeometry::from_layout(&l, fs, SPEED_OF_SOUND_M_S),
            segments: 2,
            levels: None,
            elevation: None,
        };
        let g = gcc.geometry.clone();
        let mut profile = ElevationProfile::new(&l, &g.pairs, g.max_lag, fs, SPEED_OF_SOUND_M_S);
        profile.onsets = true;
        gcc.elevation = Some(profile);
        let feat = gcc.compute(&x, &mut Stft::new());
        let lags = g.lags();
        let row = &feat[g.pairs.len() * lags * 2..];
        let q: Vec<f32> = (0..PROFILE_ELEVATIONS_DEG.len())
            .map(|e| row[e * 2])
            .collect();
        assert!(
            (0..q.len()).all(|e| row[e * 2 + 1] == q[e]),
            "one profile per clip"
        );
        let peak = |q: &[f32]| {
            let best = (0..q.len()).max_by(|&a, &b| q[a].total_cmp(&q[b])).unwrap();
            PROFILE_ELEVATIONS_DEG[best]
        };
        let got = peak(&q);
        assert!((got + 30.0).abs() <= 5.0, "peak at {got}: {q:?}");
        // The segments' energy-weighted profile hears the fan here.
        if let Some(e) = gcc.elevation.as_mut() {
            e.onsets = false;
        }
        let feat = gcc.compute(&x, &mut Stft::new());
        let row = &feat[g.pairs.len() * lags * 2..];
        let plain: Vec<f32> = (0..PROFILE_ELEVATIONS_DEG.len())
            .map(|e| row[e * 2])
            .collect();
        assert!(
            peak(&plain) <= -70.0,
            "plain profile peaks at {}",
            peak(&plain)
        );
    }
}
