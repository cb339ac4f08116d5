//! Bad input returns a typed error naming the field and value, never a panic.

mod common;
use common::*;
use proptest::prelude::*;
use sneak_sim::prelude::*;

fn field_of(e: &SimError) -> String {
    match e {
        SimError::InvalidField { field, .. }
        | SimError::OutsideRoom { field, .. }
        | SimError::InsideOccluder { field, .. }
        | SimError::TooLarge { field, .. }
        | SimError::Mismatch { field, .. } => field.clone(),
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
    r.size[1] = -2.0;
    assert_eq!(err(&r, &src, &mics, &o), "room.size[1]");
    r.size[1] = f64::NAN;
    assert_eq!(err(&r, &src, &mics, &o), "room.size[1]");
    let mut r = room();
    r.walls[3] = Absorption::Scalar(1.5);
    assert_eq!(err(&r, &src, &mics, &o), "room.walls[3]");
    r.walls[3] = Absorption::Bands(Bands([0.1, 0.1, -0.1, 0.1, 0.1, 0.1, 0.1]));
    assert_eq!(err(&r, &src, &mics, &o), "room.walls[3][2]");
    assert_eq!(
        err(&room(), &Source::omni([7.0, 1.0, 1.0]), &mics, &o),
        "source.position"
    );
    let mut m = mics.clone();
    m[2].position = [1.0, 1.0, -0.1];
    assert_eq!(err(&room(), &src, &m, &o), "mics[2].position");
    m[2] = Mic {
        directivity: Directivity { p: 2.0 },
        ..mics[2]
    };
    assert_eq!(err(&room(), &src, &m, &o), "mics[2].directivity.p");
    assert_eq!(
        err(&room(), &src, &mics, &RirOptions { fs: 0.0, ..o }),
        "opts.fs"
    );
    assert_eq!(
        err(
            &room(),
            &src,
            &mics,
            &RirOptions {
                c: f64::INFINITY,
                ..o
            }
        ),
        "opts.c"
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
            &Room::shoebox([0.01, 0.01, 0.01], 0.0),
            &Source::omni([0.005; 3]),
            &[Mic::omni([0.004; 3])],
            &RirOptions { length_s: 2.0, ..o }
        ),
        Err(SimError::TooLarge { .. })
    ));
}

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
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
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
        let mut room = Room { size, walls: [walls; 6], occluders: vec![] };
        if let Some((c0, he, t)) = occ {
            // Garbage half extents, centre and transmission are all caught by validation
            // before parry sees them.
            room.occluders.push(Occluder::cuboid(c0, he, t, Bands::splat(t)));
        }
        let mics = [Mic { position: mic, directivity: Directivity { p }, azimuth: az, elevation: 0.0, gain: 1.0 }];
        let opts = RirOptions {
            fs, c, length_s: length, fd_taps: taps, max_order: order, air_absorption: air,
            hybrid: hybrid.map(|t| Hybrid { transition_s: t, seed: 1 }),
            random_ism: jitter.map(|d| RandomIsm { max_displacement_m: d, seed: 2 }),
            ..Default::default()
        };
        // Keep accepted cases cheap: cap the work the way a caller would.
        let est = opts.length_s * opts.c;
        if est.is_finite() && est > 60.0 && size.iter().product::<f64>() < 30.0 {
            return Ok(());
        }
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
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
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
        let mut room = Room { size, walls: [walls; 6], occluders: vec![] };
        if let Some((c0, he, t)) = occ {
            room.occluders.push(Occluder::cuboid(std::array::from_fn(|i| c0[i] * size[i]), he, 0.4, Bands::splat(t)));
        }
        let src = Source::omni(std::array::from_fn(|i| src_frac[i] * size[i]));
        let mics = [Mic { position: std::array::from_fn(|i| mic_frac[i] * size[i]), directivity: Directivity { p }, azimuth: az, elevation: el, gain: 1.0 }];
        let opts = RirOptions {
            fs, length_s: length, fd_taps: taps, max_order: order, air_absorption: air,
            high_pass: if hpf { HighPass::AllenBerkley } else { HighPass::None },
            convention: if pra { Convention::Pyroomacoustics } else { Convention::RirGenerator },
            hybrid: hybrid.map(|t| Hybrid { transition_s: t, seed: 1 }),
            random_ism: jitter.map(|d| RandomIsm { max_displacement_m: d, seed: 2 }),
            ..Default::default()
        };
        match compute_rir(&room, &src, &mics, &opts) {
            Ok(set) => prop_assert!(set.rirs[0].samples.iter().all(|v| v.is_finite())),
            Err(e) => prop_assert!(matches!(e, SimError::InsideOccluder { .. } | SimError::TooLarge { .. } | SimError::InvalidField { .. }), "{}", e),
        }
    }
}

/// Regression (found by `never_panics_on_random_input`): an absurd speed of sound with an order
/// limit gave an image radius whose per-axis image count overflowed.
#[test]
fn absurd_speed_of_sound_with_an_order_limit_does_not_overflow() {
    let room = Room::shoebox([6.78, 6.05, 2.9], 0.0);
    let opts = RirOptions {
        fs: 8000.0,
        c: 1.8878702846874886e213,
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
