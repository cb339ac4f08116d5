//! Real capsules ([`CapsuleBands`]): band b of a mic hears `gain[b] · (p[b] + (1 − p[b]) cos θ)`.
//! The nominal capsule reproduces the ideal mic; a cardioid that is omni in its 125-Hz band
//! hears a source behind it in the bass only; a band's gain scales that band only.

use sneak_sim::prelude::*;
use sneak_sim::{CapsuleBands, N_BANDS};

fn anechoic() -> Room {
    Room::shoebox([6.0, 5.0, 3.0], 1.0)
}

fn opts() -> RirOptions {
    RirOptions {
        length_s: 0.1,
        frequency_dependent: true,
        ..Default::default()
    }
}

/// Energy of `x` between `lo` and `hi` Hz (a zero-padded real FFT at 44.1 kHz).
fn band_energy(x: &[f32], lo: f64, hi: f64) -> f64 {
    let n = (4 * x.len()).next_power_of_two();
    let mut planner = realfft::RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let mut inp = vec![0.0; n];
    for (i, v) in x.iter().enumerate() {
        inp[i] = *v as f64;
    }
    let mut out = fft.make_output_vec();
    fft.process(&mut inp, &mut out).unwrap();
    let df = 44_100.0 / n as f64;
    out.iter()
        .enumerate()
        .filter(|(k, _)| (lo..hi).contains(&(*k as f64 * df)))
        .map(|(_, c)| c.norm_sqr())
        .sum()
}

#[test]
fn the_nominal_capsule_is_the_ideal_mic() {
    let src = Source::omni([1.0, 2.0, 1.5]);
    let ideal = Mic::new([3.0, 2.5, 1.2], Directivity::CARDIOID, 2.5, 0.1);
    let nominal = Mic {
        bands: Some(CapsuleBands::nominal(Directivity::CARDIOID)),
        ..ideal
    };
    let room = Room::shoebox([6.0, 5.0, 3.0], 0.3);
    let a = compute_rir(&room, &src, &[ideal], &opts()).unwrap();
    let b = compute_rir(&room, &src, &[nominal], &opts()).unwrap();
    let err = a.rirs[0]
        .samples
        .iter()
        .zip(&b.rirs[0].samples)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    assert!(err < 1e-6, "{err}");
}

#[test]
fn a_cardioid_omni_in_the_bass_hears_behind_it_in_the_bass_only() {
    let src = Source::omni([1.0, 2.5, 1.5]);
    // Looks along +x, away from the source: the ideal cardioid's null.
    let back = Mic::new([3.0, 2.5, 1.5], Directivity::CARDIOID, 0.0, 0.0);
    let mut p = [0.5; N_BANDS];
    p[0] = 1.0; // omni at 125 Hz
    let real = Mic {
        bands: Some(CapsuleBands {
            p,
            gain: [1.0; N_BANDS],
        }),
        ..back
    };
    let omni = Mic::omni([3.0, 2.5, 1.5]);
    let set = compute_rir(&anechoic(), &src, &[back, real, omni], &opts()).unwrap();
    let [ideal, real, omni] = [0, 1, 2].map(|i| &set.rirs[i].samples);
    let low = |x: &[f32]| band_energy(x, 60.0, 170.0);
    let high = |x: &[f32]| band_energy(x, 1_000.0, 8_000.0);
    assert!(low(ideal) < 1e-6 * low(omni), "the ideal cardioid's null");
    // The bass comes through about as an omni's (the 125-Hz band's crossover share) ...
    assert!(
        low(real) > 0.3 * low(omni),
        "{} vs {}",
        low(real),
        low(omni)
    );
    // ... the treble stays in the null.
    assert!(
        high(real) < 1e-3 * high(omni),
        "{} vs {}",
        high(real),
        high(omni)
    );
}

#[test]
fn a_bands_gain_scales_that_band() {
    let src = Source::omni([1.0, 2.5, 1.5]);
    let flat = Mic::omni([3.0, 2.5, 1.5]);
    let mut gain = [1.0; N_BANDS];
    gain[N_BANDS - 1] = 0.5; // −6 dB at 8 kHz
    let tilted = Mic {
        bands: Some(CapsuleBands {
            p: [1.0; N_BANDS],
            gain,
        }),
        ..flat
    };
    let set = compute_rir(&anechoic(), &src, &[flat, tilted], &opts()).unwrap();
    let [f, t] = [0, 1].map(|i| &set.rirs[i].samples);
    let mid = |x: &[f32]| band_energy(x, 700.0, 1_400.0);
    let top = |x: &[f32]| band_energy(x, 11_000.0, 16_000.0);
    assert!((mid(t) / mid(f) - 1.0).abs() < 0.02, "{}", mid(t) / mid(f));
    assert!((top(t) / top(f) - 0.25).abs() < 0.05, "{}", top(t) / top(f));
    // And the validator names a band out of range.
    let bad = Mic {
        bands: Some(CapsuleBands {
            p: [1.5; N_BANDS],
            gain,
        }),
        ..flat
    };
    let e = compute_rir(&anechoic(), &src, &[bad], &opts())
        .unwrap_err()
        .to_string();
    assert!(e.contains("mics[0].bands.p[0] (125 Hz)"), "{e}");
}
