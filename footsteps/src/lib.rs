//! `sneak-footsteps`: people walking around the robot, and the sound of their steps.
//!
//! # Overview
//!
//! Walking (paths, gait, events):
//! - [`GaitConfig`] per [`Style`] (speed, cadence, step length/width, pauses, the `still`
//!   style's stand-and-step bouts), collected in a [`GaitTable`], defaults from the reference
//!   gait numbers.
//! - [`plan_walk`] plans a [`Walk`] for a style and duration in a [`sneak_scenes::Scene`]:
//!   collision-checked against walls, furniture and the (possibly moving) robot, with the
//!   distance to the robot kept in range ([`WalkConfig`]).
//! - A [`Walk`] labels any instant ([`Walk::position_at`], [`Walk::heading_at`],
//!   [`Walk::is_moving`]) and lists its [`Footstep`] events (onset, floor position, foot).
//!
//! Sound: [`sound`] synthesises the waveform of each footstep (the generator combines the
//! two). From upstream this crate takes `sneak-scenes` (scenes, free-space queries through
//! parry3d, seed derivation) and `Style` is shared by both halves.
#![deny(missing_docs)]

pub mod error;
pub mod events;
pub mod gait;
pub mod path;
pub mod sound;
pub mod style;
pub mod walk;

pub use error::WalkError;
pub use events::{Foot, Footstep, sound_floor};
pub use gait::{GaitConfig, GaitTable};
pub use path::{PathSample, Trajectory};
pub use style::Style;
pub use walk::{Walk, WalkConfig, plan_walk};
