//! The error type of the walking planner.

/// What can go wrong while planning a walk.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum WalkError {
    /// A gait or walk setting is NaN, out of range, or inconsistent with another.
    #[error(transparent)]
    InvalidValue(#[from] InvalidValue),
    /// No spot in the room is far enough from walls, furniture and the robot, and within the
    /// allowed distance of the robot.
    #[error(
        "no free space to start walking: room {size_m:?} m with {furniture} furniture item(s), \
         clearance {clearance_m} m, robot distance {distance_m:?} m"
    )]
    NoFreeSpace {
        /// Room size, metres.
        size_m: [f64; 3],
        /// Number of furniture items.
        furniture: usize,
        /// Required clearance from obstacles, metres.
        clearance_m: f64,
        /// Allowed distance range to the robot, metres.
        distance_m: [f64; 2],
    },
    /// Every attempt got boxed in (e.g. a tiny free space that the moving robot sweeps).
    #[error("walk planning failed after {attempts} attempts: boxed in at t = {t_s:.2} s")]
    Stuck {
        /// Attempts made.
        attempts: u32,
        /// Time at which the last attempt got stuck, seconds.
        t_s: f64,
    },
    /// A walk file did not parse.
    #[error("cannot parse walk config from {source_name}: {message}")]
    Parse {
        /// The file name or `<string>`.
        source_name: String,
        /// The parser's message.
        message: String,
    },
}

pub use sneak_scenes::error::InvalidValue;
pub(crate) use sneak_scenes::error::{check_range as check, check_span};
