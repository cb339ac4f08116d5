//! The recorder's resolution ([`SampleFormat`]): the grid every generated sample is rounded to,
//! and the WAV encoding of the compact form ([`wav_bytes`]).
//!
//! A 16-bit recorder delivers `k / 32768` for integer `k ∈ [−32768, 32767]`; reading its file
//! back as float (soundfile, hound, [`crate::wav::read_wav`]) gives exactly that value, since
//! `2^−15` is a power of two. So a generated recording rounded to the grid
//! ([`SampleFormat::quantize`]) is the same numbers whether stored as a float32 clip (the
//! Robot Kidnapper layout) or as a 16-bit recording (the compact form): features computed from
//! either are equal, bit for bit.

use crate::error::{FormatError, Result};
use serde::{Deserialize, Serialize};

/// How finely samples are resolved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SampleFormat {
    /// 32-bit float, no rounding (values beyond ±1 kept).
    Float32,
    /// 16-bit PCM: steps of 2^−15 (−96 dBFS), saturating at [−1, 1 − 2^−15].
    #[default]
    Pcm16,
    /// 24-bit PCM: steps of 2^−23, saturating at [−1, 1 − 2^−23].
    Pcm24,
}

impl SampleFormat {
    /// Every format, in the order `--help` lists them.
    pub const ALL: [SampleFormat; 3] = [
        SampleFormat::Float32,
        SampleFormat::Pcm16,
        SampleFormat::Pcm24,
    ];

    /// The name in configs (`float32`, `pcm16`, `pcm24`).
    pub fn name(self) -> &'static str {
        match self {
            SampleFormat::Float32 => "float32",
            SampleFormat::Pcm16 => "pcm16",
            SampleFormat::Pcm24 => "pcm24",
        }
    }

    /// Bits per stored sample.
    pub fn bits(self) -> u16 {
        match self {
            SampleFormat::Float32 => 32,
            SampleFormat::Pcm16 => 16,
            SampleFormat::Pcm24 => 24,
        }
    }

    /// Integer full scale 2^(bits−1) of a PCM format (None for float).
    fn full_scale(self) -> Option<f64> {
        match self {
            SampleFormat::Float32 => None,
            pcm => Some((1u64 << (pcm.bits() - 1)) as f64),
        }
    }

    /// Rounds `x` to the format's grid (nearest step, saturating at full scale); returns how
    /// many samples saturated. A no-op for float.
    pub fn quantize(self, x: &mut [f32]) -> usize {
        let Some(fs) = self.full_scale() else {
            return 0;
        };
        // Full scale is a power of two, so multiplying by its reciprocal is exact: the same
        // numbers as dividing, without a division per sample.
        let step = 1.0 / fs;
        let mut clipped = 0;
        for v in x.iter_mut() {
            // Half away from zero, as f64::round, without its libm call (a cast truncates;
            // it saturates, and the clamp below catches that).
            let y = *v as f64 * fs;
            let k = (y + 0.5f64.copysign(y)) as i64 as f64;
            let k = if k > fs - 1.0 {
                clipped += 1;
                fs - 1.0
            } else if k < -fs {
                clipped += 1;
                -fs
            } else {
                k
            };
            // `+ 0.0` makes every zero +0.0: LLVM may turn the cast round trip above into a
            // truncation, which keeps a negative input's sign (−0.0), depending on how the
            // caller was inlined — and the file's bytes then on where it was compiled.
            *v = (k * step) as f32 + 0.0;
        }
        clipped
    }
}

impl std::fmt::Display for SampleFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Encodes `channels` (equal lengths) as a WAV file in `format`. Float32 is
/// [`crate::wav::wav_bytes_f32`]; PCM samples are `round(x · 2^(bits−1))`, so on-grid input
/// ([`SampleFormat::quantize`]) is stored exactly. Errors on unequal channel lengths or
/// off-range PCM input (a caller that skipped quantising).
pub fn wav_bytes(channels: &[Vec<f32>], fs_hz: u32, format: SampleFormat) -> Result<Vec<u8>> {
    let Some(fs) = format.full_scale() else {
        return crate::wav::wav_bytes_f32(channels, fs_hz);
    };
    let n_ch = channels.len();
    let n = channels.first().map_or(0, Vec::len);
    let shape_err = |what: String| FormatError::WavShape {
        path: "<encoder>".into(),
        what,
    };
    if n_ch == 0 || n_ch > u16::MAX as usize || channels.iter().any(|c| c.len() != n) {
        return Err(shape_err(format!(
            "cannot encode a WAV of {n_ch} channels with lengths {:?}",
            channels.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    let spec = hound::WavSpec {
        channels: n_ch as u16,
        sample_rate: fs_hz,
        bits_per_sample: format.bits(),
        sample_format: hound::SampleFormat::Int,
    };
    let err = |e: hound::Error| shape_err(format!("WAV encoder: {e}"));
    let mut cursor = std::io::Cursor::new(Vec::with_capacity(64 + n * n_ch * 3));
    {
        let mut w = hound::WavWriter::new(&mut cursor, spec).map_err(err)?;
        for i in 0..n {
            for (c, ch) in channels.iter().enumerate() {
                let k = (ch[i] as f64 * fs).round();
                if !(k >= -fs && k < fs) {
                    return Err(shape_err(format!(
                        "sample {} at frame {i}, channel {c} is outside {format}'s range [-1, 1)",
                        ch[i]
                    )));
                }
                w.write_sample(k as i32).map_err(err)?;
            }
        }
        w.finalize().map_err(err)?;
    }
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantizing_gives_positive_zeros_only() {
        // Inputs that round to zero from below give +0.0, not −0.0 (the bytes of a file must
        // not depend on the sign an optimisation left on a zero).
        let mut x = vec![-1e-9f32, -0.0, 1e-9, -0.4 / 32768.0];
        assert_eq!(SampleFormat::Pcm16.quantize(&mut x), 0);
        assert!(x.iter().all(|v| v.to_bits() == 0), "{x:?}");
    }

    /// The grid step is taken as full scale's reciprocal: bit-equal to dividing by full scale
    /// (a power of two) for samples across the whole range, saturating ones included.
    #[test]
    fn quantizing_multiplies_by_the_exact_step() {
        for fmt in [SampleFormat::Pcm16, SampleFormat::Pcm24] {
            let fs = fmt.full_scale().unwrap();
            let mut x: Vec<f32> = (0..20_000)
                .map(|i| ((i as f32 * 0.618_034).fract() - 0.5) * 2.2)
                .collect();
            let want: Vec<f32> = x
                .iter()
                .map(|&v| {
                    let y = v as f64 * fs;
                    let k = ((y + 0.5f64.copysign(y)) as i64 as f64).clamp(-fs, fs - 1.0);
                    (k / fs) as f32 + 0.0
                })
                .collect();
            fmt.quantize(&mut x);
            assert!(x.iter().zip(&want).all(|(a, b)| a.to_bits() == b.to_bits()));
        }
    }

    #[test]
    fn quantized_samples_survive_a_pcm_round_trip_exactly() {
        let dir = tempfile::tempdir().unwrap();
        for fmt in SampleFormat::ALL {
            let mut ch: Vec<Vec<f32>> = (0..3)
                .map(|c| {
                    (0..500)
                        .map(|i| ((i * (c + 3)) as f32 * 0.37).sin() * 0.9 + 0.3 * c as f32)
                        .collect()
                })
                .collect();
            let clipped: usize = ch.iter_mut().map(|c| fmt.quantize(c)).sum();
            if fmt == SampleFormat::Float32 {
                assert_eq!(clipped, 0);
            } else {
                assert!(
                    clipped > 0,
                    "{fmt}: channel 2 reaches 1.5, beyond full scale"
                );
            }
            let p = dir.path().join(format!("{fmt}.wav"));
            std::fs::write(&p, wav_bytes(&ch, 44_100, fmt).unwrap()).unwrap();
            let back = crate::wav::read_wav(&p).unwrap();
            assert_eq!(back.channels, ch, "{fmt}");
        }
    }

    #[test]
    fn pcm16_steps_and_saturation() {
        let mut x = vec![0.5 / 32768.0 + 1e-9, 1.0, -1.0, -2.0, 0.7];
        assert_eq!(SampleFormat::Pcm16.quantize(&mut x), 2);
        assert_eq!(x[0], 1.0 / 32768.0);
        assert_eq!(x[1], 32767.0 / 32768.0);
        assert_eq!(x[2], -1.0);
        assert_eq!(x[3], -1.0);
        assert_eq!((x[4] * 32768.0).fract(), 0.0);
    }

    #[test]
    fn off_grid_range_is_refused_not_wrapped() {
        let e = wav_bytes(&[vec![1.5]], 44_100, SampleFormat::Pcm16).unwrap_err();
        assert!(e.to_string().contains("outside pcm16"), "{e}");
    }
}
