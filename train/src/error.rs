//! The crate's one error enum. Every variant names the file, the field or the value at fault.

use std::path::PathBuf;

/// Errors of `sneak-train`, split by phase: reading a dataset or config, then running.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An I/O error on a named file.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A dataset file (table, clip name, WAV) could not be read or written (from
    /// `sneak-format`; names the file, row, column or value).
    #[error(transparent)]
    Format(#[from] sneak_format::FormatError),
    /// The generator failed (streaming, ablations; names the config field, file or room).
    #[cfg(feature = "generate")]
    #[error("sneak-gen: {0}")]
    Generate(#[from] sneak_gen::GenError),
    /// A WAV file has the wrong shape or rate.
    #[error("{path}: {what}")]
    WavShape {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the value found.
        what: String,
    },
    /// A config file (TOML or JSON) could not be parsed.
    #[error("{path}: config error: {msg}")]
    Config {
        /// The file.
        path: PathBuf,
        /// Parser message.
        msg: String,
    },
    /// A setting has an invalid value.
    #[error("setting `{field}` = {value:?}: {why}")]
    Invalid {
        /// The setting's name.
        field: String,
        /// Its value.
        value: String,
        /// Why it is rejected.
        why: String,
    },
    /// The split or the dataset holds nothing usable.
    #[error("{0}")]
    Empty(String),
    /// A model record or optimiser checkpoint could not be saved or loaded.
    #[error("{path}: record error: {msg}")]
    Record {
        /// The file.
        path: PathBuf,
        /// The underlying message.
        msg: String,
    },
    /// The training loss left the finite numbers (a NaN or an infinity).
    #[error("loss is {value} at epoch {epoch} step {step} (lower the learning rate?)")]
    NonFiniteLoss {
        /// The loss.
        value: f32,
        /// Epoch, 1-based.
        epoch: usize,
        /// Optimiser step, 1-based.
        step: usize,
    },
    /// A tensor's data could not be read back as `f32` (burn's message).
    #[error("tensor data: {0}")]
    TensorData(String),
    /// A value could not be written as JSON.
    #[error("{path}: writing JSON")]
    Json {
        /// The file it was for.
        path: PathBuf,
        /// The serialiser's error.
        #[source]
        source: serde_json::Error,
    },
    /// A lock shared between threads was poisoned: another thread panicked holding it.
    #[error("the {0} was poisoned by a thread that panicked")]
    Poisoned(&'static str),
    /// The render threads could not be started.
    #[error("cannot start the render threads")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// A compute backend could not be opened, or failed while running.
    #[error(transparent)]
    Backend(#[from] crate::backend::BackendError),
    /// An invariant of sneak-train's own broke: a bug, not bad input.
    #[error("internal error (a bug; please report it): {0}")]
    Internal(String),
    /// A run folder (or dataset) lacks a file the command needs.
    #[error("{path} is missing: {hint}")]
    MissingFile {
        /// The file.
        path: PathBuf,
        /// What writes it, or what to do instead.
        hint: String,
    },
    /// The run a fine-tuning run starts from could not be read (its config, for the defaults).
    #[error("reading the init run {init}")]
    InitRun {
        /// The init run folder.
        init: PathBuf,
        /// Why.
        #[source]
        source: Box<Error>,
    },
    /// A room of a streamed run (`pretrain --generate`) failed to render or featurise: the run
    /// stops with it.
    #[error("streamed room {room} failed")]
    StreamedRoom {
        /// The room's name (`synth-07`).
        room: String,
        /// Why (a panic inside the renderer is reported as an internal error).
        #[source]
        source: Box<Error>,
    },
    /// Two runs' weights could not be interpolated (`finetune.wise_alpha`, `interpolate`).
    #[error("interpolating the weights of {from} and {to}")]
    Interpolate {
        /// The run at alpha 0.
        from: PathBuf,
        /// The run at alpha 1.
        to: PathBuf,
        /// Why.
        #[source]
        source: InterpolateError,
    },
    /// Plotting failed.
    #[error("{path}: plot error: {msg}")]
    Plot {
        /// The PNG file.
        path: PathBuf,
        /// Message.
        msg: String,
    },
}

/// The crate's result alias.
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl From<sneak_plot::PlotError> for Error {
    fn from(e: sneak_plot::PlotError) -> Self {
        match e {
            sneak_plot::PlotError::Io { path, source } => Error::Io { path, source },
            sneak_plot::PlotError::Draw { path, msg } => Error::Plot { path, msg },
        }
    }
}

impl Error {
    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
        let path = path.into();
        move |source| Error::Io { path, source }
    }
    /// An [`Error::Invalid`] for a setting.
    pub fn invalid(field: &str, value: impl std::fmt::Display, why: &str) -> Error {
        Error::Invalid {
            field: field.to_string(),
            value: value.to_string(),
            why: why.to_string(),
        }
    }
}

/// Why two networks cannot be interpolated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InterpolateError {
    /// α outside [0, 1].
    #[error("alpha {0} is not in [0, 1]")]
    Alpha(f64),
    /// The networks hold different tensors.
    #[error("the networks differ at `{path}`: {detail}")]
    Mismatch {
        /// Module path of the first tensor that differs (or where one network ends).
        path: String,
        /// Shapes or counts.
        detail: String,
    },
}
