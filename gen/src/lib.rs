//! `sneak-gen`: renders people walking around a robot into datasets in the Robot Kidnapper layout.
//!
//! It composes the three physics/world crates — [`sneak_sim`] (room acoustics),
//! [`sneak_scenes`] (rooms, robot, mic layouts) and [`sneak_footsteps`] (walks and steps) —
//! with empty-room and self-noise ([`noise`]), and writes datasets ([`dataset`]) that the
//! original PyTorch code and `sneak-train` read alike. The format itself (names, labels, table
//! schemas, WAV, atomic writes, resampling) is [`sneak_format`]'s.
#![deny(missing_docs)]

pub mod bench;
pub mod config;
pub mod dataset;
pub mod error;
pub mod generate;
pub mod inspect;
pub mod noise;
pub mod placement;
pub mod plan;
pub mod plot;
pub mod preset;
pub mod range;
pub mod render;
pub mod seeds;

pub use error::{GenError, Result};
