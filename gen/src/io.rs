//! Files that appear whole or not at all, and multichannel WAV reading and writing.
//!
//! Every file the generator writes goes to a temporary name in the same folder and is then
//! renamed over its final name: a rename within one file system is atomic, so a reader (or a
//! resumed run) never sees half a file, whatever moment the process was killed at.

use crate::error::{GenError, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written: `.<name>.partial` beside it.
///
/// Leftovers with this suffix are what a killed run leaves behind; `--resume` ignores and
/// overwrites them.
pub fn partial_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Writes `bytes` to `path` atomically (temporary file, fsync-free rename).
///
/// Creates the parent folder if needed. Errors name the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_parts(path, &[bytes])
}

/// [`write_atomic`] of the concatenation of `parts` (no copy into one buffer).
pub fn write_atomic_parts(path: &Path, parts: &[&[u8]]) -> Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(|e| GenError::io(parent, e))?;
    }
    let tmp = partial_name(path);
    let mut f = fs::File::create(&tmp).map_err(|e| GenError::io(&tmp, e))?;
    for part in parts {
        if let Err(e) = f.write_all(part) {
            // A full disk or a size limit: leave no partial file behind.
            drop(f);
            let _ = fs::remove_file(&tmp);
            return Err(GenError::io(path, e));
        }
    }
    drop(f);
    fs::rename(&tmp, path).map_err(|e| GenError::io(path, e))
}

/// Encodes `channels` (equal lengths, one `Vec` per channel) as a 32-bit float WAV file.
///
/// The bytes are what `hound` writes: a canonical 44-byte-header-plus-extension WAV with
/// interleaved little-endian IEEE floats, which soundfile (the original code's reader) loads as float32.
pub fn wav_bytes_f32(channels: &[Vec<f32>], fs_hz: u32) -> Result<Vec<u8>> {
    let n_ch = channels.len();
    let n = channels.first().map_or(0, Vec::len);
    if n_ch == 0 || channels.iter().any(|c| c.len() != n) {
        return Err(GenError::Invalid(format!(
            "cannot encode a WAV of {n_ch} channels with lengths {:?}",
            channels.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    let mut bytes = wav_header_f32(n_ch, n, fs_hz)?;
    bytes.extend_from_slice(&interleave_f32_le(channels));
    Ok(bytes)
}

/// The header of a 32-bit float WAV of `n_ch` channels × `frames` frames: the bytes
/// `hound` writes before the samples. (hound writes an empty file's header — whatever
/// chunks float data needs, ending in `data` + size — and the two sizes are patched; its
/// per-sample writer costs ~3 ns a sample, a third of the dataset's write path.)
pub fn wav_header_f32(n_ch: usize, frames: usize, fs_hz: u32) -> Result<Vec<u8>> {
    if n_ch == 0 || n_ch > u16::MAX as usize {
        return Err(GenError::Invalid(format!(
            "cannot encode a WAV of {n_ch} channels"
        )));
    }
    let spec = hound::WavSpec {
        channels: n_ch as u16,
        sample_rate: fs_hz,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let err = |e: hound::Error| GenError::Invalid(format!("WAV encoder: {e}"));
    let mut cursor = std::io::Cursor::new(Vec::with_capacity(80));
    hound::WavWriter::new(&mut cursor, spec)
        .map_err(err)?
        .finalize()
        .map_err(err)?;
    let mut h = cursor.into_inner();
    let len = h.len();
    let data_bytes = frames * n_ch * 4;
    if len < 12 || &h[len - 8..len - 4] != b"data" || len + data_bytes > u32::MAX as usize {
        return Err(GenError::Invalid(format!(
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

/// A multichannel recording read from disk, de-interleaved, as float samples in [-1, 1].
#[derive(Clone, Debug)]
pub struct Audio {
    /// Sample rate (Hz).
    pub fs_hz: u32,
    /// One `Vec` per channel, all the same length.
    pub channels: Vec<Vec<f32>>,
}

impl Audio {
    /// Number of frames (samples per channel).
    pub fn frames(&self) -> usize {
        self.channels.first().map_or(0, Vec::len)
    }
}

/// Largest accepted |sample| in a WAV file read by [`read_wav`]: 10⁴ (80 dB above full scale).
/// Larger values are not audio (a corrupt or mis-scaled float file) and overflow the
/// resampler's FFT to NaN.
pub const MAX_ABS_SAMPLE: f32 = 1e4;

/// Reads any PCM (8–32 bit) or float WAV file into de-interleaved float channels.
///
/// Errors name the file: missing, unreadable, corrupt or empty, or holding a sample that is
/// NaN/inf or beyond ±[`MAX_ABS_SAMPLE`].
pub fn read_wav(path: &Path) -> Result<Audio> {
    let reader = hound::WavReader::open(path).map_err(|e| GenError::BadWav {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let spec = reader.spec();
    let n_ch = spec.channels as usize;
    let bad = |e: hound::Error| GenError::BadWav {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let interleaved: Vec<f32> = match spec.sample_format {
        hound::SampleFormat::Float => reader
            .into_samples::<f32>()
            .collect::<std::result::Result<_, _>>()
            .map_err(bad)?,
        hound::SampleFormat::Int => {
            let scale = 1.0 / (1u64 << (spec.bits_per_sample.saturating_sub(1))) as f32;
            reader
                .into_samples::<i32>()
                .map(|s| s.map(|v| v as f32 * scale))
                .collect::<std::result::Result<_, _>>()
                .map_err(bad)?
        }
    };
    if n_ch == 0 || interleaved.is_empty() {
        return Err(GenError::BadWav {
            path: path.to_path_buf(),
            reason: "the file holds no samples".into(),
        });
    }
    if let Some(i) = interleaved
        .iter()
        .position(|v| v.is_finite() && v.abs() > MAX_ABS_SAMPLE)
    {
        return Err(GenError::BadWav {
            path: path.to_path_buf(),
            reason: format!(
                "sample {} of channel {} is {:e}: beyond ±{MAX_ABS_SAMPLE:e} (full scale is 1), \
                 the file is corrupt or mis-scaled",
                i / n_ch,
                i % n_ch,
                interleaved[i]
            ),
        });
    }
    if let Some(i) = interleaved.iter().position(|v| !v.is_finite()) {
        return Err(GenError::BadWav {
            path: path.to_path_buf(),
            reason: format!(
                "the sample at frame {}, channel {} is {}: audio must be finite",
                i / n_ch,
                i % n_ch,
                interleaved[i]
            ),
        });
    }
    let frames = interleaved.len() / n_ch;
    let mut channels = vec![Vec::with_capacity(frames); n_ch];
    for frame in interleaved.chunks_exact(n_ch) {
        for (c, &v) in channels.iter_mut().zip(frame) {
            c.push(v);
        }
    }
    Ok(Audio {
        fs_hz: spec.sample_rate,
        channels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wav_round_trip_is_exact_and_atomic_write_leaves_no_partial() {
        let dir = tempfile::tempdir().unwrap();
        let chans = vec![vec![0.25f32, -0.5, 0.125], vec![1.0, 0.0, -1.0]];
        let path = dir.path().join("a").join("audio.wav");
        write_atomic(&path, &wav_bytes_f32(&chans, 44_100).unwrap()).unwrap();
        assert!(!partial_name(&path).exists());
        let back = read_wav(&path).unwrap();
        assert_eq!(back.fs_hz, 44_100);
        assert_eq!(back.channels, chans);
    }

    #[test]
    fn bulk_encoding_equals_houndss_sample_writer_byte_for_byte() {
        let chans: Vec<Vec<f32>> = (0..4)
            .map(|c| (0..1001).map(|i| (i * 7 + c) as f32 * 1e-3 - 0.5).collect())
            .collect();
        let spec = hound::WavSpec {
            channels: 4,
            sample_rate: 44_100,
            bits_per_sample: 32,
            sample_format: hound::SampleFormat::Float,
        };
        let mut cursor = std::io::Cursor::new(Vec::new());
        let mut w = hound::WavWriter::new(&mut cursor, spec).unwrap();
        for i in 0..1001 {
            for ch in &chans {
                w.write_sample(ch[i]).unwrap();
            }
        }
        w.finalize().unwrap();
        assert!(cursor.into_inner() == wav_bytes_f32(&chans, 44_100).unwrap());
    }

    #[test]
    fn a_non_finite_sample_names_the_file_frame_and_channel() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("noise.wav");
        let mut ch = vec![vec![0.1f32; 20], vec![0.2f32; 20]];
        ch[0][7] = f32::NEG_INFINITY;
        write_atomic(&p, &wav_bytes_f32(&ch, 48_000).unwrap()).unwrap();
        let e = read_wav(&p).unwrap_err().to_string();
        assert!(
            e.contains("noise.wav") && e.contains("frame 7, channel 0") && e.contains("inf"),
            "{e}"
        );
    }

    /// Found by sneak-fuzz (wav target, seed 7, input 343): a float WAV holding 3.4e38
    /// (finite) reached rubato, whose FFT overflowed to NaN and panicked.
    #[test]
    fn a_sample_far_beyond_full_scale_is_refused_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("loud.wav");
        for v in [f32::MAX, -1e30, 1.0001e4] {
            write_atomic(&path, &wav_bytes_f32(&[vec![0.1, v, 0.2]], 22_050).unwrap()).unwrap();
            let err = read_wav(&path).unwrap_err().to_string();
            assert!(
                err.contains("loud.wav") && err.contains("sample 1 of channel 0"),
                "{err}"
            );
        }
        write_atomic(
            &path,
            &wav_bytes_f32(&[vec![0.1, 1e4, -2.0]], 22_050).unwrap(),
        )
        .unwrap();
        assert!(read_wav(&path).is_ok());
    }

    #[test]
    fn corrupt_wav_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("noise.wav");
        fs::write(&path, b"RIFF nonsense").unwrap();
        let err = read_wav(&path).unwrap_err().to_string();
        assert!(err.contains("noise.wav"), "{err}");
    }
}
