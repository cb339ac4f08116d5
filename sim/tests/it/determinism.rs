//! Results are bit-identical whatever the rayon thread count.

use crate::common::*;
use sneak_sim::prelude::*;

fn pool(n: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .unwrap()
}

fn bits(sets: &[RirSet]) -> Vec<u32> {
    sets.iter()
        .flat_map(|s| {
            s.rirs
                .iter()
                .flat_map(|r| r.samples.iter().map(|v| v.to_bits()))
        })
        .collect()
}

#[test]
fn compute_rir_is_identical_on_1_and_2_threads() {
    let mut bands_room = room();
    bands_room.walls[4] = Absorption::Bands(Bands([0.02, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5]));
    bands_room.occluders.push(Occluder::cuboid(
        [2.3, 3.2, 0.5],
        [0.3, 0.2, 0.5],
        0.3,
        Bands::splat(0.1),
    ));
    let cases = [
        (
            room(),
            RirOptions {
                length_s: 0.3,
                ..Default::default()
            },
        ),
        (
            room(),
            RirOptions {
                length_s: 0.3,
                random_ism: Some(RandomIsm {
                    max_displacement_m: 0.05,
                    seed: 9,
                }),
                hybrid: Some(Hybrid {
                    transition_s: 0.08,
                    seed: 4,
                }),
                ..Default::default()
            },
        ),
        (
            bands_room,
            RirOptions {
                length_s: 0.2,
                air_absorption: true,
                high_pass: HighPass::AllenBerkley,
                ..Default::default()
            },
        ),
    ];
    for (room, opts) in &cases {
        let run = || compute_rir(room, &Source::omni(SOURCE), &cardioid_mics(), opts).unwrap();
        let a = pool(1).install(run);
        let b = pool(2).install(run);
        assert!(bits(&[a]) == bits(&[b]));
    }
}

#[test]
fn batch_is_identical_on_1_and_2_threads_and_equals_single_calls() {
    let room = room();
    let mics = cardioid_mics();
    let sources: Vec<Source> = (0..6)
        .map(|i| Source::omni([0.5 + 0.8 * i as f64, 1.0 + 0.5 * i as f64, 1.5]))
        .collect();
    let jobs: Vec<RirJob> = sources
        .iter()
        .map(|&source| RirJob {
            room: &room,
            source,
            mics: &mics,
        })
        .collect();
    let opts = RirOptions {
        length_s: 0.15,
        ..Default::default()
    };
    let a = pool(1).install(|| compute_rir_batch(&jobs, &opts).unwrap());
    let b = pool(2).install(|| compute_rir_batch(&jobs, &opts).unwrap());
    assert!(bits(&a) == bits(&b));
    let single: Vec<RirSet> = sources
        .iter()
        .map(|s| compute_rir(&room, s, &mics, &opts).unwrap())
        .collect();
    assert!(bits(&a) == bits(&single));
}

#[test]
fn render_events_is_identical_on_1_and_2_threads() {
    let set = compute_rir(
        &room(),
        &Source::omni(SOURCE),
        &cardioid_mics(),
        &RirOptions {
            length_s: 0.1,
            ..Default::default()
        },
    )
    .unwrap();
    let events: Vec<Event> = (0..5)
        .map(|i| Event {
            onset: 1000 * i,
            signal: (0..700)
                .map(|k| ((k * (i + 3)) as f32 * 0.01).sin())
                .collect(),
            rirs: set.clone(),
        })
        .collect();
    let a = pool(1).install(|| render_events(&events, 4, 20000).unwrap());
    let b = pool(2).install(|| render_events(&events, 4, 20000).unwrap());
    assert!(a == b);
}
