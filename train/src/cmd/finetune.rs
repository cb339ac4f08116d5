//! `sneak-train finetune`: continue training a run on other data. The fine-tuning defaults
//! (lr ÷ 10, 10 epochs unless given) are the library's ([`sneak_train::finetune`]).

use super::train_args::{TrainArgs, print_summary};
use anyhow::Result;
use sneak_train::finetune::{self, FinetuneOptions};
use std::path::PathBuf;

/// Arguments of `sneak-train finetune`.
#[derive(clap::Args)]
pub struct Args {
    /// The pretrained run folder.
    #[arg(long, value_name = "RUN")]
    pub init: PathBuf,
    /// Freeze the shared per-mic encoder and the back-sub branch.
    #[arg(long)]
    pub freeze_encoder: bool,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let c = a.train.config()?;
    let opts = FinetuneOptions {
        freeze_encoder: a.freeze_encoder,
        resume: a.train.resume,
        lr_given: a.train.lr.is_some(),
        epochs_given: a.train.epochs.is_some(),
    };
    print_summary(&finetune::finetune(&c, &a.init, &opts)?);
    Ok(())
}
