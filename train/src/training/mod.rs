//! Training: `pretrain` on synthetic data, the shared loop used by `finetune` and `cv`.
//!
//! A run folder ([`crate::run`]) holds `config.json` (the [`ExperimentConfig`]), `net.json`
//! (what rebuilds the network: [`NetSpec`], feature set, pos_weight), `checkpoint/{model,optim}.bpk`
//! and `checkpoint/state.json` (rewritten after every epoch; `--resume` continues from them),
//! `model.bpk` (final weights), `metrics.csv` and `curves.png` (training curves), and
//! `eval.json` / `eval.md` (the final test-room report) plus `summary.json`.
//!
//! The loop is written by hand (burn's `SupervisedTraining` prints a line per batch without
//! the `tui` feature): Adam (coupled L2 weight decay, as torch's), the original's losses,
//! batches prepared on a background thread with rayon while the network trains.
//!
//! One file per job: `sets` the data of a run, `checkpoint` ([`State`], resume, the fine-tuning
//! start), `epoch` one pass over the training side; this file the loop around them.

mod checkpoint;
mod epoch;
mod sets;

pub use crate::run::{LoadedRun, RunMeta, load_run, load_weights};
pub use checkpoint::State;

use crate::config::ExperimentConfig;
use crate::data::ClipSet;
use crate::error::{Error, Result};
use crate::eval::{self, EvalReport};
use crate::json::write_json;
use crate::model::{Net, NetSpec};
use crate::plot::{self, EpochRow};
use crate::run::save_net;
use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::tensor::Device;
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Options beyond the config: resuming, initialising from another run, freezing.
#[derive(Clone, Debug, Default)]
pub struct TrainOptions {
    /// Continue from `out/checkpoint` if present.
    pub resume: bool,
    /// Initialise weights from this run's `model.bpk` (fine-tuning).
    pub init: Option<PathBuf>,
    /// Freeze the encoder (fine-tuning).
    pub freeze_encoder: bool,
    /// No progress bar and no per-epoch lines.
    pub quiet: bool,
}

/// What a training run returns.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunSummary {
    /// The run folder.
    pub out: PathBuf,
    /// Epochs completed.
    pub epochs: usize,
    /// Optimiser steps.
    pub steps: usize,
    /// Training clips.
    pub train_clips: usize,
    /// Test clips.
    pub test_clips: usize,
    /// Mics.
    pub mics: usize,
    /// Trainable parameters.
    pub params: usize,
    /// Last epoch's row.
    pub last: Option<EpochRow>,
    /// Final test report.
    pub test: Option<EvalReport>,
    /// The near/far logit (of the network before calibration) that the calibration rooms
    /// made the decision threshold (`data.calibration_rooms`; the saved network's head is
    /// shifted by it, so its logit 0 is that threshold).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub far_threshold_logit: Option<f64>,
}
/// Trains on the config's data with the paper's schedule: [`train`] with default options.
pub fn pretrain(cfg: &ExperimentConfig) -> Result<RunSummary> {
    train(cfg, &TrainOptions::default())
}

/// The training loop shared by `pretrain`, `finetune` and `cv`.
pub fn train(cfg: &ExperimentConfig, opts: &TrainOptions) -> Result<RunSummary> {
    cfg.validate()?;
    let out = cfg.out.clone();
    let ckpt = out.join("checkpoint");
    std::fs::create_dir_all(&ckpt).map_err(Error::io(&ckpt))?;
    let tty = std::io::stderr().is_terminal() && cfg.progress && !opts.quiet;
    // Where a resumed run continues: a fresh stream starts rendering at that epoch's rooms.
    let first_epoch = if opts.resume {
        checkpoint::epochs_done(&ckpt)
    } else {
        0
    };
    let mut data = sets::prepare(cfg, &out, first_epoch, tty)?;
    let (mics, pos_weight) = (data.mics, data.pos_weight);
    let featurizer = data.featurizer.clone();
    let test_set = data.test.clone();

    let spec = NetSpec::for_featurizer(cfg.model.clone(), &featurizer);
    let device = crate::backend::train_device();
    let (mut state, mut net, mut optim) = start_net(cfg, opts, &spec, &device, &ckpt)?;
    cfg.save_json(&out.join("config.json"))?;
    let test_rooms = data.test_rooms.clone();
    let meta = run_meta(cfg, &spec, pos_weight, &data.all_rooms, &test_rooms);
    write_json(&out.join("net.json"), &meta)?;
    let rehearsal = (opts.init.is_some())
        .then(|| data.rehearsal.clone().map(|r| (r, cfg.finetune.rehearsal)))
        .flatten();
    let epochs = epoch::Epochs {
        cfg,
        device: &device,
        pos_weight,
        tty,
        rehearsal,
    };
    let eval_device = crate::backend::device();
    let o = &cfg.optim;
    let eval_opts = eval::EvalOptions {
        batch: o.test_batch_size,
        drop_last: false,
        device: &eval_device,
        loss: &cfg.loss,
        pos_weight,
    };
    // The held-out report of the network as it is (validation mode, every clip kept).
    let evaluate = |name: &str, net: &Net, ts: &Arc<ClipSet>| {
        eval::evaluate_net(name, &net.valid(), ts.clone(), &test_rooms, &eval_opts)
    };
    let mut train_set = data.train.clone();
    // Fine-tuning never ends worse than its init on the target's training clips: the init's
    // loss there is the bar the final weights must clear (else the init is kept).
    let guard = match (&opts.init, cfg.finetune.keep_better, state.epochs_done) {
        (Some(_), true, 0) => Some((net.clone(), training_loss(&evaluate, &net, &data.train)?)),
        _ => None,
    };
    for epoch in state.epochs_done..o.epochs {
        train_set = data.side_for(epoch, first_epoch)?;
        let (trained, mut row) = epochs.run(&train_set, epoch, net, &mut optim, &mut state)?;
        net = trained;
        let last_epoch = epoch + 1 == o.epochs;
        if let Some(ts) = &test_set
            && (o.eval_every_epoch || last_epoch)
        {
            set_test_scores(&mut row, &evaluate("epoch", &net, ts)?);
        }
        if !opts.quiet {
            eprintln!("{}", epoch_line(&row, epoch, o.epochs));
            if let Some(line) = data.status_line() {
                eprintln!("  {line}");
            }
        }
        state.history.push(row);
        state.epochs_done = epoch + 1;
        save_epoch(&out, &ckpt, &net, &optim, &state)?;
    }
    if let Some(init) = &opts.init
        && cfg.finetune.wise_alpha < 1.0
    {
        // WiSE-FT: back towards the init's weights (read again: a resumed run holds none).
        let pre = checkpoint::init_from(spec.init(&device), init, &spec)?;
        net = crate::model::interpolate(&pre, net, cfg.finetune.wise_alpha).map_err(|source| {
            Error::Interpolate {
                from: init.clone(),
                to: out.clone(),
                source,
            }
        })?;
    }
    if let Some(guard) = guard {
        net = keep_better(guard, net, &evaluate, &data.train, opts.quiet)?;
    }
    let mut far_threshold_logit = None;
    if let Some(cal) = &data.calibration {
        let (calibrated, t) = crate::calibrate::calibrate_far(net, cal, &eval_opts)?;
        (net, far_threshold_logit) = (calibrated, t);
        if let (Some(t), false) = (t, opts.quiet) {
            eprintln!(
                "near/far threshold from the calibration rooms ({}): logit {t:.3}, P(far) {:.3}",
                cfg.data.calibration_rooms.join(", "),
                crate::predict::sigmoid(t as f32)
            );
        }
    }
    save_net(&net, &out.join("model.bpk"))?;
    let test = match &test_set {
        Some(ts) => Some(write_eval(&out, evaluate(&run_name(&out), &net, ts)?)?),
        None => None,
    };
    let summary = run_summary(
        &out,
        &state,
        &train_set,
        test_set.as_ref(),
        mics,
        &net,
        (test, far_threshold_logit),
    );
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}

/// The test room scores of an epoch's report into its row (NaN where the report has none).
fn set_test_scores(row: &mut EpochRow, r: &EvalReport) {
    row.test_loss = r.loss.unwrap_or(f64::NAN);
    row.test_mae_deg = r.overall.mae_deg.unwrap_or(f64::NAN);
    row.test_presence_acc = r.overall.presence_acc.unwrap_or(f64::NAN);
}

/// After each epoch: the checkpoint (weights, optimiser, state), `metrics.csv` and
/// `curves.png`.
fn save_epoch(
    out: &Path,
    ckpt: &Path,
    net: &Net,
    optim: &ModuleOptimizer,
    state: &State,
) -> Result<()> {
    checkpoint::save(ckpt, net, optim, state)?;
    plot::write_csv(&out.join("metrics.csv"), &state.history)?;
    plot::write_png(&out.join("curves.png"), &state.history)?;
    Ok(())
}

/// What the run returns and writes to `summary.json`.
fn run_summary(
    out: &Path,
    state: &State,
    train_set: &ClipSet,
    test_set: Option<&Arc<ClipSet>>,
    mics: usize,
    net: &Net,
    (test, far_threshold_logit): (Option<EvalReport>, Option<f64>),
) -> RunSummary {
    RunSummary {
        out: out.to_path_buf(),
        epochs: state.epochs_done,
        steps: state.steps,
        train_clips: train_set.len(),
        test_clips: test_set.map_or(0, |t| t.len()),
        mics,
        params: crate::model::trainable_params(net),
        last: state.history.last().cloned(),
        test,
        far_threshold_logit,
    }
}

/// The network to train with its optimiser and loop state: fresh from the seed, initialised
/// from `opts.init`, continued from `ckpt` (`opts.resume`), and with its encoder frozen
/// (`opts.freeze_encoder`), in that order.
fn start_net(
    cfg: &ExperimentConfig,
    opts: &TrainOptions,
    spec: &NetSpec,
    device: &Device,
    ckpt: &Path,
) -> Result<(State, Net, ModuleOptimizer)> {
    // The initial weights are drawn on the CPU whatever the device, so one seed gives one network
    // on every backend (a GPU runtime has a random generator of its own), then copied over.
    let cpu = Device::flex().autodiff();
    cpu.seed(cfg.optim.seed);
    let mut net = spec.init(&cpu);
    if *device != cpu {
        net = crate::run::to_device(net, spec, device)?;
    }
    if let Some(init) = &opts.init {
        net = checkpoint::init_from(net, init, spec)?;
    }
    let mut optim = checkpoint::optimizer(cfg);
    let mut state = State::default();
    if opts.resume {
        (state, net, optim) = checkpoint::resume(ckpt, net, optim, opts.quiet)?;
    }
    if opts.freeze_encoder {
        net = net.freeze_encoder();
    }
    Ok((state, net, optim))
}

/// What `net.json` records to rebuild the network: its shape, features, pos_weight and the
/// rooms it trained on (every room not held out) and was tested on.
fn run_meta(
    cfg: &ExperimentConfig,
    spec: &NetSpec,
    pos_weight: f32,
    all_rooms: &[String],
    test_rooms: &[String],
) -> RunMeta {
    RunMeta {
        spec: spec.clone(),
        features: cfg.features.kind,
        pos_weight,
        train_rooms: (all_rooms.iter())
            .filter(|r| !test_rooms.contains(r))
            .cloned()
            .collect(),
        test_rooms: test_rooms.to_vec(),
    }
}

/// `finetune.keep_better`: the init's weights when the trained ones end with a higher loss
/// on the training clips than the init's (`guard`), else the trained ones.
fn keep_better(
    (init_net, init_loss): (Net, f64),
    net: Net,
    evaluate: &impl Fn(&str, &Net, &Arc<ClipSet>) -> Result<EvalReport>,
    train: &Arc<ClipSet>,
    quiet: bool,
) -> Result<Net> {
    let final_loss = training_loss(evaluate, &net, train)?;
    if final_loss > init_loss {
        if !quiet {
            eprintln!(
                "note: fine-tuning ended with a higher loss on the training clips ({final_loss:.4}) \
                 than its init ({init_loss:.4}): keeping the init weights (finetune.keep_better)"
            );
        }
        return Ok(init_net);
    }
    Ok(net)
}

/// The loss of `net` on a training side, every clip as it is (no augmentation).
fn training_loss(
    evaluate: &impl Fn(&str, &Net, &Arc<ClipSet>) -> Result<EvalReport>,
    net: &Net,
    train: &Arc<ClipSet>,
) -> Result<f64> {
    let r = evaluate("train", net, train)?;
    r.loss
        .ok_or_else(|| Error::Empty("no loss on the training clips".into()))
}

/// The per-epoch progress line.
fn epoch_line(row: &EpochRow, epoch: usize, epochs: usize) -> String {
    format!(
        "epoch {}/{}: train loss {:.4} (angle {:.0} px), test MAE {:.1}°, presence acc {:.3}, {:.1} samples/s ({:.1} s of {:.1} s waiting for data)",
        epoch + 1,
        epochs,
        row.train_loss,
        row.train_angle_px,
        row.test_mae_deg,
        row.test_presence_acc,
        row.samples_per_s,
        row.data_wait_s,
        row.seconds
    )
}

/// The run's name in reports: its folder's name.
fn run_name(out: &std::path::Path) -> String {
    out.file_name()
        .map_or("run".into(), |s| s.to_string_lossy().to_string())
}

/// Writes the final held-out report as `eval.json` and `eval.md`.
fn write_eval(out: &std::path::Path, r: EvalReport) -> Result<EvalReport> {
    write_json(&out.join("eval.json"), &r)?;
    let md = out.join("eval.md");
    std::fs::write(&md, r.to_markdown()).map_err(Error::io(&md))?;
    Ok(r)
}
