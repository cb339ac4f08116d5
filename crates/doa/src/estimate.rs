//! The classical baselines' per-clip azimuth estimates (the paper's Table I, plus SRP-PHAT);
//! the trainer's `baselines` runs them over a test split and tabulates them.
//!
//! * **Oracle mic pair** (paper §V): of the candidate pairs, the one "facing the person" — the
//!   candidate whose facing direction (the horizontal normal of the pair axis, pointing away
//!   from the array centre) is nearest the true azimuth. Candidates: with ≥ 4 mics, the front
//!   pair (the two mics with the largest x) and the back pair (the two smallest x), as in the
//!   paper; with 2 or 3 mics, every pair, both normals ([`oracle_candidates`], [`oracle_pick`]).
//! * **Constant front**: the chosen pair's facing direction ([`constant_front`]).
//! * **GCC-PHAT** (Knapp & Carter 1976): the peak of the pair's whole-clip GCC-PHAT
//!   ([`ClipGcc`], lags within ±d/c plus one, parabolic refinement) gives τ = t_a − t_b; with u
//!   the unit vector a→b, n the facing normal and v = n turned 90° counter-clockwise,
//!   θ = ∠n + asin(clamp((v·u)·c·τ/d)), so θ stays within ±90° of ∠n ([`gcc_phat`]).
//! * **SRP-PHAT** (DiBiase 2000): the azimuth that maximises the sum over all mic pairs of the
//!   whole-clip GCC-PHAT at the far-field lags ([`crate::steer`]), searched over 1° of
//!   azimuth × 10° of elevation ([`srp_phat`]).
//!
//! Distances are horizontal for the oracle pair (an azimuth-only estimator) and 3-D for
//! SRP-PHAT; the speed of sound is [`SPEED_OF_SOUND_M_S`], the sample rate [`SAMPLE_RATE`].

use crate::angle::wrap_deg;
use crate::pairs::{all_pairs, direction, distance, lag_bound};
use crate::phat::ClipGcc;
use crate::steer::Steering;
use crate::{Layout, SAMPLE_RATE, SPEED_OF_SOUND_M_S};
use std::f64::consts::PI;

/// A candidate pair with its facing direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCandidate {
    /// First mic.
    pub a: usize,
    /// Second mic.
    pub b: usize,
    /// Facing direction, radians.
    pub facing: f64,
}

fn xy(l: &Layout, i: usize) -> (f64, f64) {
    (l.mics[i].position[0], l.mics[i].position[1])
}

/// The oracle's candidate pairs (see the module doc).
pub fn oracle_candidates(l: &Layout) -> Vec<PairCandidate> {
    let m = l.mics.len();
    let (cx, cy) = (0..m).map(|i| xy(l, i)).fold((0.0, 0.0), |s, p| {
        (s.0 + p.0 / m as f64, s.1 + p.1 / m as f64)
    });
    let normals = |a: usize, b: usize| -> Vec<f64> {
        let (ax, ay) = xy(l, a);
        let (bx, by) = xy(l, b);
        let (ux, uy) = (bx - ax, by - ay);
        // The two horizontal normals of the axis.
        let na = (-ux).atan2(uy); // (uy, -ux)
        let nb = ux.atan2(-uy); // (-uy, ux)
        vec![na, nb]
    };
    let outward = |a: usize, b: usize| -> f64 {
        let (ax, ay) = xy(l, a);
        let (bx, by) = xy(l, b);
        let (mx, my) = ((ax + bx) / 2.0 - cx, (ay + by) / 2.0 - cy);
        let ns = normals(a, b);
        if (ns[0].cos() * mx + ns[0].sin() * my) >= (ns[1].cos() * mx + ns[1].sin() * my) {
            ns[0]
        } else {
            ns[1]
        }
    };
    if m >= 4 {
        let mut idx: Vec<usize> = (0..m).collect();
        idx.sort_by(|&i, &j| xy(l, j).0.total_cmp(&xy(l, i).0));
        let (f, k) = ((idx[0], idx[1]), (idx[m - 1], idx[m - 2]));
        vec![
            PairCandidate {
                a: f.0,
                b: f.1,
                facing: outward(f.0, f.1),
            },
            PairCandidate {
                a: k.0,
                b: k.1,
                facing: outward(k.0, k.1),
            },
        ]
    } else {
        let mut v = Vec::new();
        for a in 0..m {
            for b in a + 1..m {
                for facing in normals(a, b) {
                    v.push(PairCandidate { a, b, facing });
                }
            }
        }
        v
    }
}

/// The candidate facing the true azimuth `theta` (radians); pair (0, 0) facing 0 when there is
/// none.
pub fn oracle_pick(c: &[PairCandidate], theta: f64) -> PairCandidate {
    *c.iter()
        .min_by(|x, y| wrap_deg(x.facing, theta).total_cmp(&wrap_deg(y.facing, theta)))
        .unwrap_or(&PairCandidate {
            a: 0,
            b: 0,
            facing: 0.0,
        })
}

/// The constant-front estimate: the pair's facing direction, wrapped to [0, 2π).
pub fn constant_front(c: PairCandidate) -> f64 {
    c.facing.rem_euclid(2.0 * PI)
}

/// The unit vector a→b in the horizontal plane and the horizontal distance (m).
fn horizontal_axis(l: &Layout, a: usize, b: usize) -> ((f64, f64), f64) {
    let (ax, ay) = xy(l, a);
    let (bx, by) = xy(l, b);
    let d = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
    (((bx - ax) / d.max(1e-12), (by - ay) / d.max(1e-12)), d)
}

/// GCC-PHAT azimuth (radians in [0, 2π)) for one pair candidate (see the module doc).
pub fn gcc_phat(gcc: &ClipGcc, l: &Layout, c: PairCandidate) -> f64 {
    let fs = SAMPLE_RATE as f64;
    let ((ux, uy), d) = horizontal_axis(l, c.a, c.b);
    // One lag beyond the geometric bound, so the peak has neighbours to refine with.
    let max_lag = lag_bound(d, fs, SPEED_OF_SOUND_M_S) + 1;
    let r = gcc.xcorr(c.a, c.b, max_lag);
    let (mut best, mut bv) = (0usize, f32::NEG_INFINITY);
    for (i, &v) in r.iter().enumerate() {
        if v > bv {
            bv = v;
            best = i;
        }
    }
    let mut k = best as f64 - max_lag as f64;
    if best > 0 && best + 1 < r.len() {
        let (y0, y1, y2) = (r[best - 1] as f64, r[best] as f64, r[best + 1] as f64);
        let den = y0 - 2.0 * y1 + y2;
        if den.abs() > 1e-12 {
            k += 0.5 * (y0 - y2) / den;
        }
    }
    let tau = k / fs;
    let (vx, vy) = ((c.facing + PI / 2.0).cos(), (c.facing + PI / 2.0).sin());
    let s = vx * ux + vy * uy;
    let alpha = (s * SPEED_OF_SOUND_M_S * tau / d.max(1e-12))
        .clamp(-1.0, 1.0)
        .asin();
    (c.facing + alpha).rem_euclid(2.0 * PI)
}

/// SRP-PHAT azimuth over all pairs (radians): the maximum of the steered response over a grid
/// of 1° in azimuth × 10° in elevation (−80°…80°, far field, 3-D mic positions); the azimuth of
/// the best cell (the first, elevation-major, among equals). Searching elevation matters for
/// floor-level footsteps heard by mics ~1 m up: their horizontal delays shrink by
/// cos(elevation).
pub fn srp_phat(gcc: &ClipGcc, l: &Layout) -> f64 {
    let fs = SAMPLE_RATE as f64;
    let pairs = all_pairs(l.mics.len());
    // Two lags beyond the geometric bound: room for the interpolation.
    let max_lags: Vec<usize> = pairs
        .iter()
        .map(|&(a, b)| {
            let d = distance(l.mics[a].position, l.mics[b].position);
            lag_bound(d, fs, SPEED_OF_SOUND_M_S) + 2
        })
        .collect();
    let r: Vec<Vec<f32>> = pairs
        .iter()
        .zip(&max_lags)
        .map(|(&(a, b), &ml)| gcc.xcorr(a, b, ml))
        .collect();
    let cells: Vec<(f64, f64)> = (-8..=8)
        .flat_map(|el_step| {
            let el = (el_step as f64 * 10.0).to_radians();
            (0..360).map(move |g| ((g as f64).to_radians(), el))
        })
        .collect();
    let steering = Steering::new(
        l,
        &pairs,
        max_lags,
        cells.iter().map(|&(az, el)| direction(az, el)),
        fs,
        SPEED_OF_SOUND_M_S,
    );
    let (mut best, mut bv) = (0.0, f64::NEG_INFINITY);
    for (cell, &(az, _)) in cells.iter().enumerate() {
        let p = steering.power(cell, |p, q| r[p][q]);
        if p > bv {
            bv = p;
            best = az;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A broadband source at a known azimuth, delayed per mic as a far-field plane wave.
    fn plane_wave(l: &Layout, theta: f64) -> Vec<Vec<f32>> {
        let n = 8192;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let s: Vec<f32> = (0..n + 200).map(|_| rng.random::<f32>() - 0.5).collect();
        let fs = SAMPLE_RATE as f64;
        l.mics
            .iter()
            .map(|m| {
                let t = -(theta.cos() * m.position[0] + theta.sin() * m.position[1])
                    / SPEED_OF_SOUND_M_S
                    * fs;
                (0..n)
                    .map(|i| {
                        let x = i as f64 + 100.0 - t;
                        let k = x.floor() as usize;
                        let f = (x - k as f64) as f32;
                        s[k] * (1.0 - f) + s[k + 1] * f
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn srp_and_gcc_find_a_plane_wave() {
        let l = Layout::square4(0.1, 1.0);
        let cands = oracle_candidates(&l);
        assert_eq!(cands.len(), 2);
        assert!(wrap_deg(cands[0].facing, 0.0) < 1e-6, "{cands:?}");
        for deg in [20.0f64, 100.0, 200.0, 300.0] {
            let th = deg.to_radians();
            let gcc = ClipGcc::new(&plane_wave(&l, th));
            let srp = srp_phat(&gcc, &l);
            assert!(wrap_deg(srp, th) < 4.0, "{deg}: srp {}", srp.to_degrees());
            let g = gcc_phat(&gcc, &l, oracle_pick(&cands, th));
            assert!(wrap_deg(g, th) < 12.0, "{deg}: gcc {}", g.to_degrees());
        }
    }

    #[test]
    fn three_mics_offer_every_pair_with_both_normals() {
        let mut l = Layout::square4(0.1, 1.0);
        l.mics.truncate(3);
        let c = oracle_candidates(&l);
        assert_eq!(c.len(), 6);
        let front = oracle_pick(&c, 0.0);
        assert!(wrap_deg(constant_front(front), 0.0) < 1e-9, "{front:?}");
    }
}
