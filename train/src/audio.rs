//! Multichannel audio and the original's RMS normalisation.
//!
//! Audio is held channel-major ([`Audio`]), every channel the same length. Reading and
//! writing WAV files is `sneak-format`'s (the one reader: float32 or PCM 8–32 bit, PCM scaled
//! to [-1, 1) by 2^(bits-1); errors name the file, frame and channel), re-exported here.

pub use sneak_format::wav::{
    Audio, SAMPLE_RATE, WavInfo, read_wav, read_wav_range, wav_info, write_wav,
};

/// Samples per clip (1.0 s at 44.1 kHz).
pub const CLIP_SAMPLES: usize = 44_100;
/// Target RMS of the original's `normalize` (0.02).
pub const TARGET_RMS: f32 = 0.02;
/// RMS floor of the original's `normalize` (1e-4).
pub const RMS_FLOOR: f32 = 1e-4;

/// Scales all channels by one gain so that the RMS over every sample of every channel is
/// [`TARGET_RMS`]; the RMS is floored at [`RMS_FLOOR`] (the original's `normalize`). One
/// shared gain keeps inter-channel level differences.
pub fn normalize_rms(channels: &mut [Vec<f32>]) {
    let (mut ss, mut n) = (0.0f64, 0usize);
    for c in channels.iter() {
        ss += c.iter().map(|&x| (x as f64) * (x as f64)).sum::<f64>();
        n += c.len();
    }
    if n == 0 {
        return;
    }
    let rms = ((ss / n as f64).sqrt() as f32).max(RMS_FLOOR);
    let g = TARGET_RMS / rms;
    for c in channels.iter_mut() {
        for x in c.iter_mut() {
            *x *= g;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_normalisation_uses_one_gain() {
        let mut ch = vec![vec![1.0; 100], vec![0.5; 100]];
        normalize_rms(&mut ch);
        let rms = ((ch[0][0].powi(2) + ch[1][0].powi(2)) / 2.0).sqrt();
        assert!((rms - 0.02).abs() < 1e-6);
        assert!((ch[0][0] / ch[1][0] - 2.0).abs() < 1e-5);
    }
}
