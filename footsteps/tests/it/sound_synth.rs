//! Statistical tests of the footstep synthesiser, measured on the waveforms.
//!
//! Every figure is a mean over many steps, each drawn from its own `step_rng(seed, walker,
//! step)`, so the tests are statistical but deterministic. Run with `--nocapture` to see the
//! measured figures quoted in `docs/footsteps-sound.md`.

use sneak_footsteps::Style;
use sneak_footsteps::sound::{
    Floor, FootstepSource, FootstepSynth, Shoe, SynthConfig, band_energy, clothing_rustle,
    pa_to_db_spl, rustle_rng, step_rng,
};

const FS_HZ: f64 = 44_100.0;
const STEPS: u64 = 60;

fn synth() -> FootstepSynth {
    FootstepSynth::new(SynthConfig::default(), FS_HZ).unwrap()
}

/// Mean band energy (Pa²·s) over `STEPS` seeded steps, walker id `walker`.
fn mean_band(
    s: &FootstepSynth,
    style: Style,
    floor: Floor,
    shoe: Shoe,
    lo_hz: f64,
    hi_hz: f64,
    walker: u64,
) -> f64 {
    (0..STEPS)
        .map(|i| {
            band_energy(
                &s.synthesize(style, floor, shoe, &mut step_rng(11, walker, i)),
                FS_HZ,
                lo_hz,
                hi_hz,
            )
        })
        .sum::<f64>()
        / STEPS as f64
}

fn db(ratio: f64) -> f64 {
    10.0 * ratio.log10()
}

const LF: (f64, f64) = (0.0, 500.0);
const HF: (f64, f64) = (2000.0, f64::INFINITY);

#[test]
fn durations_are_between_0_1_and_0_4_s() {
    let s = synth();
    for style in Style::ALL {
        for floor in Floor::ALL {
            for shoe in Shoe::ALL {
                let (mut lo, mut hi) = (f64::INFINITY, 0f64);
                for i in 0..100 {
                    let x = s.synthesize(style, floor, shoe, &mut step_rng(5, 0, i));
                    let d = x.len() as f64 / FS_HZ;
                    lo = lo.min(d);
                    hi = hi.max(d);
                    assert!(x.iter().all(|v| v.is_finite()));
                    assert_eq!(*x.last().unwrap(), 0.0, "ends in a fade to zero");
                }
                assert!(
                    lo >= 0.1 && hi <= 0.4,
                    "{style} {floor} {shoe}: {lo:.3}..{hi:.3} s"
                );
            }
        }
    }
}

#[test]
fn loud_has_much_more_low_frequency_energy_than_sneaky_while_hf_differs_much_less() {
    let s = synth();
    let (mut lf_l, mut lf_s, mut hf_l, mut hf_s) = (0.0, 0.0, 0.0, 0.0);
    let mut worst_gap = f64::INFINITY;
    for (w, (floor, shoe)) in Floor::ALL
        .iter()
        .flat_map(|f| Shoe::ALL.iter().map(move |h| (*f, *h)))
        .enumerate()
    {
        let w = w as u64;
        let a = mean_band(&s, Style::Loud, floor, shoe, LF.0, LF.1, w);
        let b = mean_band(&s, Style::Sneaky, floor, shoe, LF.0, LF.1, w);
        let c = mean_band(&s, Style::Loud, floor, shoe, HF.0, HF.1, w);
        let d = mean_band(&s, Style::Sneaky, floor, shoe, HF.0, HF.1, w);
        let (lf_db, hf_db) = (db(a / b), db(c / d));
        println!("{floor:>9} {shoe:>9}: loud/sneaky LF {lf_db:6.1} dB, HF {hf_db:5.1} dB");
        // Per pair: the impact band separates the styles by at least 12 dB, and always by at
        // least 8 dB more than the friction band does.
        assert!(lf_db >= 12.0, "{floor} {shoe}: LF ratio {lf_db:.1} dB");
        assert!(hf_db <= 10.0, "{floor} {shoe}: HF ratio {hf_db:.1} dB");
        worst_gap = worst_gap.min(lf_db - hf_db);
        lf_l += a;
        lf_s += b;
        hf_l += c;
        hf_s += d;
    }
    let (lf_db, hf_db) = (db(lf_l / lf_s), db(hf_l / hf_s));
    println!(
        "pooled: loud/sneaky LF {lf_db:.1} dB, HF {hf_db:.1} dB; worst per-pair LF−HF {worst_gap:.1} dB"
    );
    assert!(lf_db >= 18.0, "pooled LF ratio {lf_db:.1} dB");
    assert!(hf_db <= 6.0, "pooled HF ratio {hf_db:.1} dB");
    assert!(worst_gap >= 8.0, "worst LF−HF gap {worst_gap:.1} dB");
}

#[test]
fn overall_energy_orders_loud_normal_sneaky_and_still_is_like_sneaky() {
    let s = synth();
    let e = |style| -> f64 {
        Floor::ALL
            .iter()
            .flat_map(|f| Shoe::ALL.iter().map(move |h| (*f, *h)))
            .map(|(f, h)| mean_band(&s, style, f, h, 0.0, f64::INFINITY, 100))
            .sum()
    };
    let (still, sneaky, normal, loud) = (
        e(Style::Still),
        e(Style::Sneaky),
        e(Style::Normal),
        e(Style::Loud),
    );
    println!(
        "total energy re sneaky: still {:.1} dB, normal {:.1} dB, loud {:.1} dB",
        db(still / sneaky),
        db(normal / sneaky),
        db(loud / sneaky)
    );
    assert!(loud > 2.0 * normal, "loud must exceed normal by > 3 dB");
    assert!(normal > 4.0 * sneaky, "normal must exceed sneaky by > 6 dB");
    assert!(
        db(still / sneaky).abs() < 4.0,
        "still within 4 dB of sneaky"
    );
}

#[test]
fn carpet_has_much_less_high_frequency_energy_than_concrete() {
    let s = synth();
    let mut worst = f64::NEG_INFINITY;
    for style in Style::ALL {
        for shoe in Shoe::ALL {
            let c = mean_band(&s, style, Floor::Carpet, shoe, HF.0, HF.1, 200);
            let k = mean_band(&s, style, Floor::Concrete, shoe, HF.0, HF.1, 200);
            let r = db(c / k);
            println!("{style:>7} {shoe:>9}: carpet/concrete HF {r:6.1} dB");
            worst = worst.max(r);
        }
    }
    println!("worst carpet/concrete HF ratio {worst:.1} dB");
    assert!(
        worst <= -15.0,
        "carpet HF only {worst:.1} dB below concrete"
    );
}

#[test]
fn same_seed_gives_the_same_bytes_and_steps_do_not_depend_on_their_predecessors() {
    let s = synth();
    let a = s.synthesize(
        Style::Normal,
        Floor::Tile,
        Shoe::HardSole,
        &mut step_rng(42, 3, 17),
    );
    let b = s.synthesize(
        Style::Normal,
        Floor::Tile,
        Shoe::HardSole,
        &mut step_rng(42, 3, 17),
    );
    assert_eq!(bytes(&a), bytes(&b));
    // Path 1: step 17 alone. Path 2: steps 0..=17 in order, with other sounds drawn in between
    // from their own streams. Per-step RNGs make step 17 identical either way.
    let mut last = Vec::new();
    for i in 0..=17 {
        let _other = s.synthesize(
            Style::Loud,
            Floor::Wood,
            Shoe::Socks,
            &mut step_rng(42, 9, i),
        );
        last = s.synthesize(
            Style::Normal,
            Floor::Tile,
            Shoe::HardSole,
            &mut step_rng(42, 3, i),
        );
    }
    assert_eq!(bytes(&a), bytes(&last));
    let c = s.synthesize(
        Style::Normal,
        Floor::Tile,
        Shoe::HardSole,
        &mut step_rng(43, 3, 17),
    );
    assert_ne!(
        bytes(&a),
        bytes(&c),
        "a different seed gives a different step"
    );
}

#[test]
fn per_step_variation_in_level_timing_and_spectrum() {
    let s = synth();
    let steps: Vec<Vec<f32>> = (0..40)
        .map(|i| {
            s.synthesize(
                Style::Normal,
                Floor::Wood,
                Shoe::Sneaker,
                &mut step_rng(8, 0, i),
            )
        })
        .collect();
    let lens: Vec<usize> = steps.iter().map(Vec::len).collect();
    let levels: Vec<f64> = steps
        .iter()
        .map(|x| db(band_energy(x, FS_HZ, 0.0, f64::INFINITY)))
        .collect();
    let tilt: Vec<f64> = steps
        .iter()
        .map(|x| db(band_energy(x, FS_HZ, HF.0, HF.1) / band_energy(x, FS_HZ, LF.0, LF.1)))
        .collect();
    let sd = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
    };
    let lens_f: Vec<f64> = lens.iter().map(|&l| l as f64 / FS_HZ).collect();
    println!(
        "normal/wood/sneaker: SD duration {:.3} s, SD level {:.2} dB, SD HF/LF tilt {:.2} dB",
        sd(&lens_f),
        sd(&levels),
        sd(&tilt)
    );
    assert!(sd(&lens_f) > 0.01);
    assert!((1.0..6.0).contains(&sd(&levels)));
    assert!(sd(&tilt) > 1.0);
}

#[test]
fn footstep_source_synth_equals_the_synthesiser() {
    let s = synth();
    let src = FootstepSource::from(s.clone());
    for i in 0..5 {
        let a = s.synthesize(
            Style::Sneaky,
            Floor::Linoleum,
            Shoe::Sneaker,
            &mut step_rng(3, 1, i),
        );
        let b = src.step(
            Style::Sneaky,
            Floor::Linoleum,
            Shoe::Sneaker,
            &mut step_rng(3, 1, i),
        );
        assert_eq!(bytes(&a), bytes(&b));
    }
    assert_eq!(src.fs_hz(), FS_HZ);
}

#[test]
fn clothing_rustle_has_its_level_and_band_and_is_reproducible() {
    let x = clothing_rustle(2.0, 30.0, FS_HZ, &mut rustle_rng(1, 0, 0));
    assert_eq!(x.len(), 88_200);
    let rms = (x.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>() / x.len() as f64).sqrt() as f32;
    assert!((pa_to_db_spl(rms) - 30.0).abs() < 0.01);
    let total = band_energy(&x, FS_HZ, 0.0, f64::INFINITY);
    let share = band_energy(&x, FS_HZ, 400.0, 9000.0) / total;
    println!(
        "rustle: {:.1} % of its energy within 400–9000 Hz",
        100.0 * share
    );
    assert!(share > 0.9, "{share}");
    assert_eq!(
        bytes(&x),
        bytes(&clothing_rustle(2.0, 30.0, FS_HZ, &mut rustle_rng(1, 0, 0)))
    );
    assert_ne!(
        bytes(&x),
        bytes(&clothing_rustle(2.0, 30.0, FS_HZ, &mut rustle_rng(1, 0, 1)))
    );
    assert!(clothing_rustle(0.0, 30.0, FS_HZ, &mut rustle_rng(1, 0, 0)).is_empty());
    // Crackly, not steady: the 10 ms frame RMS varies a lot.
    let frames: Vec<f64> = x
        .chunks(441)
        .map(|c| c.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>())
        .collect();
    let mean = frames.iter().sum::<f64>() / frames.len() as f64;
    let cv = (frames.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / frames.len() as f64).sqrt()
        / mean;
    println!("rustle: coefficient of variation of 10 ms frame energy {cv:.2}");
    assert!(cv > 0.5, "{cv}");
}

#[test]
fn parameters_are_in_natural_units_so_48_khz_gives_the_same_steps_statistically() {
    let a = synth();
    let b = FootstepSynth::new(SynthConfig::default(), 48_000.0).unwrap();
    for (style, floor, shoe) in [
        (Style::Loud, Floor::Wood, Shoe::HardSole),
        (Style::Sneaky, Floor::Carpet, Shoe::Socks),
    ] {
        let (mut ea, mut eb) = (0.0, 0.0);
        for i in 0..40 {
            let xa = a.synthesize(style, floor, shoe, &mut step_rng(4, 0, i));
            let xb = b.synthesize(style, floor, shoe, &mut step_rng(4, 0, i));
            // Timing is drawn first, so the durations agree to a sample.
            assert!((xa.len() as f64 / FS_HZ - xb.len() as f64 / 48_000.0).abs() < 5e-5);
            ea += band_energy(&xa, FS_HZ, 0.0, f64::INFINITY);
            eb += band_energy(&xb, 48_000.0, 0.0, f64::INFINITY);
        }
        let d = db(eb / ea);
        println!("{style} {floor} {shoe}: energy at 48 kHz re 44.1 kHz {d:.2} dB");
        assert!(d.abs() < 1.0, "{d}");
    }
    assert!(FootstepSynth::new(SynthConfig::default(), 1000.0).is_err());
}

proptest::proptest! {
    // Fixed proptest seed and no regression files: the test is deterministic like the others.
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: 64,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_212),
        ..proptest::prelude::ProptestConfig::default()
    })]
    #[test]
    fn any_seed_gives_a_finite_bounded_step(seed: u64, walker: u64, step: u64, s in 0usize..4, f in 0usize..5, h in 0usize..3) {
        let x = synth().synthesize(Style::ALL[s], Floor::ALL[f], Shoe::ALL[h], &mut step_rng(seed, walker, step));
        let d = x.len() as f64 / FS_HZ;
        proptest::prop_assert!((0.1..=0.4).contains(&d), "{} s", d);
        proptest::prop_assert!(x.iter().all(|v| v.is_finite() && v.abs() < 1.0), "peaks stay below 1 Pa (94 dB SPL)");
    }
}

fn bytes(x: &[f32]) -> Vec<u8> {
    x.iter().flat_map(|v| v.to_le_bytes()).collect()
}
