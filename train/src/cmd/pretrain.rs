//! `sneak-train pretrain`: train from scratch, holding out `--test-room`.

use super::train_args::{TrainArgs, print_summary};
use anyhow::Result;
use sneak_train::training;

/// Runs the subcommand.
pub fn run(a: TrainArgs) -> Result<()> {
    let c = a.config()?;
    print_summary(&training::train(&c, &a.opts())?);
    Ok(())
}
