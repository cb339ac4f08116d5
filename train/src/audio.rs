//! Multichannel WAV input/output and the original's RMS normalisation.
//!
//! Audio is held channel-major: `Audio { channels: Vec<Vec<f32>> }`, every channel the same
//! length. Any hound-readable format is accepted (float32, PCM 8/16/24/32); PCM is scaled to
//! [-1, 1) by 2^(bits-1).

use crate::error::{Error, Result};
use std::path::Path;

/// The sample rate of the Robot Kidnapper layout, Hz.
pub const SAMPLE_RATE: u32 = 44_100;
/// Samples per clip (1.0 s at 44.1 kHz).
pub const CLIP_SAMPLES: usize = 44_100;
/// Target RMS of the original's `normalize` (0.02).
pub const TARGET_RMS: f32 = 0.02;
/// RMS floor of the original's `normalize` (1e-4).
pub const RMS_FLOOR: f32 = 1e-4;

/// Channel-major multichannel audio.
#[derive(Clone, Debug, PartialEq)]
pub struct Audio {
    /// One buffer per channel (mic), equal lengths.
    pub channels: Vec<Vec<f32>>,
    /// Sample rate, Hz.
    pub sample_rate: u32,
}

impl Audio {
    /// Number of channels.
    pub fn n_channels(&self) -> usize {
        self.channels.len()
    }
    /// Frames per channel.
    pub fn len(&self) -> usize {
        self.channels.first().map_or(0, Vec::len)
    }
    /// True when there are no frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Frames `[start, start + n)` of every channel, zero-padded past the end.
    pub fn window(&self, start: usize, n: usize) -> Audio {
        let channels = self
            .channels
            .iter()
            .map(|c| {
                let mut v = vec![0.0; n];
                if start < c.len() {
                    let end = (start + n).min(c.len());
                    v[..end - start].copy_from_slice(&c[start..end]);
                }
                v
            })
            .collect();
        Audio {
            channels,
            sample_rate: self.sample_rate,
        }
    }
}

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

fn wav_err(path: &Path) -> impl FnOnce(hound::Error) -> Error + '_ {
    move |source| Error::Wav {
        path: path.to_path_buf(),
        source,
    }
}

/// Header facts of a WAV file: (channels, sample rate, frames).
pub fn wav_info(path: &Path) -> Result<(usize, u32, usize)> {
    let r = hound::WavReader::open(path).map_err(wav_err(path))?;
    let s = r.spec();
    Ok((s.channels as usize, s.sample_rate, r.duration() as usize))
}

/// Reads frames `[start, start + frames)` (or to the end when `frames` is `None`) of a WAV file.
pub fn read_wav_range(path: &Path, start: usize, frames: Option<usize>) -> Result<Audio> {
    let mut r = hound::WavReader::open(path).map_err(wav_err(path))?;
    let spec = r.spec();
    let nch = spec.channels as usize;
    let total = r.duration() as usize;
    if nch == 0 {
        return Err(Error::WavShape {
            path: path.into(),
            what: "0 channels".into(),
        });
    }
    let start = start.min(total);
    let n = frames.unwrap_or(total - start).min(total - start);
    r.seek(start as u32).map_err(|e| Error::Io {
        path: path.into(),
        source: e,
    })?;
    // The frame count comes from the header: a corrupt one may claim 4 GB, so reserve at
    // most ~1 M frames up front and let the buffers grow with what is really read.
    let mut channels = vec![Vec::with_capacity(n.min(1 << 20)); nch];
    let count = n * nch;
    match spec.sample_format {
        hound::SampleFormat::Float => {
            for (i, s) in r.samples::<f32>().take(count).enumerate() {
                channels[i % nch].push(s.map_err(wav_err(path))?);
            }
        }
        hound::SampleFormat::Int => {
            let scale = 1.0 / (1u64 << (spec.bits_per_sample - 1)) as f32;
            for (i, s) in r.samples::<i32>().take(count).enumerate() {
                channels[i % nch].push(s.map_err(wav_err(path))? as f32 * scale);
            }
        }
    }
    for (c, ch) in channels.iter().enumerate() {
        if let Some(f) = ch.iter().position(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                path: path.into(),
                frame: start + f,
                channel: c,
                value: ch[f],
            });
        }
    }
    Ok(Audio {
        channels,
        sample_rate: spec.sample_rate,
    })
}

/// Reads a whole WAV file.
pub fn read_wav(path: &Path) -> Result<Audio> {
    read_wav_range(path, 0, None)
}

/// Writes float32 WAV (the layout's format).
pub fn write_wav(path: &Path, audio: &Audio) -> Result<()> {
    let spec = hound::WavSpec {
        channels: audio.n_channels() as u16,
        sample_rate: audio.sample_rate,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(path, spec).map_err(wav_err(path))?;
    for i in 0..audio.len() {
        for c in &audio.channels {
            w.write_sample(c[i]).map_err(wav_err(path))?;
        }
    }
    w.finalize().map_err(wav_err(path))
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

    #[test]
    fn wav_round_trip_and_range() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.wav");
        let a = Audio {
            channels: vec![(0..50).map(|i| i as f32).collect(), vec![-1.0; 50]],
            sample_rate: 44100,
        };
        write_wav(&p, &a).unwrap();
        assert_eq!(read_wav(&p).unwrap(), a);
        let r = read_wav_range(&p, 10, Some(5)).unwrap();
        assert_eq!(r.channels[0], vec![10.0, 11.0, 12.0, 13.0, 14.0]);
        assert_eq!(wav_info(&p).unwrap(), (2, 44100, 50));
    }

    #[test]
    fn a_non_finite_sample_is_named_with_its_file_frame_and_channel() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("nan.wav");
        let mut a = Audio {
            channels: vec![vec![0.1; 40], vec![0.2; 40]],
            sample_rate: 44100,
        };
        a.channels[1][17] = f32::NAN;
        write_wav(&p, &a).unwrap();
        let e = read_wav(&p).unwrap_err();
        assert!(
            matches!(
                e,
                Error::NonFinite {
                    frame: 17,
                    channel: 1,
                    ..
                }
            ),
            "{e}"
        );
        let msg = e.to_string();
        assert!(msg.contains("nan.wav") && msg.contains("frame 17"), "{msg}");
        // A range that starts past the bad sample reads fine; one that covers it does not.
        assert!(read_wav_range(&p, 18, None).is_ok());
        assert!(matches!(
            read_wav_range(&p, 10, Some(10)),
            Err(Error::NonFinite { frame: 17, .. })
        ));
        a.channels[1][17] = f32::INFINITY;
        write_wav(&p, &a).unwrap();
        assert!(matches!(read_wav(&p), Err(Error::NonFinite { .. })));
    }
}
