//! Compares the hybrid tail with the full ISM window by window (energy and mean):
//! `cargo run --release -p sneak-sim --example tail_debug`.
use sneak_sim::prelude::*;
fn main() {
    let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.5, 343.0).unwrap();
    let src = Source::omni([1.5, 4.0, 1.2]);
    for p in [1.0, 0.5] {
        let mics = [Mic::new([3.1, 2.6, 1.0], Directivity { p }, 0.7, 0.0)];
        let full = compute_rir(&room, &src, &mics, &RirOptions::default()).unwrap();
        let hy = compute_rir(
            &room,
            &src,
            &mics,
            &RirOptions {
                hybrid: Some(Hybrid {
                    transition_s: 0.05,
                    seed: 3,
                }),
                ..Default::default()
            },
        )
        .unwrap();
        for w in [(0.05, 0.1), (0.1, 0.2), (0.2, 0.3), (0.3, 0.5)] {
            let (a, b) = ((w.0 * 44100.0) as usize, (w.1 * 44100.0) as usize);
            let stat = |x: &[f32]| {
                let n = x.len() as f64;
                let m = x.iter().map(|&v| v as f64).sum::<f64>() / n;
                let e = x.iter().map(|&v| (v as f64).powi(2)).sum::<f64>() / n;
                (m, e)
            };
            let (mf, ef) = stat(&full.rirs[0].samples[a..b]);
            let (mh, eh) = stat(&hy.rirs[0].samples[a..b]);
            println!(
                "p {p} {w:?}: full mean {mf:.3e} energy {ef:.3e} var {:.3e} | hybrid mean {mh:.3e} energy {eh:.3e} var {:.3e}",
                ef - mf * mf,
                eh - mh * mh
            );
        }
    }
}
