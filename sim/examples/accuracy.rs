//! Accuracy figures for docs/bench/sim.md:
//! `cargo run --release -p sneak-sim --example accuracy`.
//! (1) the fractional-delay table vs the exact windowed sinc, (2) 81/352-tap kernels vs an
//! ideal (infinite) sinc delay, (3) the hybrid tail vs the full ISM on the anchor case.

use sneak_sim::details::fdelay::{FdKernel, exact, sinc};
use sneak_sim::prelude::*;
use sneak_sim::rt60;
use std::f64::consts::PI;

fn main() {
    table_vs_exact();
    kernel_vs_ideal();
    hybrid_vs_full();
}

/// (1) The fractional-delay table against the exact windowed sinc.
fn table_vs_exact() {
    println!("## table vs exact windowed sinc (max |error| over 1000 offsets, all taps)");
    for taps in [81usize, 352] {
        let k = FdKernel::new(taps);
        let mut worst = 0.0f64;
        for i in 0..1000 {
            let tau = 100.0 + i as f64 / 1000.0 + 1e-4;
            for t in 0..taps {
                let (idx, v) = k.tap(tau, t);
                worst = worst.max((v as f64 - exact(taps, idx as f64 - tau)).abs());
            }
        }
        println!("taps {taps}: {worst:.2e}");
    }
}

/// (2) Kernels of several lengths against an ideal (infinite) sinc delay.
fn kernel_vs_ideal() {
    println!(
        "\n## kernel vs ideal delay (fs 44.1 kHz, offset 0.5 sample): |H(f)| in dB and rel. L2 error of a unit impulse"
    );
    for taps in [32usize, 81, 160, 352] {
        let tau = 0.5;
        let mut row = String::new();
        for f in [1000.0, 5000.0, 10000.0, 15000.0, 18000.0, 20000.0] {
            let w = 2.0 * PI * f / 44100.0;
            let (mut re, mut im) = (0.0, 0.0);
            let lo = -(taps as i64);
            for i in lo..=taps as i64 {
                let v = exact(taps, i as f64 - tau);
                re += v * (w * i as f64).cos();
                im -= v * (w * i as f64).sin();
            }
            row += &format!(" {:.0} Hz {:+.3} dB |", f, 20.0 * (re.hypot(im)).log10());
        }
        // Error vs the ideal band-limited delay sinc(i − τ), summed over ±4000 samples.
        let (mut e, mut r) = (0.0, 0.0);
        for i in -4000i64..=4000 {
            let ideal = sinc(i as f64 - tau);
            let v = exact(taps, i as f64 - tau);
            e += (v - ideal).powi(2);
            r += ideal * ideal;
        }
        println!("taps {taps}:{row} rel L2 vs ideal {:.2e}", (e / r).sqrt());
    }
}

/// (3) The hybrid tail against the full ISM on the anchor case, per transition time.
fn hybrid_vs_full() {
    println!("\n## hybrid vs full ISM (anchor: 6x5x3 m, Sabine 0.5 s, 4 outward cardioids, 0.5 s)");
    let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.5, SPEED_OF_SOUND_M_S).unwrap();
    let src = Source::omni([1.5, 4.0, 1.2]);
    let pos = [
        [3.1, 2.6, 1.0],
        [2.9, 2.6, 1.0],
        [2.9, 2.4, 1.0],
        [3.1, 2.4, 1.0],
    ];
    let mics: Vec<Mic> = pos
        .iter()
        .zip([45.0f64, 135.0, 225.0, 315.0])
        .map(|(&p, a)| Mic::new(p, Directivity::CARDIOID, a.to_radians(), 0.0))
        .collect();
    for hpf in [HighPass::None, HighPass::AllenBerkley] {
        let base = RirOptions {
            high_pass: hpf,
            ..Default::default()
        };
        let full = compute_rir(&room, &src, &mics, &base).unwrap();
        for t in [0.03, 0.05, 0.08, 0.1, 0.2] {
            let mut stats = Vec::new();
            for seed in 0..4u64 {
                let hy = compute_rir(
                    &room,
                    &src,
                    &mics,
                    &RirOptions {
                        hybrid: Some(Hybrid {
                            transition_s: t,
                            seed,
                        }),
                        ..base
                    },
                )
                .unwrap();
                for (a, b) in full.rirs.iter().zip(&hy.rirs) {
                    let (da, db) = (
                        rt60::measure(&a.samples, 44100.0),
                        rt60::measure(&b.samples, 44100.0),
                    );
                    let ncc = {
                        let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
                        for (x, y) in a.samples.iter().zip(&b.samples) {
                            ab += *x as f64 * *y as f64;
                            aa += (*x as f64).powi(2);
                            bb += (*y as f64).powi(2);
                        }
                        ab / (aa * bb).sqrt()
                    };
                    stats.push((
                        ncc,
                        b.energy() / a.energy(),
                        db.t20_s - da.t20_s,
                        db.t30_s - da.t30_s,
                        db.edt_s - da.edt_s,
                    ));
                }
            }
            let n = stats.len() as f64;
            let mean =
                |f: fn(&(f64, f64, f64, f64, f64)) -> f64| stats.iter().map(f).sum::<f64>() / n;
            let maxabs = |f: fn(&(f64, f64, f64, f64, f64)) -> f64| {
                stats.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
            };
            println!(
                "hpf {hpf:?}, transition {t} s: NCC mean {:.4} | energy ratio mean {:.3} (max dev {:.3}) | ΔT20 mean {:+.3} s (max |.| {:.3}) | ΔT30 mean {:+.3} (max {:.3}) | ΔEDT mean {:+.3} (max {:.3})",
                mean(|s| s.0),
                mean(|s| s.1),
                maxabs(|s| s.1 - 1.0),
                mean(|s| s.2),
                maxabs(|s| s.2),
                mean(|s| s.3),
                maxabs(|s| s.3),
                mean(|s| s.4),
                maxabs(|s| s.4)
            );
        }
    }
}
