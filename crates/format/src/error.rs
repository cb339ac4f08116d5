//! The crate's one error enum: every variant names the file, the row and column, or the value
//! at fault.

use std::path::{Path, PathBuf};

/// Everything that can go wrong reading or writing the dataset format.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FormatError {
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A WAV file could not be opened, decoded or encoded (missing, corrupt, truncated,
    /// unsupported).
    #[error("WAV file {path}: {source}")]
    Wav {
        /// The file.
        path: PathBuf,
        /// hound's error.
        source: hound::Error,
    },
    /// A WAV file (or the audio to encode) has a shape the format cannot hold.
    #[error("WAV file {path}: {what}")]
    WavShape {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the value found.
        what: String,
    },
    /// A WAV file decodes to zero samples.
    #[error("WAV file {path}: the file holds no samples")]
    EmptyWav {
        /// The file.
        path: PathBuf,
    },
    /// A WAV file holds a NaN or infinite sample.
    #[error(
        "WAV file {path}: the sample at frame {frame}, channel {channel} is {value}: audio must be finite"
    )]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// Frame index from the file's start.
        frame: usize,
        /// Channel index.
        channel: usize,
        /// The sample.
        value: f32,
    },
    /// A WAV file holds a sample beyond ±[`MAX_ABS_SAMPLE`](crate::limits::MAX_ABS_SAMPLE).
    #[error(
        "WAV file {path}: sample {frame} of channel {channel} is {value:e}: beyond ±{max:e} (full scale is 1), the file is corrupt or mis-scaled",
        max = crate::limits::MAX_ABS_SAMPLE
    )]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// Frame index from the file's start.
        frame: usize,
        /// Channel index.
        channel: usize,
        /// The sample.
        value: f32,
    },
    /// A sample rate outside what [`resample`](crate::resample::resample) accepts.
    #[error(
        "WAV file {path}: {what} sample rate {hz} Hz is outside {min}..={max} Hz",
        min = crate::limits::MIN_RATE_HZ,
        max = crate::limits::MAX_RATE_HZ
    )]
    Rate {
        /// The file whose audio is resampled.
        path: PathBuf,
        /// `source` or `target`.
        what: &'static str,
        /// The rate.
        hz: u32,
    },
    /// rubato refused to build a resampler or to resample.
    #[error("WAV file {path}: cannot resample {from_hz} Hz to {to_hz} Hz: {reason}")]
    Resample {
        /// The file whose audio is resampled.
        path: PathBuf,
        /// Source rate (Hz).
        from_hz: u32,
        /// Target rate (Hz).
        to_hz: u32,
        /// rubato's message.
        reason: String,
    },
    /// A CSV file could not be parsed (or written).
    #[error("{path}: CSV error: {source}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: csv::Error,
    },
    /// A CSV field holds a value that cannot be used (row 0: the header).
    #[error("{path}, row {row}, column `{field}`: bad value {value:?}: {why}")]
    Field {
        /// The file.
        path: PathBuf,
        /// 1-based data row (header excluded); 0 for the header itself.
        row: usize,
        /// Column name.
        field: String,
        /// The offending value.
        value: String,
        /// Why it is rejected.
        why: String,
    },
    /// A JSON file could not be parsed or encoded.
    #[error("{path}: JSON error: {msg}")]
    Json {
        /// The file.
        path: PathBuf,
        /// serde_json's message (it names the line and column).
        msg: String,
    },
}

impl FormatError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        FormatError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A hound error on `path`.
    pub fn wav(path: &Path, source: hound::Error) -> Self {
        FormatError::Wav {
            path: path.to_path_buf(),
            source,
        }
    }

    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            FormatError::Io { path, .. }
            | FormatError::Wav { path, .. }
            | FormatError::WavShape { path, .. }
            | FormatError::EmptyWav { path }
            | FormatError::NonFinite { path, .. }
            | FormatError::OutOfRange { path, .. }
            | FormatError::Rate { path, .. }
            | FormatError::Resample { path, .. }
            | FormatError::Csv { path, .. }
            | FormatError::Field { path, .. }
            | FormatError::Json { path, .. } => path,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, FormatError>;
