//! The bounds on what the format's readers accept, in one place: the readers enforce them and
//! the errors ([`crate::FormatError`]) quote them.

/// Largest accepted |sample| in a WAV file read by [`crate::wav`]: 10⁴ (80 dB above full scale). Larger
/// values are not audio (a corrupt or mis-scaled float file) and overflow a resampler's FFT
/// to NaN.
pub const MAX_ABS_SAMPLE: f32 = 1e4;
/// Lowest rate [`crate::resample`] accepts (Hz). Below it a short file stands for hours of audio: a
/// 16 KB WAV at 1 Hz took 20 s and 1.4 GB to resample to 44.1 kHz.
pub const MIN_RATE_HZ: u32 = 1_000;
/// Highest rate [`crate::resample`] accepts (Hz); rubato's FFT sizes grow with it.
pub const MAX_RATE_HZ: u32 = 768_000;
