//! The training checkpoint, `RUN/checkpoint/`: weights, optimiser state and [`State`],
//! rewritten after every epoch so that `--resume` continues a killed run; and the weights a
//! fine-tuning run starts from.

use crate::config::ExperimentConfig;
use crate::error::{Error, Result};
use crate::json::{read_json, write_json};
use crate::model::{Net, NetSpec};
use crate::plot::EpochRow;
use crate::run::{RunMeta, load_weights, save_net, weights_path};
use burn::optim::decay::WeightDecayConfig;
use burn::optim::{AdamConfig, ModuleOptimizer};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Checkpoint state (`checkpoint/state.json`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
pub struct State {
    /// Completed epochs.
    pub epochs_done: usize,
    /// Optimiser steps so far.
    pub steps: usize,
    /// Per-epoch metrics.
    pub history: Vec<EpochRow>,
}

/// Adam with the config's coupled L2 weight decay (as torch's) and gradient clipping.
pub(super) fn optimizer(cfg: &ExperimentConfig) -> ModuleOptimizer {
    AdamConfig::new()
        .with_weight_decay(Some(WeightDecayConfig::new(cfg.optim.weight_decay)))
        .with_grad_clipping(
            cfg.optim
                .grad_clip
                .map(burn::optim::grad_clipping::GradientClippingConfig::Norm),
        )
        .init()
}

/// Loads the weights of the run `init` into `net` (fine-tuning); its network must be `spec`.
pub(super) fn init_from(net: Net, init: &Path, spec: &NetSpec) -> Result<Net> {
    let meta: RunMeta = read_json(&init.join("net.json"))?;
    if meta.spec != *spec {
        return Err(Error::invalid(
            "finetune.init",
            init.display(),
            &format!(
                "its network {} differs from this one {}",
                meta.spec.brief(),
                spec.brief()
            ),
        ));
    }
    load_weights(net, &weights_path(init))
}

/// Epochs a checkpoint says are done (0 without a readable state; [`resume`] reports a bad
/// one). A fresh stream starts rendering at that epoch's rooms.
pub(super) fn epochs_done(ckpt: &Path) -> usize {
    read_json::<State>(&ckpt.join("state.json")).map_or(0, |s| s.epochs_done)
}

/// Continues from `ckpt` when it holds a state: (state, weights, optimiser) as saved; else a
/// fresh state and `net`, `optim` unchanged. A state that cannot be read is an error.
pub(super) fn resume(
    ckpt: &Path,
    net: Net,
    optim: ModuleOptimizer,
    quiet: bool,
) -> Result<(State, Net, ModuleOptimizer)> {
    let state_path = ckpt.join("state.json");
    if !state_path.is_file() {
        if ckpt.join("model.bpk").is_file() && !quiet {
            eprintln!(
                "note: {} has weights but no state.json (the run stopped in its first epoch): \
                 starting at epoch 1",
                ckpt.display()
            );
        }
        return Ok((State::default(), net, optim));
    }
    // A checkpoint that cannot be read is an error, never a silent restart: the user
    // asked to continue, and starting over would overwrite what the run had learnt.
    let state = read_json(&state_path).map_err(|e| Error::Record {
        path: state_path.clone(),
        msg: format!(
            "the checkpoint's state cannot be read ({e}); delete {} to start over",
            ckpt.display()
        ),
    })?;
    let net = load_weights(net, &ckpt.join("model.bpk"))?;
    let op = ckpt.join("optim.bpk");
    let optim = optim.load(&op).map_err(|e| Error::Record {
        path: op.clone(),
        msg: format!("{e:?}"),
    })?;
    Ok((state, net, optim))
}

/// Writes the checkpoint after an epoch: weights, optimiser state, then `state.json`.
pub(super) fn save(ckpt: &Path, net: &Net, optim: &ModuleOptimizer, state: &State) -> Result<()> {
    save_net(net, &ckpt.join("model.bpk"))?;
    let op = ckpt.join("optim.bpk");
    let tmp = ckpt.join("optim.bpk.tmp");
    optim.save(&tmp).map_err(|e| Error::Record {
        path: tmp.clone(),
        msg: format!("{e:?}"),
    })?;
    std::fs::rename(&tmp, &op).map_err(Error::io(&op))?;
    write_json(&ckpt.join("state.json"), state)
}
