//! Criterion benchmarks on the anchor case (6×5×3 m, Sabine RT60 0.5 s, four outward
//! cardioids, 44.1 kHz, RIR length = RT60), grouped by stage:
//! `cargo bench -p sneak-sim --bench rir` (threads: `RAYON_NUM_THREADS`).

use criterion::{Criterion, criterion_group, criterion_main};
use sneak_sim::prelude::*;
use std::hint::black_box;

fn anchor() -> (Room, Source, Vec<Mic>) {
    let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.5, SPEED_OF_SOUND_M_S).unwrap();
    let pos = [
        [3.1, 2.6, 1.0],
        [2.9, 2.6, 1.0],
        [2.9, 2.4, 1.0],
        [3.1, 2.4, 1.0],
    ];
    let mics = pos
        .iter()
        .zip([45.0f64, 135.0, 225.0, 315.0])
        .map(|(&p, a)| Mic::new(p, Directivity::CARDIOID, a.to_radians(), 0.0))
        .collect();
    (room, Source::omni([1.5, 4.0, 1.2]), mics)
}

fn ism(c: &mut Criterion) {
    let (room, src, mics) = anchor();
    let mut bands = room.clone();
    bands.walls = [Absorption::Bands(Bands([0.10, 0.15, 0.20, 0.23, 0.26, 0.30, 0.35])); 6];
    let base = RirOptions {
        length_s: 0.5,
        ..Default::default()
    };
    let mut g = c.benchmark_group("compute_rir_4_cardioids");
    g.sample_size(20);
    let cases: [(&str, &Room, RirOptions); 5] = [
        ("full_ism_81taps", &room, base),
        (
            "order10",
            &room,
            RirOptions {
                max_order: Some(10),
                ..base
            },
        ),
        (
            "hybrid_0.1s",
            &room,
            RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.1,
                    seed: 1,
                }),
                ..base
            },
        ),
        (
            "bands_hybrid_0.1s_air",
            &bands,
            RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.1,
                    seed: 1,
                }),
                air_absorption: true,
                ..base
            },
        ),
        ("bands_full_ism", &bands, base),
    ];
    for (name, room, opts) in cases {
        let mut ws = RirWorkspace::new();
        let mut out = RirSet {
            fs_hz: opts.fs_hz,
            rirs: Vec::new(),
        };
        g.bench_function(name, |b| {
            b.iter(|| compute_rir_into(&mut ws, room, &src, &mics, &opts, &mut out).unwrap())
        });
    }
    g.finish();
}

fn convolve(c: &mut Criterion) {
    let (room, src, mics) = anchor();
    let set = compute_rir(&room, &src, &mics, &RirOptions::default()).unwrap();
    let signal: Vec<f32> = (0..44100)
        .map(|i| ((i * 7919 % 1000) as f32 / 500.0) - 1.0)
        .collect();
    let events = vec![Event {
        onset: 0,
        signal,
        rirs: set,
    }];
    c.bench_function("render_1s_x_4_rirs_22050", |b| {
        b.iter(|| black_box(render_events(&events, 4, 44100 + 22050).unwrap()))
    });
}

criterion_group!(benches, ism, convolve);
criterion_main!(benches);
