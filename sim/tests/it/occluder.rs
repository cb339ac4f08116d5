//! Occluders: a mic behind a box hears a weaker direct path; one in the open does not.

use crate::common::*;
use sneak_sim::prelude::*;

fn setup() -> (Room, Source, [Mic; 2]) {
    let mut room = room();
    // A 0.6 × 0.6 × 1.8 m box between the source (x = 1) and the first mic (x = 4), yawed 20°.
    room.occluders.push(Occluder::cuboid(
        [2.5, 2.5, 0.9],
        [0.3, 0.3, 0.9],
        20f64.to_radians(),
        Bands::splat(0.01),
    ));
    let src = Source::omni([1.0, 2.5, 1.2]);
    let behind = Mic::omni([4.0, 2.5, 1.2]);
    let open = Mic::omni([4.0, 4.2, 1.2]);
    (room, src, [behind, open])
}

/// Peak |h| within ±3 samples of the direct arrival.
fn direct_peak(r: &Rir) -> f64 {
    let d = r.direct_delay_samples.round() as usize;
    r.samples[d - 3..=d + 3]
        .iter()
        .map(|v| v.abs() as f64)
        .fold(0.0, f64::max)
}

#[test]
fn mic_behind_a_box_hears_a_weaker_direct_path() {
    let (room, src, mics) = setup();
    let o = RirOptions {
        length_s: 0.1,
        ..Default::default()
    };
    let with = compute_rir(&room, &src, &mics, &o).unwrap();
    let without = compute_rir(
        &Room {
            occluders: vec![],
            ..room.clone()
        },
        &src,
        &mics,
        &o,
    )
    .unwrap();
    let behind = direct_peak(&with.rirs[0]) / direct_peak(&without.rirs[0]);
    let open = direct_peak(&with.rirs[1]) / direct_peak(&without.rirs[1]);
    println!("direct path: behind {behind:.4}, open {open:.4}");
    // τ = 0.01 → amplitude × 0.1.
    assert!((behind - 0.1).abs() < 0.01, "{behind}");
    assert!((open - 1.0).abs() < 1e-6, "{open}");
}

#[test]
fn first_order_reflections_through_the_box_are_attenuated() {
    // Source and mic on either side of the box at the same height: the floor and ceiling
    // reflections pass over/under... the floor bounce at x = 2.5 hits the box (it stands on
    // the floor), the ceiling bounce passes above it (the box is 1.8 m tall, the room 3 m).
    let (room, src, mics) = setup();
    let o = RirOptions {
        length_s: 0.1,
        max_order: Some(1),
        ..Default::default()
    };
    let with = compute_rir(&room, &src, &mics[..1], &o).unwrap();
    let without = compute_rir(
        &Room {
            occluders: vec![],
            ..room.clone()
        },
        &src,
        &mics[..1],
        &o,
    )
    .unwrap();
    let at = |r: &Rir, d: f64| {
        let i = (d * 44100.0 / 343.0).round() as usize;
        r.samples[i - 2..=i + 2]
            .iter()
            .map(|v| v.abs() as f64)
            .fold(0.0, f64::max)
    };
    let floor = ((3.0f64).powi(2) + (2.4f64).powi(2)).sqrt();
    let ceiling = ((3.0f64).powi(2) + (3.6f64).powi(2)).sqrt();
    let (f, c) = (
        at(&with.rirs[0], floor) / at(&without.rirs[0], floor),
        at(&with.rirs[0], ceiling) / at(&without.rirs[0], ceiling),
    );
    println!("floor {f:.3}, ceiling {c:.3}");
    assert!(f < 0.2 && (c - 1.0).abs() < 1e-3);
}

#[test]
fn per_band_transmission_uses_the_band_render() {
    let (mut room, src, mics) = setup();
    room.occluders[0].transmission = Bands([0.3, 0.2, 0.1, 0.05, 0.02, 0.01, 0.01]);
    let o = RirOptions {
        length_s: 0.1,
        ..Default::default()
    };
    let set = compute_rir(&room, &src, &mics, &o).unwrap();
    let open = compute_rir(
        &Room {
            occluders: vec![],
            ..room.clone()
        },
        &src,
        &mics,
        &o,
    )
    .unwrap();
    assert!(direct_peak(&set.rirs[0]) < 0.5 * direct_peak(&open.rirs[0]));
    assert!((direct_peak(&set.rirs[1]) / direct_peak(&open.rirs[1]) - 1.0).abs() < 1e-3);
}

#[test]
fn points_inside_an_occluder_are_rejected() {
    let (room, src, _) = setup();
    let err = compute_rir(
        &room,
        &src,
        &[Mic::omni([2.5, 2.5, 1.0])],
        &RirOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, SimError::InsideOccluder { field, occluder: 0, .. } if field == "mics[0].position_m"),
        "{err}"
    );
    let err = compute_rir(
        &room,
        &Source::omni([2.5, 2.6, 0.5]),
        &[Mic::omni([4.0, 2.5, 1.0])],
        &RirOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&err, SimError::InsideOccluder { field, .. } if field == "source.position_m"),
        "{err}"
    );
}
