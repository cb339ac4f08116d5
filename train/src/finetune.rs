//! Fine-tuning a pretrained run on (recorded) data: the training loop of `training.rs`,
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

/// Fine-tunes `init` (a run folder) with `cfg` (whose `out` is the new run). Network settings
/// come from the init run; data, schedule and losses from `cfg`.
pub fn finetune(
    cfg: &ExperimentConfig,
    init: &Path,
    freeze_encoder: bool,
    resume: bool,
) -> Result<RunSummary> {
    let src: ExperimentConfig = {
        let p = init.join("config.json");
        let s = std::fs::read_to_string(&p).map_err(Error::io(&p))?;
        serde_json::from_str(&s).map_err(|e| Error::Config {
            path: p,
            msg: e.to_string(),
        })?
    };
    let mut c = cfg.clone();
    c.model = src.model.clone();
    c.features = src.features.clone();
    c.finetune.init = Some(init.to_path_buf());
    c.finetune.freeze_encoder = freeze_encoder;
    training::train(
        &c,
        &TrainOptions {
            resume,
            init: Some(init.to_path_buf()),
            freeze_encoder,
            quiet: !c.progress,
        },
    )
}
