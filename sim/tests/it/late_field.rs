//! `compute_early_rir_into`: the early part equals the full hybrid RIR's, and the late field
//! predicts the drawn tail's energy per octave (what a stationary source's reverberant
//! field is synthesised from).

use crate::common::*;
use sneak_sim::prelude::*;
use sneak_sim::{LateField, compute_early_rir_into};

fn setting() -> (Room, RirOptions) {
    let mut r = room();
    r.walls = [Absorption::Bands(Bands([0.05, 0.08, 0.12, 0.2, 0.3, 0.4, 0.5])); 6];
    let o = RirOptions {
        length_s: 0.8,
        air_absorption: true,
        high_pass: HighPass::AllenBerkley,
        hybrid: Some(Hybrid {
            transition_s: 0.05,
            seed: 11,
        }),
        ..Default::default()
    };
    (r, o)
}

/// |DFT|² of `x` zero-padded to `n`.
fn power_spectrum(x: &[f32], n: usize) -> Vec<f64> {
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut t: Vec<f64> = x.iter().map(|&v| v as f64).collect();
    t.resize(n, 0.0);
    let mut s = fft.make_output_vec();
    fft.process(&mut t, &mut s).unwrap();
    s.iter().map(|c| c.norm_sqr()).collect()
}

#[test]
fn the_early_part_is_the_full_rirs_and_the_late_field_its_tails_energy_per_octave() {
    let (r, o) = setting();
    let src = Source::omni(SOURCE);
    let mics = cardioid_mics();
    let full = compute_rir(&r, &src, &mics, &o).unwrap();
    let mut ws = RirWorkspace::new();
    let mut early = RirSet {
        fs_hz: o.fs_hz,
        rirs: Vec::new(),
    };
    let mut late: Vec<LateField> = Vec::new();
    compute_early_rir_into(&mut ws, &r, &src, &mics, &o, &mut early, &mut late).unwrap();
    assert_eq!(late.len(), mics.len());
    let start = (0.05 * o.fs_hz).ceil() as usize;
    let n = 1 << 16;
    let df = o.fs_hz / n as f64;
    for ((f, e), l) in full.rirs.iter().zip(&early.rirs).zip(&late) {
        assert!(
            e.samples.len() < f.samples.len() / 4,
            "the early part is short"
        );
        assert_eq!(
            &e.samples[..start],
            &f.samples[..start],
            "same samples before the tail"
        );
        let tail = &f.samples[start..];
        let drawn: f64 = tail.iter().map(|&v| (v as f64).powi(2)).sum();
        let ratio = l.energy(o.fs_hz) / drawn;
        println!("late / drawn tail energy {ratio:.3}");
        assert!(
            (0.8..1.25).contains(&ratio),
            "late energy / drawn tail energy {ratio}"
        );
        // Per octave (250 Hz … 8 kHz; below, the tail's mean pulse level and the high-pass
        // add what the late field leaves out): the mean |H(f)|² over the band's bins.
        let spec = power_spectrum(tail, n);
        for fc in [250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0] {
            let (lo, hi) = (
                (fc / 2f64.sqrt() / df) as usize,
                (fc * 2f64.sqrt() / df) as usize,
            );
            let drawn = spec[lo..hi].iter().sum::<f64>() / (hi - lo) as f64;
            let predicted =
                (lo..hi).map(|k| l.power_gain(k as f64 * df)).sum::<f64>() / (hi - lo) as f64;
            let ratio = predicted / drawn;
            println!("  {fc} Hz: predicted / drawn {ratio:.3}");
            assert!(
                (0.7..1.4).contains(&ratio),
                "{fc} Hz: predicted / drawn {ratio}"
            );
        }
    }
}

#[test]
fn early_rirs_need_a_hybrid_transition() {
    let (r, mut o) = setting();
    o.hybrid = None;
    let mut out = RirSet {
        fs_hz: o.fs_hz,
        rirs: Vec::new(),
    };
    let err = compute_early_rir_into(
        &mut RirWorkspace::new(),
        &r,
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &o,
        &mut out,
        &mut Vec::new(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("opts.hybrid"), "{err}");
}
