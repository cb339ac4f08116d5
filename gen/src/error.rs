//! The generator's error type: every variant names the file, field or value at fault.

use std::path::{Path, PathBuf};

/// Everything that can go wrong while planning or writing a dataset.
#[derive(Debug, thiserror::Error)]
pub enum GenError {
    /// A file or folder could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A config file is not valid TOML for the generator (unknown key, wrong type, …).
    #[error("config {path}: {reason}")]
    Config {
        /// The config file (or `<embedded>`).
        path: PathBuf,
        /// The parser's message, which names the key and line.
        reason: String,
    },
    /// A config value is outside its allowed range.
    #[error("config field `{field}` = {value}: {reason}")]
    Field {
        /// Dotted key, e.g. `noise.pnr_db.sneaky`.
        field: String,
        /// The offending value, as written.
        value: String,
        /// What it must be instead.
        reason: String,
    },
    /// A WAV file is missing, unreadable, corrupt or empty.
    #[error("WAV file {path}: {reason}")]
    BadWav {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A recorded noise file has the wrong number of channels for the mic layout.
    #[error("WAV file {path} has {found} channels but the mic layout has {expected} mics")]
    ChannelCount {
        /// The file.
        path: PathBuf,
        /// Channels in the file.
        found: usize,
        /// Mics in the layout.
        expected: usize,
    },
    /// A folder that should hold WAV files holds none.
    #[error("folder {path} holds no .wav files")]
    EmptyFolder {
        /// The folder.
        path: PathBuf,
    },
    /// The output folder is in a state the command refuses to touch.
    #[error("output folder {path}: {reason}")]
    Output {
        /// The folder.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The scene, layout or robot motion could not be built (from `sneak-scenes`).
    #[error("scene: {0}")]
    Scene(#[from] sneak_scenes::SceneError),
    /// No walk could be planned (from `sneak-footsteps`).
    #[error("walk: {0}")]
    Walk(#[from] sneak_footsteps::WalkError),
    /// The footstep sound could not be set up (from `sneak-footsteps`; names the file).
    #[error("footstep sound: {0}")]
    Sound(#[from] sneak_footsteps::sound::SoundError),
    /// The acoustic simulation rejected its input (from `sneak-sim`).
    #[error("simulation: {0}")]
    Sim(#[from] sneak_sim::SimError),
    /// Room `room` could not be built. Its first failure is cached and handed to every thread
    /// that asks for the room (shared, so each gets the same typed error).
    #[error("room {name} (index {room}): {source}")]
    Room {
        /// Room index.
        room: usize,
        /// Room name as in clip paths (e.g. `synth-03`).
        name: String,
        /// The first failure.
        source: std::sync::Arc<GenError>,
    },
    /// Recording `index` of the plan, in room `room`, could not be rendered.
    #[error("recording {index} in room {room}: {source}")]
    Recording {
        /// Position in the plan.
        index: usize,
        /// Room name as in clip paths.
        room: String,
        /// Why.
        source: Box<GenError>,
    },
    /// A dataset file could not be read or written (from `sneak-format`; names the file).
    #[error(transparent)]
    Format(#[from] sneak_format::FormatError),
    /// Anything else that is the caller's fault, described in words.
    #[error("{0}")]
    Invalid(String),
}

impl From<sneak_plot::PlotError> for GenError {
    fn from(e: sneak_plot::PlotError) -> Self {
        match e {
            sneak_plot::PlotError::Io { path, source } => GenError::Io { path, source },
            d @ sneak_plot::PlotError::Draw { .. } => GenError::Invalid(d.to_string()),
        }
    }
}

impl GenError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        GenError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A range error on a config field.
    pub fn field(
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        GenError::Field {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// The generator's result type.
pub type Result<T> = std::result::Result<T, GenError>;
