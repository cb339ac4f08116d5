//! Multichannel float WAV: one reader ([`read_wav`], [`read_wav_range`], [`wav_info`]) and one
//! encoder ([`wav_bytes_f32`], written atomically by [`write_wav`]).
//!
//! Audio is held channel-major ([`Audio`]), every channel the same length. Any hound-readable
//! format is read (float32, PCM 8–32 bit; PCM is scaled to [-1, 1) by 2^(bits−1)); the layout
//! writes 32-bit float, 44.1 kHz, one channel per mic. Every sample read must be finite and
//! within ±[`MAX_ABS_SAMPLE`]; errors name the file, frame and channel.

use crate::atomic::write_atomic;
use crate::error::{FormatError, Result};
use std::io::Read;
use std::path::Path;

/// The sample rate of the Robot Kidnapper layout, Hz.
pub const SAMPLE_RATE: u32 = 44_100;

pub use crate::limits::MAX_ABS_SAMPLE;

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
    /// Frames (samples per channel).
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

/// Header facts of a WAV file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WavInfo {
    /// Channels.
    pub channels: usize,
    /// Sample rate, Hz.
    pub sample_rate: u32,
    /// Frames (samples per channel), as the header says.
    pub frames: usize,
}

/// Reads the header of a WAV file.
pub fn wav_info(path: &Path) -> Result<WavInfo> {
    let r = hound::WavReader::open(path).map_err(|e| FormatError::wav(path, e))?;
    let s = r.spec();
    Ok(WavInfo {
        channels: s.channels as usize,
        sample_rate: s.sample_rate,
        frames: r.duration() as usize,
    })
}

/// Reads a whole WAV file; a file without samples is refused ([`FormatError::EmptyWav`]).
pub fn read_wav(path: &Path) -> Result<Audio> {
    let a = read_wav_range(path, 0, None)?;
    if a.is_empty() {
        return Err(FormatError::EmptyWav {
            path: path.to_path_buf(),
        });
    }
    Ok(a)
}

/// Reads frames `[start, start + frames)` (or to the end when `frames` is `None`) of a WAV
/// file; ranges are cut at the file's end (the result may be empty).
///
/// Errors name the file: missing, corrupt or truncated ([`FormatError::Wav`]), no channels
/// ([`FormatError::WavShape`]), a sample NaN/inf ([`FormatError::NonFinite`]) or beyond
/// ±[`MAX_ABS_SAMPLE`] ([`FormatError::OutOfRange`]), with its frame and channel.
pub fn read_wav_range(path: &Path, start: usize, frames: Option<usize>) -> Result<Audio> {
    let wav_err = |e| FormatError::wav(path, e);
    let mut r = hound::WavReader::open(path).map_err(wav_err)?;
    let spec = r.spec();
    let nch = spec.channels as usize;
    let total = r.duration() as usize;
    if nch == 0 {
        return Err(FormatError::WavShape {
            path: path.into(),
            what: "0 channels".into(),
        });
    }
    let start = start.min(total);
    let n = frames.unwrap_or(total - start).min(total - start);
    r.seek(start as u32).map_err(|e| FormatError::io(path, e))?;
    // The frame count comes from the header: a corrupt one may claim 4 GB, so reserve at
    // most ~1 M frames up front and let the buffers grow with what is really read.
    let mut channels = vec![Vec::with_capacity(n.min(1 << 20)); nch];
    let count = n * nch;
    // A sample that is no audio: not finite, or beyond the format's full scale.
    let checked = |v: f32, frame: usize, channel: usize| -> Result<()> {
        if !v.is_finite() {
            return Err(FormatError::NonFinite {
                path: path.into(),
                frame,
                channel,
                value: v,
            });
        }
        if v.abs() > MAX_ABS_SAMPLE {
            return Err(FormatError::OutOfRange {
                path: path.into(),
                frame,
                channel,
                value: v,
            });
        }
        Ok(())
    };
    let mut push = |i: usize, v: f32| -> Result<()> {
        let (frame, channel) = (start + i / nch, i % nch);
        checked(v, frame, channel)?;
        channels[channel].push(v);
        Ok(())
    };
    match (spec.sample_format, spec.bits_per_sample) {
        // The two formats sneak reads by the gigabyte (the clips' float32, the compact form's
        // 16 bits) in one read of the range's bytes, not a reader call per sample; the same
        // numbers and errors (a short file fails as hound's reader would, unexpected end).
        (hound::SampleFormat::Float, 32) | (hound::SampleFormat::Int, 16) => {
            let width = spec.bits_per_sample as usize / 8;
            let mut bytes = Vec::with_capacity((count * width).min(64 << 20));
            let mut data = r.into_inner();
            (&mut data)
                .take((count * width) as u64)
                .read_to_end(&mut bytes)
                .map_err(|e| FormatError::io(path, e))?;
            if bytes.len() < count * width {
                let eof = std::io::Error::from(std::io::ErrorKind::UnexpectedEof);
                return Err(wav_err(hound::Error::IoError(eof)));
            }
            let scale = 1.0 / 32768.0f32;
            for (f, frame) in bytes.chunks_exact(width * nch).enumerate() {
                for (c, b) in frame.chunks_exact(width).enumerate() {
                    let v = match width {
                        4 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                        _ => i16::from_le_bytes([b[0], b[1]]) as i32 as f32 * scale,
                    };
                    checked(v, start + f, c)?;
                    channels[c].push(v);
                }
            }
        }
        (hound::SampleFormat::Float, _) => {
            for (i, s) in r.samples::<f32>().take(count).enumerate() {
                push(i, s.map_err(wav_err)?)?;
            }
        }
        (hound::SampleFormat::Int, _) => {
            let scale = 1.0 / (1u64 << (spec.bits_per_sample.clamp(1, 32) - 1)) as f32;
            for (i, s) in r.samples::<i32>().take(count).enumerate() {
                push(i, s.map_err(wav_err)? as f32 * scale)?;
            }
        }
    }
    Ok(Audio {
        channels,
        sample_rate: spec.sample_rate,
    })
}

/// Writes `audio` as a 32-bit float WAV file (the layout's format), atomically.
pub fn write_wav(path: &Path, audio: &Audio) -> Result<()> {
    let bytes = wav_bytes_f32(&audio.channels, audio.sample_rate).map_err(|e| match e {
        FormatError::WavShape { what, .. } => FormatError::WavShape {
            path: path.into(),
            what,
        },
        e => e,
    })?;
    write_atomic(path, &bytes)
}

/// Encodes `channels` (equal lengths, one `Vec` per channel) as a 32-bit float WAV file.
///
/// The bytes are what `hound` writes: a canonical 44-byte-header-plus-extension WAV with
/// interleaved little-endian IEEE floats, which soundfile (the original code's reader) loads
/// as float32.
pub fn wav_bytes_f32(channels: &[Vec<f32>], fs_hz: u32) -> Result<Vec<u8>> {
    let n_ch = channels.len();
    let n = channels.first().map_or(0, Vec::len);
    if n_ch == 0 || channels.iter().any(|c| c.len() != n) {
        return Err(encode_err(format!(
            "cannot encode a WAV of {n_ch} channels with lengths {:?}",
            channels.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    let mut bytes = wav_header_f32(n_ch, n, fs_hz)?;
    bytes.extend_from_slice(&interleave_f32_le(channels));
    Ok(bytes)
}

fn encode_err(what: String) -> FormatError {
    FormatError::WavShape {
        path: "<encoder>".into(),
        what,
    }
}

/// The header of a 32-bit float WAV of `n_ch` channels × `frames` frames: the bytes
/// `hound` writes before the samples. (hound writes an empty file's header — whatever
/// chunks float data needs, ending in `data` + size — and the two sizes are patched; its
/// per-sample writer costs ~3 ns a sample, a third of the dataset's write path.)
pub fn wav_header_f32(n_ch: usize, frames: usize, fs_hz: u32) -> Result<Vec<u8>> {
    if n_ch == 0 || n_ch > u16::MAX as usize {
        return Err(encode_err(format!(
            "cannot encode a WAV of {n_ch} channels"
        )));
    }
    let spec = hound::WavSpec {
        channels: n_ch as u16,
        sample_rate: fs_hz,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let err = |e: hound::Error| encode_err(format!("WAV encoder: {e}"));
    let mut cursor = std::io::Cursor::new(Vec::with_capacity(80));
    hound::WavWriter::new(&mut cursor, spec)
        .map_err(err)?
        .finalize()
        .map_err(err)?;
    let mut h = cursor.into_inner();
    let len = h.len();
    let data_bytes = frames * n_ch * 4;
    if len < 12 || &h[len - 8..len - 4] != b"data" || len + data_bytes > u32::MAX as usize {
        return Err(encode_err(format!(
            "cannot encode a WAV of {n_ch} channels × {frames} frames (header {len} bytes)"
        )));
    }
    h[len - 4..].copy_from_slice(&(data_bytes as u32).to_le_bytes());
    let riff = (len + data_bytes - 8) as u32;
    h[4..8].copy_from_slice(&riff.to_le_bytes());
    Ok(h)
}

/// Interleaves equal-length channels as little-endian f32 bytes (frame-major), the data
/// chunk of a float WAV. A frame range `a..b` of the result is `[a·4·n_ch, b·4·n_ch)`.
pub fn interleave_f32_le(channels: &[Vec<f32>]) -> Vec<u8> {
    let n_ch = channels.len();
    let n = channels.iter().map(Vec::len).min().unwrap_or(0);
    let mut out = vec![0u8; n * n_ch * 4];
    for (i, frame) in out.chunks_exact_mut(n_ch * 4).enumerate() {
        for (ch, b) in channels.iter().zip(frame.chunks_exact_mut(4)) {
            b.copy_from_slice(&ch[i].to_le_bytes());
        }
    }
    out
}

#[cfg(test)]
#[path = "wav_tests.rs"]
mod tests;
