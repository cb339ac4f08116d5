//! `sneak-train finetune`: continue training a run on other data. The fine-tuning defaults
//! (the init run's lr × 0.5 and epochs up to 20, rehearsal, keep-better) are the library's ([`sneak_train::finetune`]).

use super::train_args::{TrainArgs, print_summary};
use anyhow::{Context, Result};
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
    /// Share of batches drawn from the pretraining data, in [0, 1) (0: none) [default: 0.5].
    #[arg(long, value_name = "SHARE")]
    pub rehearsal: Option<f64>,
    /// Dataset the rehearsal batches come from [default: the init run's training data].
    #[arg(long, value_name = "DIR")]
    pub rehearsal_data: Option<PathBuf>,
    /// Weight of the target's empty-room audio mixed into each rehearsal clip, in [0, 1]
    /// (0: none) [default: 0].
    #[arg(long, value_name = "W")]
    pub rehearsal_noise: Option<f32>,
    /// Rehearsal batches train the direction only (by default every head).
    #[arg(long)]
    pub rehearse_angle_only: bool,
    /// Keep the fine-tuned weights even when their loss on the training clips is higher than
    /// the init's (by default the init is kept then).
    #[arg(long)]
    pub keep_last: bool,
    /// WiSE-FT: end with (1 - A)·init + A·fine-tuned weights, in [0, 1] (1: the fine-tuned
    /// weights as they are) [default: 1].
    #[arg(long, value_name = "A")]
    pub wise_alpha: Option<f64>,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Runs the subcommand. Without `--config` the init run's own config (data, loss, schedule
/// settings) is the base, so a recipe run is fine-tuned with its recipe.
pub fn run(a: Args) -> Result<()> {
    let path = a.init.join("config.json");
    let mut base = sneak_train::config::ExperimentConfig::load(&path)
        .with_context(|| format!("reading the init run's config {}", path.display()))?;
    // Its data folders and held-out rooms are the pretraining set's, not these.
    base.data.empty_dir = None;
    base.data.test_rooms.clear();
    // Fine-tuning reads a dataset folder, even after a streamed pretraining run.
    base.generate = None;
    let mut c = a.train.checked(a.train.config_over(base)?)?;
    if let Some(r) = a.rehearsal {
        c.finetune.rehearsal = r;
    }
    if a.rehearsal_data.is_some() {
        c.finetune.rehearsal_data = a.rehearsal_data.clone();
    }
    if let Some(w) = a.rehearsal_noise {
        c.finetune.rehearsal_noise_w = w;
    }
    if a.rehearse_angle_only {
        c.finetune.rehearsal_angle_only = true;
    }
    if let Some(w) = a.wise_alpha {
        c.finetune.wise_alpha = w;
    }
    if a.keep_last {
        c.finetune.keep_better = false;
    }
    let opts = FinetuneOptions {
        freeze_encoder: a.freeze_encoder,
        resume: a.train.resume,
        lr_given: a.train.lr.is_some(),
        epochs_given: a.train.epochs.is_some(),
    };
    print_summary(&finetune::finetune(&c, &a.init, &opts)?);
    Ok(())
}
