//! Physics checks: delay, 1/r law, directivity, reciprocity, absorption, decay, RT60 tools.

use crate::common::*;
use sneak_sim::prelude::*;
use sneak_sim::rt60;
use std::f64::consts::PI;

fn anechoic() -> Room {
    Room::shoebox([6.0, 5.0, 3.0], 1.0)
}

fn opts() -> RirOptions {
    RirOptions {
        length_s: 0.05,
        ..Default::default()
    }
}

/// Σ h: the kernel sums to ≈ 1, so this is the amplitude of a lone arrival.
fn area(x: &[f32]) -> f64 {
    x.iter().map(|&v| v as f64).sum()
}

#[test]
fn delay_is_distance_over_c_times_fs() {
    let set = compute_rir(
        &anechoic(),
        &Source::omni([1.0, 1.0, 1.0]),
        &[Mic::omni([4.0, 3.0, 2.0])],
        &opts(),
    )
    .unwrap();
    let r = (9.0f64 + 4.0 + 1.0).sqrt();
    let rir = &set.rirs[0];
    assert!((rir.direct_delay_samples - r / 343.0 * 44100.0).abs() < 1e-9);
    // Centroid of the (symmetric) kernel = the fractional delay.
    let c: f64 = rir
        .samples
        .iter()
        .enumerate()
        .map(|(i, &v)| i as f64 * v as f64)
        .sum::<f64>()
        / area(&rir.samples);
    assert!(
        (c - rir.direct_delay_samples).abs() < 0.01,
        "{c} vs {}",
        rir.direct_delay_samples
    );
}

#[test]
fn amplitude_follows_one_over_r() {
    let src = Source::omni([1.0, 2.5, 1.5]);
    for d in [0.5, 1.0, 2.0, 4.0] {
        let set = compute_rir(
            &anechoic(),
            &src,
            &[Mic::omni([1.0 + d, 2.5, 1.5])],
            &opts(),
        )
        .unwrap();
        let a = area(&set.rirs[0].samples);
        assert!(
            (a * 4.0 * PI * d - 1.0).abs() < 2e-3,
            "d {d}: {}",
            a * 4.0 * PI * d
        );
        let pra = RirOptions {
            convention: Convention::Pyroomacoustics,
            ..opts()
        };
        let set = compute_rir(&anechoic(), &src, &[Mic::omni([1.0 + d, 2.5, 1.5])], &pra).unwrap();
        assert!((area(&set.rirs[0].samples) * d - 1.0).abs() < 2e-3);
    }
}

#[test]
fn no_reflections_at_absorption_one() {
    let set = compute_rir(
        &anechoic(),
        &Source::omni(SOURCE),
        &omni_mics(),
        &RirOptions {
            length_s: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    for rir in &set.rirs {
        let end = rir.direct_delay_samples.ceil() as usize + 41;
        assert!(rir.samples[end..].iter().all(|&v| v == 0.0));
    }
}

#[test]
fn cardioid_has_a_null_behind_and_unit_gain_in_front() {
    let src = Source::omni([1.0, 2.5, 1.5]);
    let front = Mic::new([3.0, 2.5, 1.5], Directivity::CARDIOID, PI, 0.0); // looks at -x, towards the source
    let back = Mic::new([3.0, 2.5, 1.5], Directivity::CARDIOID, 0.0, 0.0);
    let omni = Mic::omni([3.0, 2.5, 1.5]);
    let set = compute_rir(&anechoic(), &src, &[front, back, omni], &opts()).unwrap();
    let e: Vec<f64> = set.rirs.iter().map(|r| r.energy()).collect();
    assert!((e[0] / e[2] - 1.0).abs() < 1e-9);
    assert!(e[1] / e[2] < 1e-12, "{}", e[1] / e[2]);
    // Figure-8 behind: signed, so the arrival is inverted.
    let f8 = Mic::new([3.0, 2.5, 1.5], Directivity::FIGURE8, 0.0, 0.0);
    let set = compute_rir(&anechoic(), &src, &[f8, omni], &opts()).unwrap();
    assert!((area(&set.rirs[0].samples) + area(&set.rirs[1].samples)).abs() < 1e-6);
}

#[test]
fn elevation_points_the_look_vector_up() {
    let src = Source::omni([3.0, 2.5, 2.5]);
    let up = Mic::new([3.0, 2.5, 1.0], Directivity::CARDIOID, 0.0, PI / 2.0);
    let down = Mic::new([3.0, 2.5, 1.0], Directivity::CARDIOID, 0.0, -PI / 2.0);
    let set = compute_rir(&anechoic(), &src, &[up, down], &opts()).unwrap();
    assert!(set.rirs[1].energy() < 1e-12 * set.rirs[0].energy());
}

#[test]
fn omni_reciprocity() {
    let room = room();
    let a = [1.5, 4.0, 1.2];
    let b = [3.1, 2.6, 1.0];
    let o = RirOptions {
        length_s: 0.3,
        ..Default::default()
    };
    let ab = compute_rir(&room, &Source::omni(a), &[Mic::omni(b)], &o).unwrap();
    let ba = compute_rir(&room, &Source::omni(b), &[Mic::omni(a)], &o).unwrap();
    let e = rel_l2(
        &ab.rirs[0].samples,
        &ba.rirs[0]
            .samples
            .iter()
            .map(|&v| v as f64)
            .collect::<Vec<_>>(),
    );
    assert!(e < 1e-5, "{e}");
}

#[test]
fn source_directivity_mirrors_like_a_mic() {
    // A cardioid source facing away from an omni mic is silent on the direct path, and equal
    // to the reciprocal setup (cardioid mic, omni source) on every path.
    let room = room();
    let (a, b) = ([1.5, 4.0, 1.2], [3.1, 2.6, 1.0]);
    let look = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let o = RirOptions {
        length_s: 0.2,
        ..Default::default()
    };
    let src = Source {
        position_m: b,
        directivity: Some((Directivity::CARDIOID, look)),
    };
    let x = compute_rir(&room, &src, &[Mic::omni(a)], &o).unwrap();
    let az = look[1].atan2(look[0]);
    let el = (look[2] / (look[0].powi(2) + look[1].powi(2) + look[2].powi(2)).sqrt()).asin();
    let y = compute_rir(
        &room,
        &Source::omni(a),
        &[Mic::new(b, Directivity::CARDIOID, az, el)],
        &o,
    )
    .unwrap();
    let e = rel_l2(
        &x.rirs[0].samples,
        &y.rirs[0]
            .samples
            .iter()
            .map(|&v| v as f64)
            .collect::<Vec<_>>(),
    );
    assert!(e < 1e-5, "{e}");
}

#[test]
fn reference_decay_numbers_are_reproduced_by_our_measure() {
    // Our Schroeder + least-squares fits on the reference arrays agree with the values the
    // reference author published (analysis.json): T20 0.664/0.583/0.659/0.657 s.
    let refs = npy("rg_omni_full_raw.npy");
    let t20 = [0.664, 0.583, 0.659, 0.657];
    for (x, t) in refs.iter().zip(t20) {
        let x: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        let d = rt60::measure(&x, 44100.0);
        assert!((d.t20_s - t).abs() < 0.005, "{} vs {t}", d.t20_s);
    }
}

#[test]
fn full_length_t20_matches_the_references_not_sabine() {
    // A full-length shoebox ISM decays more slowly than Sabine predicts: the references give
    // T20 = 0.58–0.66 s for a Sabine 0.5 s room (directions near the long axis meet fewer
    // walls per metre). So the tolerance is the references' own spread, not Sabine ± x.
    let set = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &omni_mics(),
        &RirOptions::default(),
    )
    .unwrap();
    let t20 = [0.664, 0.583, 0.659, 0.657];
    for (rir, t) in set.rirs.iter().zip(t20) {
        let d = rt60::measure(&rir.samples, 44100.0);
        println!(
            "T20 {:.3} (reference {t}), T30 {:.3}, EDT {:.3}",
            d.t20_s, d.t30_s, d.edt_s
        );
        assert!((d.t20_s - t).abs() < 0.01, "{} vs {t}", d.t20_s);
        assert!(d.t20_s > 0.55 && d.t20_s < 0.70);
    }
}

#[test]
fn sabine_and_eyring_both_directions() {
    let r = room();
    assert!((rt60::sabine(&r, 343.0).0[3] - 0.5).abs() < 1e-9);
    assert!((rt60::eyring(&r, 343.0).0[3] - 0.43995366201133473).abs() < 1e-9);
    let a = rt60::absorption_for_rt60_sabine([6.0, 5.0, 3.0], 0.5, 343.0).unwrap();
    assert!((a - ALPHA).abs() < 1e-12);
    let a = rt60::absorption_for_rt60_eyring([6.0, 5.0, 3.0], 0.7, 343.0).unwrap();
    let t = rt60::eyring(&Room::shoebox([6.0, 5.0, 3.0], a), 343.0).0[0];
    assert!((t - 0.7).abs() < 1e-9);
    assert!(matches!(
        rt60::absorption_for_rt60_sabine([60.0, 50.0, 30.0], 0.05, 343.0),
        Err(SimError::InvalidField { .. })
    ));
}

#[test]
fn allen_berkley_removes_dc() {
    let o = RirOptions {
        high_pass: HighPass::AllenBerkley,
        ..Default::default()
    };
    let set = compute_rir(&room(), &Source::omni(SOURCE), &omni_mics(), &o).unwrap();
    let raw = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &omni_mics(),
        &RirOptions::default(),
    )
    .unwrap();
    let mean = |x: &[f32]| x.iter().map(|&v| v as f64).sum::<f64>() / x.len() as f64;
    assert!(mean(&raw.rirs[0].samples) > 1e-5);
    assert!(mean(&set.rirs[0].samples).abs() < 1e-6);
}

#[test]
fn flat_bands_render_equals_broadband_render() {
    let o = RirOptions {
        length_s: 0.2,
        ..Default::default()
    };
    let a = compute_rir(&room(), &Source::omni(SOURCE), &cardioid_mics(), &o).unwrap();
    let b = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &RirOptions {
            frequency_dependent: true,
            ..o
        },
    )
    .unwrap();
    for (x, y) in a.rirs.iter().zip(&b.rirs) {
        let e = rel_l2(
            &y.samples,
            &x.samples.iter().map(|&v| v as f64).collect::<Vec<_>>(),
        );
        assert!(e < 1e-5, "{e}");
    }
}

/// Energy of `x` in the octave band around `f` Hz (DFT bins).
fn band_energy(x: &[f32], f: f64, fs: f64) -> f64 {
    let mut spec = vec![realfft::num_complex::Complex::<f32>::default(); x.len() / 2 + 1];
    let mut t = x.to_vec();
    let plan = realfft::RealFftPlanner::<f32>::new().plan_fft_forward(x.len());
    plan.process(&mut t, &mut spec).unwrap();
    let df = fs / x.len() as f64;
    spec.iter()
        .enumerate()
        .filter(|(k, _)| {
            let fk = *k as f64 * df;
            fk > f / 2f64.sqrt() && fk < f * 2f64.sqrt()
        })
        .map(|(_, c)| c.norm_sqr() as f64)
        .sum()
}

#[test]
fn per_band_absorption_shapes_the_spectrum() {
    // Hard walls at 125 Hz, soft at 8 kHz: the late reverb keeps its lows and loses its highs.
    let mut soft_high = room();
    soft_high.walls = [Absorption::Bands(Bands([0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9])); 6];
    let o = RirOptions {
        length_s: 0.3,
        ..Default::default()
    };
    let flat = compute_rir(
        &Room::shoebox([6.0, 5.0, 3.0], 0.3),
        &Source::omni(SOURCE),
        &omni_mics(),
        &o,
    )
    .unwrap();
    let fd = compute_rir(&soft_high, &Source::omni(SOURCE), &omni_mics(), &o).unwrap();
    let late = |x: &[f32]| x[4410..].to_vec();
    let (l0, h0) = (
        band_energy(&late(&flat.rirs[0].samples), 250.0, 44100.0),
        band_energy(&late(&flat.rirs[0].samples), 8000.0, 44100.0),
    );
    let (l1, h1) = (
        band_energy(&late(&fd.rirs[0].samples), 250.0, 44100.0),
        band_energy(&late(&fd.rirs[0].samples), 8000.0, 44100.0),
    );
    println!("low {l0:.3e} -> {l1:.3e}, high {h0:.3e} -> {h1:.3e}");
    assert!(l1 > l0 && h1 < 0.05 * h0);
}

#[test]
fn air_absorption_damps_highs_of_the_tail() {
    let o = RirOptions {
        length_s: 0.5,
        ..Default::default()
    };
    let a = compute_rir(&room(), &Source::omni(SOURCE), &omni_mics(), &o).unwrap();
    let b = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &omni_mics(),
        &RirOptions {
            air_absorption: true,
            ..o
        },
    )
    .unwrap();
    let late = |x: &[f32]| x[11025..].to_vec();
    let ratio_hi = band_energy(&late(&b.rirs[0].samples), 8000.0, 44100.0)
        / band_energy(&late(&a.rirs[0].samples), 8000.0, 44100.0);
    let ratio_lo = band_energy(&late(&b.rirs[0].samples), 250.0, 44100.0)
        / band_energy(&late(&a.rirs[0].samples), 250.0, 44100.0);
    // At 8 kHz m = 0.0203 /m: after 86–171 m of path, energy × e^(−1.7…−3.5).
    println!("air: high {ratio_hi:.3}, low {ratio_lo:.3}");
    assert!(ratio_hi < 0.2 && ratio_lo > 0.9);
}

#[test]
fn random_ism_is_seeded_and_keeps_the_direct_path() {
    let o = |seed| RirOptions {
        length_s: 0.2,
        random_ism: Some(RandomIsm {
            max_displacement_m: 0.08,
            seed,
        }),
        ..Default::default()
    };
    let run = |seed| compute_rir(&room(), &Source::omni(SOURCE), &omni_mics(), &o(seed)).unwrap();
    let (a, b, c) = (run(1), run(1), run(2));
    assert!(a == b);
    assert!(a.rirs[0].samples != c.rirs[0].samples);
    let plain = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &omni_mics(),
        &RirOptions {
            length_s: 0.2,
            ..Default::default()
        },
    )
    .unwrap();
    let d = a.rirs[0].direct_delay_samples as usize;
    // The first reflection (floor) arrives ~119 samples after the direct path.
    assert!(a.rirs[0].samples[..d + 20] == plain.rirs[0].samples[..d + 20]);
}

#[test]
fn hybrid_tail_matches_full_ism_energy_and_decay() {
    let full = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &RirOptions::default(),
    )
    .unwrap();
    for t in [0.05, 0.1] {
        let o = RirOptions {
            hybrid: Some(Hybrid {
                transition_s: t,
                seed: 7,
            }),
            ..Default::default()
        };
        let hy = compute_rir(&room(), &Source::omni(SOURCE), &cardioid_mics(), &o).unwrap();
        for (a, b) in full.rirs.iter().zip(&hy.rirs) {
            let k = (t * 44100.0) as usize - 50;
            // Same images before the transition (summation order may differ: fewer slabs).
            let pre = rel_l2(
                &b.samples[..k],
                &a.samples[..k].iter().map(|&v| v as f64).collect::<Vec<_>>(),
            );
            assert!(pre < 1e-5, "{pre}");
            let er = b.energy() / a.energy();
            let (da, db) = (
                rt60::measure(&a.samples, 44100.0),
                rt60::measure(&b.samples, 44100.0),
            );
            println!(
                "transition {t}: energy ratio {er:.3}, T20 {:.3} vs {:.3}, T30 {:.3} vs {:.3}",
                db.t20_s, da.t20_s, db.t30_s, da.t30_s
            );
            assert!((er - 1.0).abs() < 0.15, "{er}");
            // The ISM's own per-mic T20 spread is 0.58–0.66 s; the tail follows the expectation.
            assert!((db.t20_s - da.t20_s).abs() < 0.08);
        }
    }
}

#[test]
fn per_band_hybrid_tail_matches_the_full_ism_in_every_octave() {
    // Hard lows, soft highs, air absorption: the tail's bank noise and envelopes must give
    // each octave the exact ISM's late energy, not only the broadband total.
    let mut r = room();
    r.walls = [Absorption::Bands(Bands([0.05, 0.08, 0.12, 0.2, 0.3, 0.4, 0.5])); 6];
    let o = RirOptions {
        length_s: 0.5,
        air_absorption: true,
        high_pass: HighPass::AllenBerkley,
        ..Default::default()
    };
    let full = compute_rir(&r, &Source::omni(SOURCE), &cardioid_mics(), &o).unwrap();
    let hy = compute_rir(
        &r,
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &RirOptions {
            hybrid: Some(Hybrid {
                transition_s: 0.05,
                seed: 3,
            }),
            ..o
        },
    )
    .unwrap();
    // Before the transition the images are the same, and so is the crossover's output.
    for (a, b) in full.rirs.iter().zip(&hy.rirs) {
        // (10 ms short of it: the zero-phase band filters ring ahead of later images.)
        let k = 2205 - 441;
        let pre = rel_l2(
            &b.samples[..k],
            &a.samples[..k].iter().map(|&v| v as f64).collect::<Vec<_>>(),
        );
        println!("early part rel. L2 {pre:.2e}");
        assert!(pre < 1e-3, "{pre}");
    }
    // Late part only (after the transition), pooled over the mics.
    let late = |x: &[f32]| x[2646..22050].to_vec();
    for f in [250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0] {
        let (mut ea, mut eb) = (0.0, 0.0);
        for (a, b) in full.rirs.iter().zip(&hy.rirs) {
            ea += band_energy(&late(&a.samples), f, 44100.0);
            eb += band_energy(&late(&b.samples), f, 44100.0);
        }
        let db = 10.0 * (eb / ea).log10();
        println!("{f} Hz: hybrid/full late energy {db:+.2} dB");
        // Measured: +3.3, +2.5, +2.2, +2.4, −0.8, −0.8 dB (the same as the per-RIR filtered
        // noise this bank replaced, +3.3 … −0.5 dB): the model's per-band calibration, not
        // the bank, sets this error.
        assert!(db.abs() < 4.0, "{f} Hz: {db:+.2} dB");
    }
    // Different seeds give different tails (offsets into the bank), same seed the same.
    let again = |seed| {
        compute_rir(
            &r,
            &Source::omni(SOURCE),
            &cardioid_mics(),
            &RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.05,
                    seed,
                }),
                ..o
            },
        )
        .unwrap()
    };
    assert!(again(3).rirs[0].samples == hy.rirs[0].samples);
    assert!(again(4).rirs[0].samples[3000..] != hy.rirs[0].samples[3000..]);
}
