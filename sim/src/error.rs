//! The one error type of the crate.

/// Everything that can go wrong in `sneak-sim`. Every variant names the offending field
/// (as a path such as `mics[2].position_m[0]`) and its value, so a message is actionable
/// without a debugger.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A function needs an option that is not set.
    #[error("{field} is not set: {reason}")]
    MissingOption {
        /// Path of the option, e.g. `opts.hybrid`.
        field: &'static str,
        /// Why the function needs it.
        reason: &'static str,
    },
    /// A scalar field is out of its valid range (non-finite, non-positive, outside [0, 1]...).
    #[error("invalid {field} = {value}: {reason}")]
    InvalidField {
        /// Path of the field, e.g. `room.size_m[1]`.
        field: String,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A point (source or mic) lies outside the shoebox `[0, Lx] × [0, Ly] × [0, Lz]`.
    #[error("{field} = {position:?} m is outside the room of size {size:?} m")]
    OutsideRoom {
        /// Path of the field, e.g. `mics[0].position_m`.
        field: String,
        /// The rejected position (m).
        position: [f64; 3],
        /// The room size (m).
        size: [f64; 3],
    },
    /// A point (source or mic) lies inside an occluder.
    #[error("{field} = {position:?} m is inside room.occluders[{occluder}]")]
    InsideOccluder {
        /// Path of the field, e.g. `source.position_m`.
        field: String,
        /// The rejected position (m).
        position: [f64; 3],
        /// Index of the occluder in `Room::occluders`.
        occluder: usize,
    },
    /// The source is closer to a mic than [`crate::MIN_SOURCE_MIC_DISTANCE_M`]: the point
    /// source's 1/r law diverges and the direct path would land on sample 0.
    #[error(
        "source.position_m = {source_position:?} m is {distance_m:.3e} m from mics[{mic}].position_m = {mic_position:?} m; \
         a source must be at least {min_m} m from every mic"
    )]
    SourceAtMic {
        /// The source position (m).
        source_position: [f64; 3],
        /// Index of the mic.
        mic: usize,
        /// The mic position (m).
        mic_position: [f64; 3],
        /// Their distance (m).
        distance_m: f64,
        /// The smallest accepted distance (m).
        min_m: f64,
    },
    /// A request that would need an unreasonable amount of memory or work.
    #[error("{field} = {value} exceeds the limit {limit}")]
    TooLarge {
        /// Path of the field, e.g. `opts.length_s`.
        field: String,
        /// The requested amount (in the field's unit).
        value: f64,
        /// The largest accepted amount.
        limit: f64,
    },
    /// Two inputs that must agree in size do not (e.g. events with RIR sets of different
    /// channel counts).
    #[error("{field}: expected {expected}, got {actual}")]
    Mismatch {
        /// Path of the field.
        field: String,
        /// Expected count.
        expected: usize,
        /// Actual count.
        actual: usize,
    },
}

/// `Result` with [`SimError`].
pub type Result<T> = std::result::Result<T, SimError>;

/// Returns `InvalidField` unless `value` is finite and `> 0`.
pub(crate) fn positive(field: impl Into<String>, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidField {
            field: field.into(),
            value,
            reason: "must be positive and finite",
        })
    }
}

/// Returns `InvalidField` unless `value` is finite.
pub(crate) fn finite(field: impl Into<String>, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::InvalidField {
            field: field.into(),
            value,
            reason: "must be finite",
        })
    }
}

/// Returns `InvalidField` unless `value` is in `[0, 1]`.
pub(crate) fn unit(field: impl Into<String>, value: f64) -> Result<()> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(SimError::InvalidField {
            field: field.into(),
            value,
            reason: "must be in [0, 1]",
        })
    }
}
