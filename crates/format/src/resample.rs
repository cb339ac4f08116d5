//! Sample-rate conversion of whole multichannel recordings, through rubato's FFT resampler:
//! the one wrapper (recorded noise in sneak-gen, recorded footsteps in sneak-footsteps).

use crate::error::{FormatError, Result};
use rubato::audioadapter_buffers::direct::SequentialSliceOfVecs;
use rubato::{Fft, FixedSync, Resampler};
use std::path::Path;

pub use crate::limits::{MAX_RATE_HZ, MIN_RATE_HZ};

/// Resamples `channels` (equal lengths) from `from_hz` to `to_hz`; a no-op copy when equal.
/// Both rates must lie in [`MIN_RATE_HZ`]..=[`MAX_RATE_HZ`].
///
/// Uses rubato's synchronous FFT resampler (fixed ratio, 1024-frame chunks, BlackmanHarris²
/// anti-aliasing) with its start-up delay trimmed, so sample 0 stays at t = 0; the output has
/// `ceil(len · to_hz / from_hz)` frames. `path` names the source in errors.
pub fn resample(
    channels: &[Vec<f32>],
    from_hz: u32,
    to_hz: u32,
    path: &Path,
) -> Result<Vec<Vec<f32>>> {
    if from_hz == to_hz {
        return Ok(channels.to_vec());
    }
    for (what, hz) in [("source", from_hz), ("target", to_hz)] {
        if !(MIN_RATE_HZ..=MAX_RATE_HZ).contains(&hz) {
            return Err(FormatError::Rate {
                path: path.to_path_buf(),
                what,
                hz,
            });
        }
    }
    let bad = |reason: String| FormatError::Resample {
        path: path.to_path_buf(),
        from_hz,
        to_hz,
        reason,
    };
    let n_ch = channels.len();
    let frames = channels.first().map_or(0, Vec::len);
    let mut rs = Fft::<f32>::new(
        from_hz as usize,
        to_hz as usize,
        1024,
        n_ch,
        FixedSync::Input,
    )
    .map_err(|e| bad(e.to_string()))?;
    let input = SequentialSliceOfVecs::new(channels, n_ch, frames)
        .map_err(|e| bad(format!("input: {e}")))?;
    let out_len = rs.process_all_needed_output_len(frames);
    let mut out = vec![vec![0.0f32; out_len]; n_ch];
    let (_, produced) = {
        let mut output = SequentialSliceOfVecs::new_mut(&mut out, n_ch, out_len)
            .map_err(|e| bad(format!("output: {e}")))?;
        rs.process_all_into_buffer(&input, &mut output, frames, None)
            .map_err(|e| bad(e.to_string()))?
    };
    for ch in out.iter_mut() {
        ch.truncate(produced);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by sneak-fuzz (wav target): an 8089-frame noise WAV whose header says 1 Hz was
    /// resampled to 44.1 kHz (356 M samples, 20 s) instead of refused.
    #[test]
    fn absurd_rates_are_refused_naming_the_file_and_the_rate() {
        let x = vec![vec![0.1f32; 8089]];
        for hz in [0, 1, 999, 768_001, u32::MAX] {
            let e = resample(&x, hz, 44_100, Path::new("noise/room.wav"))
                .unwrap_err()
                .to_string();
            assert!(
                e.contains("noise/room.wav") && e.contains(&format!("{hz} Hz")),
                "{e}"
            );
        }
        assert_eq!(resample(&x, 1_000, 1_000, Path::new("a.wav")).unwrap(), x);
    }

    #[test]
    fn a_tone_keeps_its_frequency_and_the_length_scales() {
        let f = 1000.0f64;
        let x: Vec<f32> = (0..48_000)
            .map(|i| (std::f64::consts::TAU * f * i as f64 / 48_000.0).sin() as f32)
            .collect();
        let y = resample(&[x], 48_000, 44_100, Path::new("tone")).unwrap();
        assert_eq!(y[0].len(), 44_100);
        // Compare with the ideal tone at 44.1 kHz away from the edges.
        let err: f64 = (2000..42_000)
            .map(|i| {
                let ideal = (std::f64::consts::TAU * f * i as f64 / 44_100.0).sin();
                (y[0][i] as f64 - ideal).powi(2)
            })
            .sum::<f64>()
            / 40_000.0;
        assert!(err.sqrt() < 0.01, "rms error {}", err.sqrt());
    }
}
