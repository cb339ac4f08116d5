//! The one error type of the footstep-sound module, split by phase: checking a configuration,
//! parsing a name, and loading a sample bank.

use std::path::PathBuf;

/// Everything that can go wrong in [`crate::sound`]. Each variant names the file, field or
/// value at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SoundError {
    /// A [`SynthConfig`](super::SynthConfig) or [`BankConfig`](super::BankConfig) field is out of
    /// range.
    #[error("invalid footstep configuration: `{field}` = {value} ({reason})")]
    InvalidConfig {
        /// Dotted path of the field, e.g. `sneaky.heel_toe_gap_s`.
        field: String,
        /// The offending value, formatted.
        value: String,
        /// What the valid range is.
        reason: &'static str,
    },
    /// The output sample rate is not usable.
    #[error("invalid sample rate {fs_hz} Hz ({reason})")]
    InvalidSampleRate {
        /// The rate that was asked for.
        fs_hz: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A floor name that is not one of the five.
    #[error("unknown floor {0:?} (expected carpet, wood, concrete, linoleum or tile)")]
    UnknownFloor(String),
    /// A shoe name that is not one of the three.
    #[error("unknown shoe {0:?} (expected hard-sole, sneaker or socks)")]
    UnknownShoe(String),
    /// A sample-bank folder (or one of its style subfolders) could not be listed.
    #[error("cannot read sample folder {}", dir.display())]
    ReadDir {
        /// The folder.
        dir: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A sample-bank folder holds no `.wav` file (neither at the top nor in a style subfolder).
    #[error("sample folder {} contains no .wav files", dir.display())]
    EmptyBank {
        /// The folder.
        dir: PathBuf,
    },
    /// A WAV file could not be opened or decoded (missing, corrupt, truncated, unsupported).
    #[error("cannot read WAV file {}", path.display())]
    Wav {
        /// The file.
        path: PathBuf,
        /// The reader's error (it names the file and what is wrong), boxed: it is large.
        #[source]
        source: Box<sneak_format::FormatError>,
    },
    /// A WAV file has more than one channel where a mono footstep is expected.
    #[error("WAV file {} has {channels} channels; footstep samples must be mono", path.display())]
    NotMono {
        /// The file.
        path: PathBuf,
        /// Its channel count.
        channels: u16,
    },
    /// A WAV file decodes to zero samples.
    #[error("WAV file {} contains no samples", path.display())]
    EmptyWav {
        /// The file.
        path: PathBuf,
    },
    /// A WAV file's sample rate is outside [`MIN_WAV_RATE_HZ`](super::bank::MIN_WAV_RATE_HZ)
    /// ..= [`MAX_WAV_RATE_HZ`](super::bank::MAX_WAV_RATE_HZ).
    #[error(
        "WAV file {} has a sample rate of {rate_hz} Hz; footstep samples need 1000..=768000 Hz",
        path.display()
    )]
    WavRate {
        /// The file.
        path: PathBuf,
        /// Its header's rate.
        rate_hz: u32,
    },
    /// A WAV file holds a NaN or infinite sample.
    #[error("WAV file {} has sample {index} = {value}: audio must be finite", path.display())]
    NonFiniteWav {
        /// The file.
        path: PathBuf,
        /// Index of the first non-finite sample.
        index: usize,
        /// Its value.
        value: f32,
    },
    /// A WAV file holds a sample beyond ±[`MAX_ABS_SAMPLE`](sneak_format::wav::MAX_ABS_SAMPLE).
    #[error(
        "WAV file {} has sample {index} = {value:e}: beyond ±1e4 (full scale is 1), the file is corrupt or mis-scaled",
        path.display()
    )]
    SampleOutOfRange {
        /// The file.
        path: PathBuf,
        /// Index of the first such sample.
        index: usize,
        /// Its value.
        value: f32,
    },
    /// rubato refused to build a resampler or to resample a file.
    #[error("cannot resample {} from {from_hz} Hz to {to_hz} Hz", path.display())]
    Resample {
        /// The file.
        path: PathBuf,
        /// Its sample rate.
        from_hz: f64,
        /// The bank's rate.
        to_hz: f64,
        /// rubato's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// The result type of [`crate::sound`].
pub type Result<T, E = SoundError> = std::result::Result<T, E>;

impl SoundError {
    pub(crate) fn config(
        field: impl Into<String>,
        value: impl std::fmt::Debug,
        reason: &'static str,
    ) -> SoundError {
        SoundError::InvalidConfig {
            field: field.into(),
            value: format!("{value:?}"),
            reason,
        }
    }
}
