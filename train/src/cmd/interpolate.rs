//! `sneak-train interpolate`: the weight-space average of two runs of one network (WiSE-FT
//! between a pretrained run and its fine-tuned one; a soup of two seeds).

use anyhow::Result;
use std::path::PathBuf;

/// Arguments of `sneak-train interpolate`.
#[derive(clap::Args)]
pub struct Args {
    /// The run at alpha 0 (for WiSE-FT: the pretrained one).
    #[arg(long, value_name = "RUN")]
    pub from: PathBuf,
    /// The run at alpha 1 (for WiSE-FT: the fine-tuned one); its config and layout are kept.
    #[arg(long, value_name = "RUN")]
    pub to: PathBuf,
    /// Share of `--to`'s weights, in [0, 1].
    #[arg(long, value_name = "A")]
    pub alpha: f64,
    /// The new run folder (evaluate it with `sneak-train eval --run OUT`).
    #[arg(long, value_name = "RUN")]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    sneak_train::finetune::interpolate_runs(&a.from, &a.to, a.alpha, &a.out)?;
    println!(
        "{}: (1 - {a}) x {} + {a} x {}",
        a.out.display(),
        a.from.display(),
        a.to.display(),
        a = a.alpha
    );
    Ok(())
}
