//! `sneak-train`: a burn trainer for acoustic person localisation on datasets in the
//! Robot Kidnapper layout (the method of "The Un-Kidnappable Robot", ICRA 2024).
//!
//! It reads what `sneak-gen` writes (or the recorded dataset) from disk and does not depend on
//! it; only the opt-in feature `generate` (off by default) links the generator, to stream rooms
//! into training (module `stream`) and, under `ablate` which builds on it, to render the
//! layout ablation's paired datasets (module `ablate`). The classical signal processing — STFT,
//! GCC-PHAT, SRP-PHAT, per-mic levels, layout symmetries, the baselines' estimators — is
//! `sneak-doa`'s, re-exported here under its modules' names. The flow, one module per stage:
//! * [`data`]: `data.csv` reader, leave-rooms-out [`data::split`], background profiles,
//!   empty-room augmentation, [`data::ClipSet`] and the background [`data::Loader`];
//! * [`features`]: the original's STFT features (and our `logmag-ipd` set); [`gcc`]: GCC-PHAT,
//!   [`srp`]: SRP-PHAT maps, [`levels`]: per-mic levels (all three `sneak-doa`'s);
//!   [`featurizer`]: a feature kind bound to the rig; [`symmetry`]: the layout's symmetries;
//! * [`model`]: [`model::NetSpec`] → [`model::Net`] (`paper`, `small` or `compact`);
//! * [`loss`]: the original's losses; [`training`]: [`training::train`] / [`training::pretrain`];
//!   [`finetune`], [`cv`]; [`run`]: the run folder on disk (written by training, read by eval
//!   and predict);
//! * [`eval`]: [`eval::EvalReport`] (the paper's tables); [`baselines`]: Table I baselines;
//!   [`compare`]: runs and baselines side by side; [`plot`]: the PNGs;
//! * [`predict`]: sliding-window inference; [`bench`]: throughput; [`fixture`]: a synthetic
//!   dataset for tests; [`layout`]: mic geometry; [`config`]: the TOML experiment config.
//!
//! ```
//! use sneak_train::model::{ModelConfig, ModelKind, NetSpec, trainable_params};
//! let spec = NetSpec::stft(ModelConfig::default(), 4, 2);
//! assert_eq!(spec.model.kind, ModelKind::Paper);
//! let net = spec.init(&burn::tensor::Device::flex());
//! assert_eq!(trainable_params(&net), 8_374_472);
//! ```
#![deny(missing_docs)]
// `!(x >= lo)` is how the validators reject NaN along with values out of range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod audio;
pub mod backend;
pub mod config;
pub mod data;
pub mod error;
pub mod features;
pub mod featurizer;
pub mod layout;
pub mod model;

pub use error::{Error, Result};
pub use sneak_doa::{gcc, levels, srp, symmetry};
#[cfg(feature = "ablate")]
pub mod ablate;
pub mod baselines;
pub mod bench;
pub mod calibrate;
pub mod clip_predictions;
pub mod compare;
pub mod cv;
pub mod eval;
pub mod finetune;
pub mod fixture;
mod json;
pub mod loss;
pub mod plot;
pub mod predict;
pub mod progress;
pub mod run;
pub mod seeds;
pub mod stream;
pub mod training;
