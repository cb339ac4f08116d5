//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while loading, validating or sampling a scene.
///
/// Every variant names the file, field or index and the offending value, so that a user who
/// wrote a bad TOML file can fix it from the message alone.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A mic layout file (or preset) could not be read.
    #[error("cannot read mic layout file {path}: {source}")]
    ReadLayout {
        /// The file that failed.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A TOML or JSON document did not parse into the expected type.
    #[error("cannot parse {what} from {source_name}: {message}")]
    Parse {
        /// What was being parsed (`mic layout`, `scene`, `scene config`).
        what: &'static str,
        /// The file name, preset name or `<string>`.
        source_name: String,
        /// The parser's message (it includes line and column for TOML).
        message: String,
    },
    /// A scene could not be written as TOML or JSON.
    #[error("cannot serialise {what}: {message}")]
    Serialise {
        /// What was being written.
        what: &'static str,
        /// The serialiser's message.
        message: String,
    },
    /// The name is neither a built-in layout preset nor an existing file.
    #[error("unknown mic layout {name:?}: not a preset ({presets}) and no such file")]
    UnknownLayout {
        /// The name given.
        name: String,
        /// The built-in preset names, comma-separated.
        presets: String,
    },
    /// A layout has no mics at all.
    #[error("mic layout {source_name}: it has no mics")]
    EmptyLayout {
        /// File or preset name.
        source_name: String,
    },
    /// A mic of a layout lies inside (or on the surface of) the robot's body.
    #[error(
        "mic layout {source_name}: mic {index} at {position_m:?} m (robot frame) is inside the robot's {part}"
    )]
    MicInsideRobot {
        /// File or preset name.
        source_name: String,
        /// Zero-based index of the mic in the file.
        index: usize,
        /// The mic's position in the robot frame, metres.
        position_m: [f64; 3],
        /// Which body part it is inside (`base`, `mast`, `head`).
        part: &'static str,
    },
    /// A number in a layout, room or config is NaN, infinite or out of its valid range.
    #[error(transparent)]
    InvalidValue(#[from] InvalidValue),
    /// A material name that is not in the built-in table.
    #[error("unknown material {0:?} (see `sneak_scenes::Material::ALL` for the table)")]
    UnknownMaterial(String),
    /// The furniture (and the robot) leave no room for a person or the robot to stand.
    #[error(
        "room {size_m:?} m with {furniture} furniture item(s): no free space for the {who} \
         (needs a spot {clearance_m} m from every wall and obstacle)"
    )]
    NoFreeSpace {
        /// Room size, metres.
        size_m: [f64; 3],
        /// Number of furniture items.
        furniture: usize,
        /// `robot` or `person`.
        who: &'static str,
        /// The clearance that could not be met, metres.
        clearance_m: f64,
    },
    /// The robot's start pose collides with a wall or furniture.
    #[error("robot start pose {pose:?} is not in free space (clearance {clearance_m} m)")]
    RobotPoseBlocked {
        /// The offending pose.
        pose: crate::RobotPose,
        /// Required clearance, metres.
        clearance_m: f64,
    },
}

/// This crate's `Result`.
pub type Result<T, E = SceneError> = std::result::Result<T, E>;

/// A value out of its accepted range: where it lives, the field, the value and what would have
/// been accepted. Shared by this crate's and `sneak-footsteps`' config checks (one wording for
/// every "field is invalid" message).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{context}: field `{field}` = {value} is invalid ({expected})")]
pub struct InvalidValue {
    /// Where the field lives (`scene config`, `room`, `walk config`, `gait normal`, …).
    pub context: String,
    /// The field name.
    pub field: &'static str,
    /// The offending value, printed.
    pub value: String,
    /// What would have been accepted.
    pub expected: &'static str,
}

impl InvalidValue {
    /// The error for `field` of `context` holding `value`.
    pub fn new(
        context: impl Into<String>,
        field: &'static str,
        value: impl std::fmt::Display,
        expected: &'static str,
    ) -> Self {
        InvalidValue {
            context: context.into(),
            field,
            value: value.to_string(),
            expected,
        }
    }
}

/// Checks that `value` is finite and within `[lo, hi]`.
pub fn check_range(
    context: &str,
    field: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    expected: &'static str,
) -> std::result::Result<(), InvalidValue> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(InvalidValue::new(context, field, value, expected))
    }
}

/// Checks that a `[lo, hi]` pair is finite, ordered and within `[min, max]`.
pub fn check_span(
    context: &str,
    field: &'static str,
    span: [f64; 2],
    min: f64,
    max: f64,
    expected: &'static str,
) -> std::result::Result<(), InvalidValue> {
    let ok = span.iter().all(|v| v.is_finite() && *v >= min && *v <= max) && span[0] <= span[1];
    if ok {
        Ok(())
    } else {
        Err(InvalidValue::new(
            context,
            field,
            format!("{span:?}"),
            expected,
        ))
    }
}
