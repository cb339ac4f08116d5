//! The paper's Table I baselines on the same splits: uniform random, constant front and
//! GCC-PHAT with the oracle mic pair, plus SRP-PHAT over all mics (ours).
//!
//! * **Oracle mic pair** (paper §V): of the candidate pairs, the one "facing the person" — the
//!   candidate whose facing direction (the horizontal normal of the pair axis, pointing away
//!   from the array centre) is nearest the true azimuth. Candidates: with ≥ 4 mics, the front
//!   pair (the two mics with the largest x) and the back pair (the two smallest x), as in the
//!   paper; with 2 or 3 mics, every pair, both normals.
//! * **Constant front**: the chosen pair's facing direction.
//! * **GCC-PHAT** (Knapp & Carter 1976): the peak of the PHAT-weighted cross-correlation of the
//!   pair (whole 1-s clip, lags within ±d/c, parabolic refinement) gives τ = t_a − t_b; with u
//!   the unit vector a→b, n the facing normal and v = n turned 90° counter-clockwise,
//!   θ = ∠n + asin(clamp((v·u)·c·τ/d)), so θ stays within ±90° of ∠n.
//! * **SRP-PHAT** (DiBiase 2000): the azimuth that maximises the sum over all mic pairs of the
//!   PHAT cross-correlations at the far-field lags (linear interpolation), searched over 1° of
//!   azimuth × 10° of elevation.
//!
//! Mic positions come from the dataset's layout file (see `layout.rs`); the speed of sound is
//! 343 m/s. Baselines output no near/far, and only `uniform` outputs (random) presence.

use crate::audio::SAMPLE_RATE;
use crate::config::DataConfig;
use crate::data::{self, Clip};
use crate::error::{Error, Result};
use crate::eval::{EvalReport, Prediction};
use crate::fixture::SPEED_OF_SOUND;
use crate::layout::Layout;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex;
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

/// The candidate facing the true azimuth.
pub fn oracle_pick(c: &[PairCandidate], theta: f64) -> PairCandidate {
    *c.iter()
        .min_by(|x, y| {
            crate::loss::wrap_deg(x.facing, theta)
                .total_cmp(&crate::loss::wrap_deg(y.facing, theta))
        })
        .unwrap_or(&PairCandidate {
            a: 0,
            b: 0,
            facing: 0.0,
        })
}

/// PHAT-weighted cross-correlations of a clip, computed once per clip.
pub struct Phat {
    spectra: Vec<Vec<Complex<f32>>>,
    n: usize,
}

impl Phat {
    /// FFTs (size: next power of two ≥ 2 × length) of every channel.
    pub fn new(channels: &[Vec<f32>]) -> Phat {
        let len = channels.first().map_or(1, Vec::len);
        let n = (2 * len).next_power_of_two();
        let mut planner = RealFftPlanner::<f32>::new();
        let fft = planner.plan_fft_forward(n);
        let spectra = channels
            .iter()
            .map(|c| {
                let mut inp = vec![0.0; n];
                inp[..c.len()].copy_from_slice(c);
                let mut out = fft.make_output_vec();
                let _ = fft.process(&mut inp, &mut out);
                out
            })
            .collect();
        Phat { spectra, n }
    }

    /// r[k] = Σ x_a[t + k]·x_b[t], PHAT-weighted, for k in −max_lag..=max_lag (index k + max_lag).
    pub fn xcorr(&self, a: usize, b: usize, max_lag: usize) -> Vec<f32> {
        let mut planner = RealFftPlanner::<f32>::new();
        let ifft = planner.plan_fft_inverse(self.n);
        let mut r: Vec<Complex<f32>> = self.spectra[a]
            .iter()
            .zip(&self.spectra[b])
            .map(|(x, y)| {
                let c = x * y.conj();
                let m = c.norm();
                if m > 1e-12 {
                    c / m
                } else {
                    Complex::new(0.0, 0.0)
                }
            })
            .collect();
        r[0].im = 0.0;
        if let Some(l) = r.last_mut() {
            l.im = 0.0;
        }
        let mut out = ifft.make_output_vec();
        let _ = ifft.process(&mut r, &mut out);
        (0..=2 * max_lag)
            .map(|i| out[(i + self.n - max_lag) % self.n])
            .collect()
    }
}

fn pair_geom(l: &Layout, a: usize, b: usize) -> ((f64, f64), f64) {
    let (ax, ay) = xy(l, a);
    let (bx, by) = xy(l, b);
    let d = ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
    (((bx - ax) / d.max(1e-12), (by - ay) / d.max(1e-12)), d)
}

/// GCC-PHAT azimuth for one pair candidate.
pub fn gcc_phat(phat: &Phat, l: &Layout, c: PairCandidate) -> f64 {
    let fs = SAMPLE_RATE as f64;
    let ((ux, uy), d) = pair_geom(l, c.a, c.b);
    let max_lag = (d / SPEED_OF_SOUND * fs).ceil() as usize + 1;
    let r = phat.xcorr(c.a, c.b, max_lag);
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
    let alpha = (s * SPEED_OF_SOUND * tau / d.max(1e-12))
        .clamp(-1.0, 1.0)
        .asin();
    (c.facing + alpha).rem_euclid(2.0 * PI)
}

/// SRP-PHAT azimuth over all pairs: the maximum of the steered response over a grid of 1° in
/// azimuth × 10° in elevation (−80°…80°, far field, 3-D mic positions); the azimuth of the best
/// cell. Searching elevation matters for floor-level footsteps heard by mics ~1 m up: their
/// horizontal delays shrink by cos(elevation).
pub fn srp_phat(phat: &Phat, l: &Layout) -> f64 {
    let fs = SAMPLE_RATE as f64;
    let m = l.mics.len();
    let mut pairs = Vec::new();
    for a in 0..m {
        for b in a + 1..m {
            let (pa, pb) = (l.mics[a].position, l.mics[b].position);
            let dv = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
            let d = (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]).sqrt();
            let max_lag = (d / SPEED_OF_SOUND * fs).ceil() as usize + 2;
            pairs.push((dv, max_lag, phat.xcorr(a, b, max_lag)));
        }
    }
    let (mut best, mut bv) = (0.0, f64::NEG_INFINITY);
    for el_step in -8..=8 {
        let el = (el_step as f64 * 10.0).to_radians();
        for g in 0..360 {
            let th = (g as f64).to_radians();
            let e = [el.cos() * th.cos(), el.cos() * th.sin(), el.sin()];
            let mut p = 0.0;
            for (dv, ml, r) in &pairs {
                // τ_ab = t_a − t_b = e·(p_b − p_a)/c.
                let k =
                    (e[0] * dv[0] + e[1] * dv[1] + e[2] * dv[2]) / SPEED_OF_SOUND * fs + *ml as f64;
                let i = k.floor().clamp(0.0, (r.len() - 2) as f64) as usize;
                let f = (k - i as f64).clamp(0.0, 1.0);
                p += r[i] as f64 * (1.0 - f) + r[i + 1] as f64 * f;
            }
            if p > bv {
                bv = p;
                best = th;
            }
        }
    }
    best
}

/// Runs all four baselines on the test split of `cfg` (its `test_rooms`). `layout` overrides the
/// dataset's layout file. Returns one report per baseline, in Table I order.
pub fn run(cfg: &DataConfig, seed: u64) -> Result<Vec<EvalReport>> {
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold)?;
    let (_, test) = data::split(rows, cfg)?;
    if test.clips.is_empty() {
        return Err(Error::invalid(
            "test_room",
            cfg.test_rooms.join(","),
            "the test split is empty",
        ));
    }
    let (layout, lpath) = Layout::find(&cfg.data_dir, cfg.layout.as_deref())?.ok_or_else(|| {
        Error::Empty(format!(
            "no mic layout: pass --layout FILE or add {}/meta/layout.json (format: docs/train.md)",
            cfg.data_dir.display()
        ))
    })?;
    let mics = data::dataset_mics(&cfg.data_dir, &test.clips)?;
    if layout.mics.len() != mics {
        return Err(Error::Config {
            path: lpath,
            msg: format!("{} mics, the WAVs have {mics} channels", layout.mics.len()),
        });
    }
    run_on(cfg, &test.clips, &layout, seed)
}

/// Runs the baselines on given clips with a given layout.
pub fn run_on(
    cfg: &DataConfig,
    clips: &[Clip],
    layout: &Layout,
    seed: u64,
) -> Result<Vec<EvalReport>> {
    let cands = oracle_candidates(layout);
    let store = data::ClipStore::open(&cfg.data_dir)?;
    let per: Vec<[Prediction; 4]> = clips
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            let a = store.read(&c.path)?;
            let phat = Phat::new(&a.channels);
            let mut rng = sneak_seed::rng(seed, crate::seeds::CHANCE, &[i as u64]);
            let coin = |r: &mut ChaCha8Rng| if r.random::<bool>() { 1.0 } else { -1.0 };
            let uni = Prediction {
                theta: rng.random::<f64>() * 2.0 * PI,
                far_logit: Some(coin(&mut rng)),
                presence_logit: Some(coin(&mut rng)),
            };
            let pick = oracle_pick(&cands, c.theta as f64);
            let none = |theta: f64| Prediction {
                theta,
                far_logit: None,
                presence_logit: None,
            };
            Ok([
                uni,
                none(pick.facing.rem_euclid(2.0 * PI)),
                none(gcc_phat(&phat, layout, pick)),
                none(srp_phat(&phat, layout)),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    let names = [
        "Uniform 360°",
        "Constant front (oracle pair)",
        "GCC-PHAT (oracle pair)",
        "SRP-PHAT (all mics)",
    ];
    Ok((0..4)
        .map(|k| {
            let preds: Vec<Prediction> = per.iter().map(|p| p[k]).collect();
            EvalReport::from_predictions(names[k], &cfg.test_rooms, clips, &preds)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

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
                    / SPEED_OF_SOUND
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
        assert!(
            crate::loss::wrap_deg(cands[0].facing, 0.0) < 1e-6,
            "{cands:?}"
        );
        for deg in [20.0f64, 100.0, 200.0, 300.0] {
            let th = deg.to_radians();
            let phat = Phat::new(&plane_wave(&l, th));
            let srp = srp_phat(&phat, &l);
            assert!(
                crate::loss::wrap_deg(srp, th) < 4.0,
                "{deg}: srp {}",
                srp.to_degrees()
            );
            let g = gcc_phat(&phat, &l, oracle_pick(&cands, th));
            assert!(
                crate::loss::wrap_deg(g, th) < 12.0,
                "{deg}: gcc {}",
                g.to_degrees()
            );
        }
    }
}
