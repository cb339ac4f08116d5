//! The direction-of-arrival processing gives the same bits as before it moved into `sneak-doa`
//! (issue 28): every feature kind of a few fixture clips (gcc-phat with and without per-mic
//! levels, srp-phat, and the spectrogram kinds that share the STFT), their images under the
//! layout's symmetries, the classical baselines' per-clip estimates and the baseline report
//! tables. The hashes were recorded on the code before the move, and those of the PHAT kinds
//! and the baselines once more when the PHAT weight became `1 / √(re² + im²)` times the bin
//! (was `/ hypot`, a few ulps apart; issue 25), and those of the PHAT kinds' features a third
//! time when the GCC-PHAT segments came to be pooled in the spectrum from spectra whitened per
//! mic (issue 25: the same maps to 1e-5, `sneak_doa::gcc` test
//! `pooling_the_spectra_equals_pooling_the_frames_maps`; the baselines' bits did not move); a
//! change to any of these numbers, however small, is a change of behaviour and fails here. The
//! transfer recipe's gcc-phat (levels, their spectrum and prominence, the onset elevation
//! profile, transient shares) was added at the commit that lays the STFT out frame by frame,
//! its hashes recorded on the code before it.
//!
//! Two rigs: the fixture's square of four omnis (the oracle's front/back pairs, the square's
//! 8 symmetries) and an asymmetric triangle of three cardioids (every pair a candidate).
//!
//! The FFTs are rustfft's, which picks its kernels by CPU at run time: the hashes are those of
//! an x86-64 machine with AVX (where they were recorded, at the commit that adds this file). On
//! a CPU without AVX, or another architecture, the last bits may differ; record them there from
//! that commit.

use sneak_train::baselines;
use sneak_train::config::{DataConfig, FeatureConfig};
use sneak_train::data::{self, ClipStore};
use sneak_train::features::{FeatureKind, Stft};
use sneak_train::featurizer::Featurizer;
use sneak_train::fixture::{FixtureConfig, write_fixture};
use sneak_train::layout::{Layout, Mic};
use sneak_train::symmetry::find_symmetries;

/// FNV-1a, 64 bits: stable across platforms and Rust versions (std's hashers are not).
#[derive(Clone, Copy)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 = (self.0 ^ u64::from(x)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn f32s(&mut self, v: &[f32]) {
        self.bytes(&(v.len() as u64).to_le_bytes());
        for x in v {
            self.bytes(&x.to_bits().to_le_bytes());
        }
    }
    fn f64(&mut self, x: f64) {
        self.bytes(&x.to_bits().to_le_bytes());
    }
}

fn triangle() -> Layout {
    let mic = |x: f64, y: f64, z: f64, look: f64| Mic {
        position: [x, y, z],
        pattern: Some("cardioid".into()),
        p: Some(0.5),
        look_azimuth_deg: Some(look),
        look_elevation_deg: Some(0.0),
    };
    Layout {
        name: Some("triangle3".into()),
        frame: None,
        mics: vec![
            mic(0.15, 0.02, 0.9, 10.0),
            mic(-0.08, 0.13, 0.95, 120.0),
            mic(-0.06, -0.12, 1.0, 250.0),
        ],
    }
}

/// The feature configurations pinned: every kind, gcc-phat also with levels and a low floor.
fn feature_configs() -> Vec<(&'static str, FeatureConfig)> {
    let base = FeatureConfig::default();
    vec![
        ("paper", base.clone()),
        (
            "logmag-ipd",
            FeatureConfig {
                kind: FeatureKind::LogmagIpd,
                ..base.clone()
            },
        ),
        (
            "gcc-phat",
            FeatureConfig {
                kind: FeatureKind::GccPhat,
                ..base.clone()
            },
        ),
        (
            "gcc-phat+levels",
            FeatureConfig {
                kind: FeatureKind::GccPhat,
                mic_level_bands: 12,
                segments: 5,
                gcc_min_hz: 100.0,
                ..base.clone()
            },
        ),
        (
            "gcc-phat-recipe",
            FeatureConfig {
                kind: FeatureKind::GccPhat,
                mic_level_bands: 12,
                level_spectrum: true,
                level_prominence: true,
                elevation_profile: true,
                elevation_onsets: true,
                gcc_transient_margin: 4.0,
                ..base.clone()
            },
        ),
        (
            "srp-phat",
            FeatureConfig {
                kind: FeatureKind::SrpPhat,
                ..base.clone()
            },
        ),
        (
            "srp-phat-40",
            FeatureConfig {
                kind: FeatureKind::SrpPhat,
                azimuths: 40,
                segments: 3,
                ..base
            },
        ),
    ]
}

/// Hashes (features, baseline estimates, baseline reports) of the fixture written with `layout`.
fn hashes(layout: Layout, seed: u64) -> (Vec<(String, u64)>, u64, u64) {
    let dir = tempfile::tempdir().unwrap();
    let fcfg = FixtureConfig {
        per_bucket: 2,
        still_per_robot: 1,
        empty_per_robot: 2,
        layout: layout.clone(),
        seed,
        ..Default::default()
    };
    write_fixture(dir.path(), &fcfg).unwrap();
    let d = DataConfig {
        data_dir: dir.path().to_path_buf(),
        test_rooms: vec!["room-b".into()],
        ..Default::default()
    };
    let rows = data::read_csv(&d.data_dir, d.depth_threshold).unwrap();
    let (_, test) = data::split(rows, &d).unwrap();
    let store = ClipStore::open(&d.data_dir).unwrap();
    let mics = layout.mics.len();
    // A few clips of each kind: persons (sneaky to loud, static and dynamic) and an empty one.
    let clips: Vec<_> = test
        .clips
        .iter()
        .filter(|c| c.person)
        .take(4)
        .chain(test.clips.iter().filter(|c| !c.person).take(1))
        .cloned()
        .collect();
    assert_eq!(clips.len(), 5);
    let audio: Vec<_> = clips
        .iter()
        .map(|c| store.read(&c.path).unwrap().channels)
        .collect();
    let syms = find_symmetries(&layout);

    let mut features = Vec::new();
    for (name, cfg) in feature_configs() {
        let f = Featurizer::new(&cfg, mics, Some(&layout)).unwrap();
        let mut h = Fnv::new();
        let s = f.shape();
        for x in [s.mics, s.channels, s.bins, s.frames] {
            h.bytes(&(x as u64).to_le_bytes());
        }
        let mut stft = Stft::new();
        for a in &audio {
            let v = f.compute(a, &mut stft);
            assert_eq!(v.len(), s.len(), "{name}");
            h.f32s(&v);
            for sym in f.usable(syms.clone()) {
                h.f32s(&f.permute(&v, &sym));
            }
        }
        features.push((name.to_string(), h.0));
    }

    let cands = baselines::oracle_candidates(&layout);
    let mut est = Fnv::new();
    for c in &cands {
        est.bytes(&(c.a as u64).to_le_bytes());
        est.bytes(&(c.b as u64).to_le_bytes());
        est.f64(c.facing);
    }
    for (c, a) in clips.iter().zip(&audio) {
        let phat = baselines::Phat::new(a);
        let pick = baselines::oracle_pick(&cands, c.theta as f64);
        est.f64(pick.facing);
        est.f64(baselines::gcc_phat(&phat, &layout, pick));
        est.f64(baselines::srp_phat(&phat, &layout));
    }

    let reports = baselines::run(&d, 3).unwrap();
    let mut rep = Fnv::new();
    for r in &reports {
        rep.bytes(serde_json::to_string(r).unwrap().as_bytes());
    }
    (features, est.0, rep.0)
}

fn check(what: &str, got: (Vec<(String, u64)>, u64, u64), want: (&[(&str, u64)], u64, u64)) {
    let mut bad = Vec::new();
    let got_f: Vec<(&str, u64)> = got.0.iter().map(|(n, h)| (n.as_str(), *h)).collect();
    if got_f != want.0 {
        bad.push(format!("features {got_f:x?}"));
    }
    if got.1 != want.1 {
        bad.push(format!("baseline estimates {:#x}", got.1));
    }
    if got.2 != want.2 {
        bad.push(format!("baseline reports {:#x}", got.2));
    }
    assert!(bad.is_empty(), "{what}: changed bits: {}", bad.join("; "));
}

#[test]
fn doa_features_and_baselines_are_bit_identical_on_the_square_fixture() {
    check(
        "square4",
        hashes(FixtureConfig::default().layout, 7),
        (
            &[
                ("paper", 0x99ec_70e6_953a_aea8),
                ("logmag-ipd", 0xd7a1_e2cc_ccbe_8a20),
                ("gcc-phat", 0x283e_f684_766d_2d06),
                ("gcc-phat+levels", 0xd379_1c16_8c89_b670),
                ("gcc-phat-recipe", 0x7ae9_3d40_3038_05b1),
                ("srp-phat", 0x471a_b554_0e54_ff5a),
                ("srp-phat-40", 0xd401_01d8_a08b_82b3),
            ],
            0xffca_559a_39ff_6ea7,
            0xb38a_df0f_fbe2_2f3e,
        ),
    );
}

#[test]
fn doa_features_and_baselines_are_bit_identical_on_an_asymmetric_triangle() {
    check(
        "triangle3",
        hashes(triangle(), 11),
        (
            &[
                ("paper", 0xa7ea_ad53_5502_9b4c),
                ("logmag-ipd", 0x5975_a237_aebd_cc9d),
                ("gcc-phat", 0xf626_21f6_75de_3ac0),
                ("gcc-phat+levels", 0xca47_2164_9eff_5d9c),
                ("gcc-phat-recipe", 0xf742_3704_8fd7_02d2),
                ("srp-phat", 0x5326_519a_743d_270c),
                ("srp-phat-40", 0x53f0_f13c_d629_d60f),
            ],
            0xed3c_0b53_aa45_8ee1,
            0x5cad_be45_de88_4b0e,
        ),
    );
}
