//! `sneak-footsteps`: people walking around the robot, and the sound of their steps.
//!
//! (Skeleton: `style` is shared by the path planner and the sound synthesis; see issue 3.)
#![deny(missing_docs)]

pub mod sound;
pub mod style;

pub use style::Style;
