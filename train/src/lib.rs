//! `sneak-train`: a burn trainer for acoustic person localisation on datasets in the
//! Robot Kidnapper layout (the method of "The Un-Kidnappable Robot", ICRA 2024).
#![deny(missing_docs)]

pub mod audio;
pub mod config;
pub mod data;
pub mod error;
pub mod features;
pub mod layout;
pub mod model;

pub use error::{Error, Result};
pub mod eval;
pub mod loss;
pub mod plot;
pub mod training;
pub mod fixture;
pub mod baselines;
pub mod bench;
pub mod cv;
pub mod finetune;
pub mod predict;
