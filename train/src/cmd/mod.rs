//! One module per subcommand: clap `Args` (or the shared [`train_args::TrainArgs`]) plus `run`.

#[cfg(feature = "ablate")]
pub mod ablate;
#[cfg(not(feature = "ablate"))]
pub mod ablate_off;
pub mod baselines;
pub mod bench;
pub mod compare;
pub mod cv;
pub mod eval;
pub mod finetune;
pub mod fixture;
pub mod info;
pub mod interpolate;
pub mod predict;
pub mod pretrain;
pub mod train_args;
