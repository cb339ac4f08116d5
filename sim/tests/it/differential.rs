//! Differential tests against rir-generator 0.3.0 and pyroomacoustics 0.10.1 reference RIRs
//! (`tests/fixtures/rirs`). Criteria, per mic: normalised cross-correlation ≥ 0.998,
//! least-squares amplitude ratio within 1 %, direct-path peak at the same sample.

use crate::common::*;
use sneak_sim::prelude::*;

struct Case {
    file: &'static str,
    mics: Vec<Mic>,
    opts: RirOptions,
    /// Tighter bound on 1 − NCC expected when the kernel matches the reference's.
    min_ncc: f64,
}

fn check(case: Case) {
    let reference = npy(case.file);
    let set = compute_rir(&room(), &Source::omni(SOURCE), &case.mics, &case.opts).unwrap();
    for (m, (ours, theirs)) in set.rirs.iter().zip(&reference).enumerate() {
        let n = theirs.len().min(ours.samples.len());
        let c = ncc(&ours.samples[..n], &theirs[..n]);
        let k = ls_ratio(&ours.samples[..n], &theirs[..n]);
        // Direct-path peak: the largest |h| within ±20 samples of r/c·fs (+ delay).
        let lo = ours.direct_delay_samples as usize - 20;
        let (p0, p1) = (
            lo + peak(&ours.samples[lo..], 41),
            lo + peak(&theirs[lo..], 41),
        );
        let e = rel_l2(&ours.samples[..n], &theirs[..n]);
        println!(
            "{} mic {m}: ncc {c:.7} ratio {k:.6} rel_l2 {e:.2e} peak {p0}/{p1}",
            case.file
        );
        assert!(c >= case.min_ncc, "{} mic {m}: ncc {c}", case.file);
        assert!((k - 1.0).abs() < 0.01, "{} mic {m}: ratio {k}", case.file);
        assert_eq!(p0, p1, "{} mic {m}: peak", case.file);
    }
}

fn rg(taps: usize) -> RirOptions {
    RirOptions {
        fd_taps: taps,
        ..RirOptions::rir_generator(44100.0)
    }
}

#[test]
fn rir_generator_omni_full_exact_kernel() {
    check(Case {
        file: "rg_omni_full_raw.npy",
        mics: omni_mics(),
        opts: rg(352),
        min_ncc: 0.99999,
    });
}

#[test]
fn rir_generator_cardioid_full_exact_kernel() {
    check(Case {
        file: "rg_card_full_raw.npy",
        mics: cardioid_mics(),
        opts: rg(352),
        min_ncc: 0.99999,
    });
}

#[test]
fn rir_generator_omni_order10() {
    check(Case {
        file: "rg_omni_o10_raw.npy",
        mics: omni_mics(),
        opts: RirOptions {
            max_order: Some(10),
            ..rg(352)
        },
        min_ncc: 0.99999,
    });
}

#[test]
fn rir_generator_with_default_81_taps() {
    check(Case {
        file: "rg_omni_full_raw.npy",
        mics: omni_mics(),
        opts: rg(81),
        min_ncc: 0.998,
    });
    check(Case {
        file: "rg_card_full_raw.npy",
        mics: cardioid_mics(),
        opts: rg(81),
        min_ncc: 0.998,
    });
}

#[test]
fn rir_generator_allen_berkley_hpf() {
    let hp = RirOptions {
        high_pass: HighPass::AllenBerkley,
        ..rg(352)
    };
    check(Case {
        file: "rg_omni_full_hpf.npy",
        mics: omni_mics(),
        opts: hp,
        min_ncc: 0.99999,
    });
    check(Case {
        file: "rg_card_full_hpf.npy",
        mics: cardioid_mics(),
        opts: hp,
        min_ncc: 0.99999,
    });
}

#[test]
fn pyroomacoustics_omni_order10() {
    let opts = RirOptions {
        max_order: Some(10),
        length_s: 8005.0 / 44100.0,
        ..RirOptions::pyroomacoustics(44100.0)
    };
    check(Case {
        file: "pra_omni_o10_raw.npy",
        mics: omni_mics(),
        opts,
        min_ncc: 0.9995,
    });
}

#[test]
fn pyroomacoustics_cardioid_matches_rir_generator_cardioid_shifted() {
    // No pyroomacoustics cardioid file is stored; its convention differs from
    // rir-generator's only by 4π and 40 samples, so check exactly that relation.
    let pra = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &RirOptions::pyroomacoustics(44100.0),
    )
    .unwrap();
    let rg = compute_rir(&room(), &Source::omni(SOURCE), &cardioid_mics(), &rg(81)).unwrap();
    for (a, b) in pra.rirs.iter().zip(&rg.rirs) {
        let shifted: Vec<f64> = b
            .samples
            .iter()
            .map(|&v| v as f64 * 4.0 * std::f64::consts::PI)
            .collect();
        let n = shifted.len() - 40;
        let c = ncc(&a.samples[40..40 + n], &shifted[..n]);
        assert!(c > 0.9999, "{c}");
        assert_eq!(a.direct_delay_samples, b.direct_delay_samples + 40.0);
    }
}

/// Earliest arrival (samples) of any image of order > `order` at `mic` (brute force).
fn first_arrival_above_order(order: i64, mic: [f64; 3]) -> f64 {
    let (l, s) = ([6.0, 5.0, 3.0], SOURCE);
    let mut best = f64::INFINITY;
    let axis = |a: usize| -> Vec<(f64, i64)> {
        (-30i64..=30)
            .flat_map(|m| (0..2i64).map(move |q| (m, q)))
            .map(|(m, q)| {
                (
                    (1 - 2 * q) as f64 * s[a] + 2.0 * m as f64 * l[a] - mic[a],
                    (2 * m - q).abs(),
                )
            })
            .collect()
    };
    let (xs, ys, zs) = (axis(0), axis(1), axis(2));
    for &(dx, ox) in &xs {
        for &(dy, oy) in &ys {
            for &(dz, oz) in &zs {
                if ox + oy + oz > order {
                    best = best.min((dx * dx + dy * dy + dz * dz).sqrt());
                }
            }
        }
    }
    best / 343.0 * 44100.0
}

#[test]
fn cardioid_order_limited_matches_rir_generator_before_the_first_higher_order_arrival() {
    // No order-limited cardioid file is stored, but before the first order-11 arrival (minus
    // the kernel's half width) an order-10 RIR must equal the full one.
    let reference = npy("rg_card_full_raw.npy");
    let opts = RirOptions {
        max_order: Some(10),
        ..rg(352)
    };
    let set = compute_rir(&room(), &Source::omni(SOURCE), &cardioid_mics(), &opts).unwrap();
    for (m, (ours, theirs)) in set.rirs.iter().zip(&reference).enumerate() {
        let end = (first_arrival_above_order(10, MICS[m]) - 177.0) as usize;
        let c = ncc(&ours.samples[..end], &theirs[..end]);
        let k = ls_ratio(&ours.samples[..end], &theirs[..end]);
        println!("cardioid order 10, mic {m}, first {end} samples: ncc {c:.7} ratio {k:.6}");
        assert!(
            end > 2500 && c > 0.99999 && (k - 1.0).abs() < 1e-3,
            "{end} {c} {k}"
        );
    }
}
