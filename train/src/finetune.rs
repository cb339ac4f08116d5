//! Fine-tuning a pretrained run on (recorded) data: the training loop of [`crate::training`],
//! initialised from another run's weights, with rehearsal batches from its pretraining data
//! (`finetune.rehearsal`), the init kept when fine-tuning ends worse on the target's training
//! clips (`finetune.keep_better`), optionally with a frozen encoder.
//!
//! The defaults — the init run's learning rate × [`LR_FACTOR`] and its epochs up to
//! [`MAX_EPOCHS`], every second batch a rehearsal one — were chosen by the sim-to-real study
//! (docs/sim2real.md): with lr ÷ 10 and 10 epochs a recipe run barely moved on a target of a few
//! minutes, and training on the target alone did better. `finetune.wise_alpha` < 1 ends with the weight-space average of
//! the init and the fine-tuned weights (WiSE-FT, [`crate::model::interpolate`]); [`interpolate_runs`]
//! makes such an average of any two runs of one network.

use crate::config::{ExperimentConfig, OptimConfig};
use crate::error::{Error, Result};
use crate::training::{self, RunSummary, TrainOptions};
use std::path::Path;

/// The fine-tuning learning rate when the caller leaves it: the init run's × this.
pub const LR_FACTOR: f64 = 0.5;

/// The most epochs a fine-tuning takes when the caller leaves them (the init run's, at most
/// this). Its length should follow the target's few minutes, not the pretraining's: a 60-epoch
/// pretraining fine-tuned for 60 epochs scored as fine-tuned for 20 (docs/sim2real.md, within
/// the seeds' spread at every budget), at three times the cost.
pub const MAX_EPOCHS: usize = 20;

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
    /// The caller chose `cfg.optim.epochs`: keep it. Otherwise it is the init run's, at most
    /// [`MAX_EPOCHS`].
    pub epochs_given: bool,
}

/// Fine-tunes `init` (a run folder) with `cfg` (whose `out` is the new run). Network settings
/// come from the init run; data, schedule and losses from `cfg`, with the fine-tuning
/// defaults ([`LR_FACTOR`], the init's epochs up to [`MAX_EPOCHS`]) for what `opts` says the caller left.
pub fn finetune(cfg: &ExperimentConfig, init: &Path, opts: &FinetuneOptions) -> Result<RunSummary> {
    let src = ExperimentConfig::load(&init.join("config.json")).map_err(|e| {
        if opts.lr_given && opts.epochs_given {
            e
        } else {
            // The init run's lr and epochs are the defaults: say which run could not be read.
            Error::InitRun {
                init: init.to_path_buf(),
                source: Box::new(e),
            }
        }
    })?;
    let mut c = cfg.clone();
    default_schedule(&mut c.optim, &src.optim, opts);
    c.model = src.model.clone();
    c.features = src.features.clone();
    // A recorded dataset has no meta/layout.json: the run keeps the rig it was trained for.
    if c.data.layout.is_none() && crate::layout::Layout::find(&c.data.data_dir, None)?.is_none() {
        let own = init.join("layout.json");
        if own.is_file() {
            c.data.layout = Some(own);
        }
    }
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

/// The fine-tuning defaults for what the caller left: the init's lr × [`LR_FACTOR`] and its
/// epochs, at most [`MAX_EPOCHS`].
fn default_schedule(optim: &mut OptimConfig, init: &OptimConfig, opts: &FinetuneOptions) {
    if !opts.lr_given {
        optim.lr = init.lr * LR_FACTOR;
    }
    if !opts.epochs_given {
        optim.epochs = init.epochs.min(MAX_EPOCHS);
    }
}

/// Writes the run `out`: the weights `(1 − alpha)·from + alpha·to` of two runs of one network
/// (WiSE-FT with `from` the pretrained run and `to` its fine-tuned one; a model soup of two
/// seeds), with `to`'s config, network description and layout, and `interpolate.json` saying
/// what was mixed. Evaluate it as any run (`sneak-train eval --run OUT`).
pub fn interpolate_runs(from: &Path, to: &Path, alpha: f64, out: &Path) -> Result<()> {
    let cpu = burn::tensor::Device::flex();
    let a = crate::run::load_run(from, &cpu)?;
    let b = crate::run::load_run(to, &cpu)?;
    if a.spec != b.spec {
        return Err(Error::invalid(
            "from",
            from.display(),
            &format!(
                "its network {} differs from {}'s {}",
                a.spec.brief(),
                to.display(),
                b.spec.brief()
            ),
        ));
    }
    let net =
        crate::model::interpolate(&a.net, b.net, alpha).map_err(|source| Error::Interpolate {
            from: from.to_path_buf(),
            to: to.to_path_buf(),
            source,
        })?;
    std::fs::create_dir_all(out).map_err(Error::io(out))?;
    let mut config = b.config;
    config.out = out.to_path_buf();
    config.save_json(&out.join("config.json"))?;
    for f in ["net.json", "layout.json"] {
        let src = to.join(f);
        if src.is_file() {
            sneak_format::atomic::copy_atomic(&src, &out.join(f))?;
        }
    }
    crate::json::write_json(
        &out.join("interpolate.json"),
        &serde_json::json!({ "from": from, "to": to, "alpha": alpha }),
    )?;
    // The weights last: a folder with model.bpk is a finished run.
    crate::run::save_net(&net, &out.join("model.bpk"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn optim(lr: f64, epochs: usize) -> OptimConfig {
        OptimConfig {
            lr,
            epochs,
            ..OptimConfig::default()
        }
    }

    #[test]
    fn defaults_halve_the_init_lr_and_cap_its_epochs() {
        let left = FinetuneOptions::default();
        for (init_epochs, want) in [(8, 8), (20, 20), (60, MAX_EPOCHS)] {
            let mut o = optim(3e-3, 5);
            default_schedule(&mut o, &optim(1e-3, init_epochs), &left);
            assert_eq!(o.epochs, want, "init of {init_epochs} epochs");
            assert!((o.lr - 1e-3 * LR_FACTOR).abs() < 1e-15, "lr {}", o.lr);
        }
        // What the caller gave stays, even above the cap.
        let given = FinetuneOptions {
            lr_given: true,
            epochs_given: true,
            ..FinetuneOptions::default()
        };
        let mut o = optim(3e-3, 40);
        default_schedule(&mut o, &optim(1e-3, 60), &given);
        assert_eq!((o.lr, o.epochs), (3e-3, 40));
    }
}
