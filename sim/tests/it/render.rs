//! FFT convolution and event rendering against direct (time-domain) sums.

use sneak_sim::prelude::*;

fn direct(x: &[f32], h: &[f32]) -> Vec<f64> {
    let mut y = vec![0.0f64; x.len() + h.len() - 1];
    for (i, &a) in x.iter().enumerate() {
        for (j, &b) in h.iter().enumerate() {
            y[i + j] += a as f64 * b as f64;
        }
    }
    y
}

#[test]
fn fft_convolve_matches_direct_convolution() {
    for (n, m) in [(1, 1), (5, 300), (1000, 777), (4096, 33)] {
        let x: Vec<f32> = (0..n).map(|i| ((i * 7919) % 13) as f32 - 6.0).collect();
        let h: Vec<f32> = (0..m)
            .map(|i| ((i * 104729) % 17) as f32 * 0.1 - 0.8)
            .collect();
        let y = fft_convolve(&x, &h);
        let r = direct(&x, &h);
        assert_eq!(y.len(), r.len());
        let scale = r.iter().map(|v| v.abs()).fold(1e-9, f64::max);
        assert!(
            y.iter()
                .zip(&r)
                .all(|(a, b)| (*a as f64 - b).abs() < 1e-4 * scale),
            "{n}x{m}"
        );
    }
    assert!(fft_convolve(&[], &[1.0]).is_empty());
}

#[test]
fn render_events_overlap_adds_at_onsets() {
    let rir = |v: f32| Rir {
        fs_hz: 44100.0,
        samples: vec![v, 0.0, 0.5 * v],
        direct_delay_samples: 0.0,
    };
    let set = RirSet {
        fs_hz: 44100.0,
        rirs: vec![rir(1.0), rir(-2.0)],
    };
    let events = vec![
        Event {
            onset: 2,
            signal: vec![1.0, 1.0],
            rirs: set.clone(),
        },
        Event {
            onset: 3,
            signal: vec![2.0],
            rirs: set.clone(),
        },
        Event {
            onset: 9,
            signal: vec![1.0, 1.0, 1.0],
            rirs: set.clone(),
        }, // truncated at the end
    ];
    let out = render_events(&events, 2, 10).unwrap();
    let expect0 = [0.0, 0.0, 1.0, 3.0, 0.5, 1.5, 0.0, 0.0, 0.0, 1.0];
    for (a, b) in out[0].iter().zip(expect0) {
        assert!((a - b).abs() < 1e-5, "{:?}", out[0]);
    }
    assert!((out[1][3] + 6.0).abs() < 1e-5);
    let bad = vec![Event {
        onset: 0,
        signal: vec![1.0],
        rirs: RirSet {
            fs_hz: 44100.0,
            rirs: vec![rir(1.0)],
        },
    }];
    assert!(matches!(
        render_events(&bad, 2, 10),
        Err(SimError::Mismatch {
            expected: 2,
            actual: 1,
            ..
        })
    ));
}
