//! Fine-tuning a pretrained run on (recorded) data: the training loop of [`crate::training`],
//! initialised from another run's weights, optionally with a frozen encoder, a lower learning
//! rate and few epochs.

use crate::config::ExperimentConfig;
use crate::error::{Error, Result};
use crate::training::{self, RunSummary, TrainOptions};
use std::path::Path;

/// Defaults applied by [`finetune`] when the caller leaves them: lr ÷ 10 and 10 epochs.
pub const LR_FACTOR: f64 = 0.1;
/// Default fine-tuning epochs.
pub const EPOCHS: usize = 10;

/// How to fine-tune, beyond the config.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FinetuneOptions {
    /// Freeze the shared per-mic encoder and the back-sub branch.
    pub freeze_encoder: bool,
    /// Continue a killed fine-tuning run from its checkpoint.
    pub resume: bool,
    /// The caller chose `cfg.optim.lr`: keep it. Otherwise it is the init run's lr ×
    /// [`LR_FACTOR`].
    pub lr_given: bool,
    /// The caller chose `cfg.optim.epochs`: keep it. Otherwise it is [`EPOCHS`].
    pub epochs_given: bool,
}

/// Fine-tunes `init` (a run folder) with `cfg` (whose `out` is the new run). Network settings
/// come from the init run; data, schedule and losses from `cfg`, with the fine-tuning
/// defaults ([`LR_FACTOR`], [`EPOCHS`]) for what `opts` says the caller left.
pub fn finetune(cfg: &ExperimentConfig, init: &Path, opts: &FinetuneOptions) -> Result<RunSummary> {
    let src = ExperimentConfig::load(&init.join("config.json")).map_err(|e| {
        if opts.lr_given {
            e
        } else {
            // The init run's lr is needed for the default: say which run could not be read.
            Error::InitRun {
                init: init.to_path_buf(),
                source: Box::new(e),
            }
        }
    })?;
    let mut c = cfg.clone();
    if !opts.lr_given {
        c.optim.lr = src.optim.lr * LR_FACTOR;
    }
    if !opts.epochs_given {
        c.optim.epochs = EPOCHS;
    }
    c.model = src.model.clone();
    c.features = src.features.clone();
    c.finetune.init = Some(init.to_path_buf());
    c.finetune.freeze_encoder = opts.freeze_encoder;
    training::train(
        &c,
        &TrainOptions {
            resume: opts.resume,
            init: Some(init.to_path_buf()),
            freeze_encoder: opts.freeze_encoder,
            quiet: !c.progress,
        },
    )
}
