//! Times the anchor case (6×5×3 m, Sabine RT60 0.5 s, four outward cardioids, 44.1 kHz,
//! RIR length = RT60) on rayon pools of 1 and 2 threads:
//! `cargo run --release -p sneak-sim --example anchor_timing [reps]`.

use sneak_sim::prelude::*;
use std::time::Instant;

/// CPU time (ms) used so far by all threads of this process (Linux schedstat, ns
/// resolution), so that timings on a shared, oversubscribed machine can be read as cost.
fn cpu_ms() -> f64 {
    let mut ns = 0u64;
    if let Ok(dir) = std::fs::read_dir("/proc/self/task") {
        for t in dir.flatten() {
            if let Ok(s) = std::fs::read_to_string(t.path().join("schedstat")) {
                ns += s
                    .split_whitespace()
                    .next()
                    .and_then(|v| v.parse::<u64>().ok())
                    .unwrap_or(0);
            }
        }
    }
    ns as f64 / 1e6
}

/// (median wall ms, min wall ms, mean CPU ms) over `reps` runs after one warm-up.
fn median_ms(reps: usize, mut f: impl FnMut()) -> (f64, f64, f64) {
    f();
    let c0 = cpu_ms();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let cpu = (cpu_ms() - c0) / reps as f64;
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0], cpu)
}

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.5, SPEED_OF_SOUND_M_S).unwrap();
    let mut bands_room = room.clone();
    bands_room.walls = [Absorption::Bands(Bands([0.10, 0.15, 0.20, 0.23, 0.26, 0.30, 0.35])); 6];
    let src = Source::omni([1.5, 4.0, 1.2]);
    let pos = [
        [3.1, 2.6, 1.0],
        [2.9, 2.6, 1.0],
        [2.9, 2.4, 1.0],
        [3.1, 2.4, 1.0],
    ];
    let az = [45.0f64, 135.0, 225.0, 315.0];
    let card: Vec<Mic> = pos
        .iter()
        .zip(az)
        .map(|(&p, a)| Mic::new(p, Directivity::CARDIOID, a.to_radians(), 0.0))
        .collect();
    let omni: Vec<Mic> = pos.iter().map(|&p| Mic::omni(p)).collect();
    let base = RirOptions {
        length_s: 0.5,
        ..Default::default()
    };
    let cases: Vec<(&str, &Room, &[Mic], RirOptions)> = vec![
        ("full ISM, cardioid, 81 taps", &room, &card, base),
        ("full ISM, omni, 81 taps", &room, &omni, base),
        (
            "full ISM, cardioid, 352 taps (rir-generator kernel)",
            &room,
            &card,
            RirOptions {
                fd_taps: 352,
                ..base
            },
        ),
        (
            "hybrid 0.1 s, cardioid",
            &room,
            &card,
            RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.1,
                    seed: 1,
                }),
                ..base
            },
        ),
        (
            "hybrid 0.05 s, cardioid",
            &room,
            &card,
            RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.05,
                    seed: 1,
                }),
                ..base
            },
        ),
        (
            "order 10, cardioid",
            &room,
            &card,
            RirOptions {
                max_order: Some(10),
                ..base
            },
        ),
        (
            "per-band walls, full ISM, cardioid",
            &bands_room,
            &card,
            base,
        ),
        (
            "per-band walls + air, hybrid 0.1 s, cardioid",
            &bands_room,
            &card,
            RirOptions {
                air_absorption: true,
                hybrid: Some(Hybrid {
                    transition_s: 0.1,
                    seed: 1,
                }),
                ..base
            },
        ),
    ];
    let only: Option<usize> = std::env::args().nth(2).and_then(|s| s.parse().ok());
    time_cases(&cases, &src, reps, only);
}

/// Times each case (or only case `only`) on pools of 1 and 2 threads, one line each.
fn time_cases(
    cases: &[(&str, &Room, &[Mic], RirOptions)],
    src: &Source,
    reps: usize,
    only: Option<usize>,
) {
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for (ci, (name, room, mics, opts)) in cases.iter().enumerate() {
            if only.is_some_and(|o| o != ci) {
                continue;
            }
            let mut ws = RirWorkspace::new();
            let mut out = RirSet {
                fs_hz: opts.fs_hz,
                rirs: Vec::new(),
            };
            let (med, min, cpu) = pool.install(|| {
                median_ms(reps, || {
                    compute_rir_into(&mut ws, room, src, mics, opts, &mut out).unwrap()
                })
            });
            println!(
                "{threads} thread(s) | {name} | median {med:.1} ms | min {min:.1} ms | CPU {cpu:.1} ms/set"
            );
        }
    }
}
