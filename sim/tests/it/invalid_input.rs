//! Bad input returns a typed error naming the field and value, never a panic.

use crate::common::*;
use proptest::prelude::*;
use sneak_sim::prelude::*;
use sneak_sim::{DEFAULT_WORK_BUDGET, RirCost};

fn field_of(e: &SimError) -> String {
    match e {
        SimError::InvalidField { field, .. }
        | SimError::OutsideRoom { field, .. }
        | SimError::InsideOccluder { field, .. }
        | SimError::TooLarge { field, .. }
        | SimError::Mismatch { field, .. } => field.clone(),
        SimError::SourceAtMic { mic, .. } => format!("source.position_m, mics[{mic}].position_m"),
        _ => String::new(),
    }
}

#[test]
fn each_bad_field_is_named() {
    let src = Source::omni(SOURCE);
    let mics = omni_mics();
    let o = RirOptions {
        length_s: 0.05,
        ..Default::default()
    };
    let err = |room: &Room, src: &Source, mics: &[Mic], o: &RirOptions| {
        field_of(&compute_rir(room, src, mics, o).unwrap_err())
    };
    let mut r = room();
    r.size_m[1] = -2.0;
    assert_eq!(err(&r, &src, &mics, &o), "room.size_m[1]");
    r.size_m[1] = f64::NAN;
    assert_eq!(err(&r, &src, &mics, &o), "room.size_m[1]");
    let mut r = room();
    r.walls[3] = Absorption::Scalar(1.5);
    assert_eq!(err(&r, &src, &mics, &o), "room.walls[3]");
    r.walls[3] = Absorption::Bands(Bands([0.1, 0.1, -0.1, 0.1, 0.1, 0.1, 0.1]));
    assert_eq!(err(&r, &src, &mics, &o), "room.walls[3][2]");
    assert_eq!(
        err(&room(), &Source::omni([7.0, 1.0, 1.0]), &mics, &o),
        "source.position_m"
    );
    let mut m = mics.clone();
    m[2].position_m = [1.0, 1.0, -0.1];
    assert_eq!(err(&room(), &src, &m, &o), "mics[2].position_m");
    m[2] = Mic {
        directivity: Directivity { p: 2.0 },
        ..mics[2]
    };
    assert_eq!(err(&room(), &src, &m, &o), "mics[2].directivity.p");
    assert_eq!(
        err(&room(), &src, &mics, &RirOptions { fs_hz: 0.0, ..o }),
        "opts.fs_hz"
    );
    assert_eq!(
        err(
            &room(),
            &src,
            &mics,
            &RirOptions {
                c_m_s: f64::INFINITY,
                ..o
            }
        ),
        "opts.c_m_s"
    );
    assert_eq!(
        err(&room(), &src, &mics, &RirOptions { fd_taps: 0, ..o }),
        "opts.fd_taps"
    );
    let msg = compute_rir(&r, &src, &mics, &o).unwrap_err().to_string();
    assert!(
        msg.contains("room.walls[3][2]") && msg.contains("-0.1"),
        "{msg}"
    );
    // A huge request is refused before any allocation.
    assert!(matches!(
        compute_rir(&room(), &src, &mics, &RirOptions { length_s: 1e9, ..o }),
        Err(SimError::TooLarge { .. })
    ));
    assert!(matches!(
        compute_rir(
            &Room::shoebox([0.1, 0.1, 0.1], 0.0),
            &Source::omni([0.05; 3]),
            &[Mic::omni([0.02; 3])],
            &RirOptions { length_s: 2.0, ..o }
        ),
        Err(SimError::TooLarge { .. })
    ));
}

#[test]
fn a_source_on_a_mic_is_refused_naming_both() {
    let mics = cardioid_mics();
    let o = RirOptions {
        length_s: 0.05,
        ..Default::default()
    };
    for (src, mic) in [(MICS[0], 0), ([2.9, 2.4, 1.005], 2)] {
        let e = compute_rir(&room(), &Source::omni(src), &mics, &o).unwrap_err();
        assert_eq!(
            field_of(&e),
            format!("source.position_m, mics[{mic}].position_m"),
            "{e}"
        );
        let msg = e.to_string();
        assert!(
            msg.contains("source.position_m") && msg.contains(&format!("mics[{mic}]")),
            "{msg}"
        );
    }
    // 1.1 cm away is accepted and the direct path is not on sample 0.
    let set = compute_rir(&room(), &Source::omni([3.111, 2.6, 1.0]), &mics, &o).unwrap();
    assert!(set.rirs[0].direct_delay_samples > 1.0);
}

#[test]
fn degenerate_rooms_are_refused() {
    let src = Source::omni([0.05, 0.0, 0.05]);
    let mics = [Mic::omni([0.0, 0.0, 0.0])];
    let o = RirOptions {
        length_s: 0.01,
        max_order: Some(0),
        ..Default::default()
    };
    // The case proptest shrank to on 2026-12-16: a subnormal dimension gave non-finite samples.
    let r = Room::shoebox([0.5, 1.3e-309, 0.5], 0.0);
    let e = compute_rir(&r, &src, &mics, &o).unwrap_err();
    assert_eq!(field_of(&e), "room.size_m[1]", "{e}");
    let r = Room::shoebox([0.5, 0.09, 0.5], 0.0);
    assert_eq!(
        field_of(&compute_rir(&r, &src, &mics, &o).unwrap_err()),
        "room.size_m[1]"
    );
}

#[test]
fn a_thin_room_with_a_long_rir_is_refused_before_any_work() {
    // 0.5 x 0.5 x 1e4 m with R = 10 km: the volume ratio 4/3 pi R^3 / V says 1.7e9 images,
    // but two 10-km disks of images at 4 per m^2 hold 2.5e9. Accepted under the old
    // volume-ratio guard, this ran for hours.
    let room = Room::shoebox([0.5, 0.5, 1.0e4], 0.3);
    let o = RirOptions {
        fs_hz: 1000.0,
        length_s: 30.0,
        fd_taps: 400,
        ..Default::default()
    };
    let src = Source::omni([0.25, 0.25, 10.0]);
    let mics = [Mic::omni([0.25, 0.3, 20.0])];
    let cost = RirCost::estimate(&room, &src, &mics, &o);
    let r = cost.radius_m;
    let naive = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / room.volume();
    let disks = 2.0 * 4.0 * std::f64::consts::PI * r * r;
    assert!(cost.images >= disks && disks > 1.4 * naive, "{cost:?}");
    let t = std::time::Instant::now();
    let e = compute_rir(&room, &src, &mics, &o).unwrap_err();
    assert!(matches!(e, SimError::TooLarge { .. }), "{e}");
    assert!(e.to_string().contains("estimated work"), "{e}");
    assert!(t.elapsed().as_secs_f64() < 1.0);
}

#[test]
fn the_work_budget_is_raisable() {
    let o = RirOptions {
        length_s: 0.1,
        ..Default::default()
    };
    let mics = cardioid_mics();
    let src = Source::omni(SOURCE);
    let cost = RirCost::estimate(&room(), &src, &mics, &o);
    assert!(cost.work > 1.0e6 && cost.work < DEFAULT_WORK_BUDGET);
    let tight = RirOptions {
        work_budget: cost.work * 0.99,
        ..o
    };
    assert!(matches!(
        compute_rir(&room(), &src, &mics, &tight),
        Err(SimError::TooLarge { .. })
    ));
    let enough = RirOptions {
        work_budget: cost.work,
        ..o
    };
    assert!(compute_rir(&room(), &src, &mics, &enough).is_ok());
}

/// Proptest settings for CI: a fixed seed (so a run is reproducible; `PROPTEST_RNG_SEED`
/// overrides it to explore), `cases` unless `PROPTEST_CASES` is set, and failing cases saved
/// beside this file in `invalid_input.proptest-regressions` (commit it: they replay first).
fn ci_config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::default();
    if matches!(c.rng_seed, proptest::test_runner::RngSeed::Random) {
        c.rng_seed = proptest::test_runner::RngSeed::Fixed(20_261_216);
    }
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = cases;
    }
    c.failure_persistence = Some(Box::new(
        proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
    ));
    c
}

/// Per-case work cap of the random tests: ≈ 0.1–0.3 s on one core, so 256 cases stay well
/// under a minute however the draw falls.
const CASE_BUDGET: f64 = 3.0e8;

/// Accepted cases (print with `SIM_PROPTEST_STATS=1 … -- --nocapture`).
static OK: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1.0f64..8.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-f64::INFINITY),
        1 => Just(0.0),
        1 => any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ci_config(256))]
    #[test]
    fn never_panics_on_random_input(
        size in prop::array::uniform3(prop_oneof![6 => 0.5f64..8.0, 1 => any_f64()]),
        src_frac in prop::array::uniform3(0.0f64..1.0),
        mic_frac in prop::array::uniform3(0.0f64..1.0),
        raw_positions in any::<bool>(),
        alpha in prop_oneof![3 => 0.0f64..1.0, 1 => any_f64()],
        band in prop::array::uniform7(prop_oneof![8 => 0.0f64..1.0, 1 => any_f64()]),
        use_bands in any::<bool>(),
        src in prop::array::uniform3(any_f64()),
        mic in prop::array::uniform3(any_f64()),
        p in prop_oneof![3 => 0.0f64..1.0, 1 => any_f64()],
        az in any_f64(),
        fs in prop_oneof![2 => Just(8000.0), 2 => Just(16000.0), 1 => any_f64()],
        c in prop_oneof![3 => Just(343.0), 1 => any_f64()],
        length in prop_oneof![2 => Just(0.01), 2 => 0.0f64..0.03, 1 => any_f64()],
        taps in prop_oneof![4 => 2usize..400, 1 => 0usize..5000],
        order in prop::option::of(0u32..30),
        hybrid in prop::option::of(prop_oneof![3 => 0.0f64..0.02, 1 => any_f64()]),
        jitter in prop::option::of(prop_oneof![3 => 0.0f64..0.1, 1 => any_f64()]),
        air in any::<bool>(),
        occ in prop::option::of((prop::array::uniform3(prop_oneof![3 => 0.0f64..8.0, 1 => any_f64()]), prop::array::uniform3(prop_oneof![3 => 0.05f64..0.5, 1 => any_f64()]), prop_oneof![3 => 0.0f64..1.0, 1 => any_f64()])),
    ) {
        let (src, mic) = if raw_positions { (src, mic) } else {
            (std::array::from_fn(|i| src_frac[i] * size[i]), std::array::from_fn(|i| mic_frac[i] * size[i]))
        };
        let walls = if use_bands { Absorption::Bands(Bands(band)) } else { Absorption::Scalar(alpha) };
        let mut room = Room { size_m: size, walls: [walls; 6], occluders: vec![] };
        if let Some((c0, he, t)) = occ {
            // Garbage half extents, centre and transmission are all caught by validation
            // before parry sees them.
            room.occluders.push(Occluder::cuboid(c0, he, t, Bands::splat(t)));
        }
        let mics = [Mic { position_m: mic, directivity: Directivity { p }, azimuth_rad: az, elevation_rad: 0.0, gain: 1.0, bands: None }];
        let opts = RirOptions {
            fs_hz: fs, c_m_s: c, length_s: length, fd_taps: taps, max_order: order, air_absorption: air,
            hybrid: hybrid.map(|t| Hybrid { transition_s: t, seed: 1 }),
            random_ism: jitter.map(|d| RandomIsm { max_displacement_m: d, seed: 2 }),
            work_budget: CASE_BUDGET,
            ..Default::default()
        };
        match compute_rir(&room, &Source::omni(src), &mics, &opts) {
            Ok(set) => {
                OK.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                prop_assert_eq!(set.rirs.len(), 1);
                prop_assert!(set.rirs[0].samples.iter().all(|v| v.is_finite()));
            }
            Err(e) => {
                if std::env::var("SIM_PROPTEST_STATS").is_ok() {
                    eprintln!("rejected: {e}");
                }
                prop_assert!(!e.to_string().is_empty())
            }
        }
        if std::env::var("SIM_PROPTEST_STATS").is_ok() {
            eprintln!("accepted so far: {}", OK.load(std::sync::atomic::Ordering::Relaxed));
        }
    }
}

proptest! {
    #![proptest_config(ci_config(64))]
    /// Valid-range inputs: every option combination renders finite samples.
    #[test]
    fn valid_random_input_renders_finite_samples(
        size in prop::array::uniform3(0.3f64..8.0),
        band in prop::array::uniform7(0.0f64..=1.0),
        use_bands in any::<bool>(),
        src_frac in prop::array::uniform3(0.0f64..=1.0),
        mic_frac in prop::array::uniform3(0.0f64..=1.0),
        p in 0.0f64..=1.0,
        az in -7.0f64..7.0,
        el in -2.0f64..2.0,
        fs in prop_oneof![Just(8000.0), Just(16000.0), 100.0f64..50000.0],
        length in 0.0005f64..0.03,
        taps in 2usize..400,
        order in prop::option::of(0u32..30),
        hybrid in prop::option::of(0.0f64..0.03),
        jitter in prop::option::of(0.0f64..0.2),
        air in any::<bool>(),
        hpf in any::<bool>(),
        pra in any::<bool>(),
        occ in prop::option::of((prop::array::uniform3(0.0f64..1.0), prop::array::uniform3(0.01f64..1.0), 0.0f64..=1.0)),
    ) {
        let walls = if use_bands { Absorption::Bands(Bands(band)) } else { Absorption::Scalar(band[0]) };
        let mut room = Room { size_m: size, walls: [walls; 6], occluders: vec![] };
        if let Some((c0, he, t)) = occ {
            room.occluders.push(Occluder::cuboid(std::array::from_fn(|i| c0[i] * size[i]), he, 0.4, Bands::splat(t)));
        }
        let src = Source::omni(std::array::from_fn(|i| src_frac[i] * size[i]));
        let mics = [Mic { position_m: std::array::from_fn(|i| mic_frac[i] * size[i]), directivity: Directivity { p }, azimuth_rad: az, elevation_rad: el, gain: 1.0, bands: None }];
        let opts = RirOptions {
            fs_hz: fs, length_s: length, fd_taps: taps, max_order: order, air_absorption: air,
            high_pass: if hpf { HighPass::AllenBerkley } else { HighPass::None },
            convention: if pra { Convention::Pyroomacoustics } else { Convention::RirGenerator },
            hybrid: hybrid.map(|t| Hybrid { transition_s: t, seed: 1 }),
            random_ism: jitter.map(|d| RandomIsm { max_displacement_m: d, seed: 2 }),
            work_budget: CASE_BUDGET,
            ..Default::default()
        };
        match compute_rir(&room, &src, &mics, &opts) {
            Ok(set) => prop_assert!(set.rirs[0].samples.iter().all(|v| v.is_finite())),
            Err(e) => prop_assert!(matches!(e, SimError::InsideOccluder { .. } | SimError::TooLarge { .. } | SimError::InvalidField { .. } | SimError::SourceAtMic { .. }), "{}", e),
        }
    }
}

/// Regression (found by `never_panics_on_random_input`): an absurd speed of sound with an order
/// limit gave an image radius whose per-axis image count overflowed.
#[test]
fn absurd_speed_of_sound_with_an_order_limit_does_not_overflow() {
    let room = Room::shoebox([6.78, 6.05, 2.9], 0.0);
    let opts = RirOptions {
        fs_hz: 8000.0,
        c_m_s: 1.8878702846874886e213,
        length_s: 0.01,
        fd_taps: 2,
        max_order: Some(0),
        ..RirOptions::default()
    };
    let r = compute_rir(
        &room,
        &Source::omni([1.0, 1.0, 1.0]),
        &[Mic::omni([2.0, 2.0, 1.0])],
        &opts,
    );
    if let Ok(set) = r {
        assert!(set.rirs[0].samples.iter().all(|v| v.is_finite()));
    }
}
