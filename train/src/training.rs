//! Training: `pretrain` on synthetic data, the shared loop used by `finetune` and `cv`.
//!
//! A run folder holds `config.json` (the [`ExperimentConfig`]), `net.json` (what rebuilds the
//! network: [`NetSpec`], feature set, pos_weight), `checkpoint/{model,optim}.bpk` and
//! `checkpoint/state.json` (rewritten after every epoch; `--resume` continues from them),
//! `model.bpk` (final weights), `metrics.csv` and `curves.png` (training curves), and
//! `eval.json` / `eval.md` (the final test-room report) plus `summary.json`.
//!
//! The loop is written by hand (burn's `SupervisedTraining` prints a line per batch without
//! the `tui` feature): Adam (coupled L2 weight decay, as torch's), the original's losses,
//! batches prepared on a background thread with rayon while the network trains.

use crate::config::ExperimentConfig;
use crate::data::{self, ClipSet, Loader};
use crate::error::{Error, Result};
use crate::eval::{self, EvalReport};
use crate::features::FeatureKind;
use crate::loss;
use crate::model::{Net, NetSpec};
use crate::plot::{self, EpochRow};
use burn::module::Module;
use burn::optim::decay::WeightDecayConfig;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// What `net.json` records.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunMeta {
    /// Network shape.
    pub spec: NetSpec,
    /// Feature set.
    pub features: FeatureKind,
    /// Presence pos_weight used in training.
    pub pos_weight: f32,
    /// Training rooms.
    pub train_rooms: Vec<String>,
    /// Held-out rooms.
    pub test_rooms: Vec<String>,
}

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
}

/// A run loaded back: config, network spec and weights.
pub struct LoadedRun {
    /// The run's config.
    pub config: ExperimentConfig,
    /// The network spec.
    pub spec: NetSpec,
    /// The network with its final (or last checkpoint) weights.
    pub net: Net,
    /// Presence pos_weight used in training.
    pub pos_weight: f32,
    /// The mic layout the run was trained for (`RUN/layout.json`), if it used one.
    pub layout: Option<crate::layout::Layout>,
}

impl LoadedRun {
    /// Mics of the recordings the run reads: the layout's for `gcc-phat` (whose network sees
    /// pairs), else the network's mic count.
    pub fn rig_mics(&self) -> usize {
        match (&self.layout, self.config.features.kind) {
            (Some(l), FeatureKind::GccPhat | FeatureKind::SrpPhat) => l.mics.len(),
            _ => self.spec.mics,
        }
    }

    /// The run's features, bound to its own layout.
    pub fn featurizer(&self) -> Result<crate::featurizer::Featurizer> {
        crate::featurizer::Featurizer::new(
            &self.config.features,
            self.rig_mics(),
            self.layout.as_ref(),
        )
    }
}

fn read_json<T: serde::de::DeserializeOwned>(p: &Path) -> Result<T> {
    let s = std::fs::read_to_string(p).map_err(Error::io(p))?;
    serde_json::from_str(&s).map_err(|e| Error::Config {
        path: p.into(),
        msg: e.to_string(),
    })
}

fn write_json<T: Serialize>(p: &Path, v: &T) -> Result<()> {
    let s = serde_json::to_string_pretty(v).map_err(|e| Error::Numeric(e.to_string()))?;
    let tmp = p.with_extension("json.tmp");
    std::fs::write(&tmp, s).map_err(Error::io(&tmp))?;
    std::fs::rename(&tmp, p).map_err(Error::io(p))
}

fn save_net(net: &Net, p: &Path) -> Result<()> {
    let tmp = p.with_extension("bpk.tmp");
    net.clone()
        .into_record()
        .save(&tmp)
        .map_err(|e| Error::Record {
            path: tmp.clone(),
            msg: format!("{e:?}"),
        })?;
    std::fs::rename(&tmp, p).map_err(Error::io(p))
}

/// Loads weights into `net` from a `.bpk` record. A record holding a NaN or infinite value
/// (a corrupt file: one flipped bit in an exponent is enough) is an error naming the
/// parameter, never a network that predicts NaN.
pub fn load_weights(net: Net, p: &Path) -> Result<Net> {
    let net = net.try_load_file(p).map_err(|e| Error::Record {
        path: p.into(),
        msg: format!("{e:?}"),
    })?;
    if let Some((param, index, value)) = first_non_finite_param(&net) {
        return Err(Error::Record {
            path: p.into(),
            msg: format!(
                "parameter `{param}` holds {value} at element {index}: the file is corrupt"
            ),
        });
    }
    Ok(net)
}

/// The first NaN/inf float in `net`'s parameters and buffers: (module path, index, value).
fn first_non_finite_param(net: &Net) -> Option<(String, usize, f32)> {
    struct V {
        stack: Vec<String>,
        found: Option<(String, usize, f32)>,
    }
    impl burn::module::ModuleVisitor for V {
        fn enter_module(&mut self, name: &str, _container_type: &str) {
            self.stack.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.stack.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            if self.found.is_some() {
                return;
            }
            let data = param.val().into_data();
            if let Some((i, v)) = data.iter::<f32>().enumerate().find(|(_, v)| !v.is_finite()) {
                self.found = Some((self.stack.join("."), i, v));
            }
        }
    }
    let mut v = V {
        stack: Vec::new(),
        found: None,
    };
    net.visit(&mut v);
    v.found
}

/// Loads a run: `config.json`, `net.json`, and `model.bpk` (else `checkpoint/model.bpk`).
pub fn load_run(dir: &Path, device: &Device) -> Result<LoadedRun> {
    let config: ExperimentConfig = read_json(&dir.join("config.json"))?;
    let meta: RunMeta = read_json(&dir.join("net.json"))?;
    // A corrupt net.json can ask for any size: check it before allocating the network.
    meta.spec.validate().map_err(|e| Error::Config {
        path: dir.join("net.json"),
        msg: format!("spec: {e}"),
    })?;
    let mut w = dir.join("model.bpk");
    if !w.is_file() {
        w = dir.join("checkpoint").join("model.bpk");
    }
    let net = load_weights(meta.spec.init(device), &w)?;
    let lp = dir.join("layout.json");
    let layout = if lp.is_file() {
        Some(crate::layout::Layout::load(&lp)?)
    } else {
        None
    };
    Ok(LoadedRun {
        config,
        spec: meta.spec,
        net,
        pos_weight: meta.pos_weight,
        layout,
    })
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

    let rows = data::read_csv(&cfg.data.data_dir, cfg.data.depth_threshold)?;
    let all_rooms = data::rooms(&rows);
    let (train_side, test_side) = data::split(rows, &cfg.data)?;
    if train_side.clips.is_empty() {
        return Err(Error::Empty(
            "the training split is empty (every room is held out?)".into(),
        ));
    }
    let mics = data::dataset_mics(&cfg.data.data_dir, &train_side.clips)?;
    let (featurizer, symmetries, layout) =
        crate::featurizer::for_data(&cfg.features, &cfg.data, mics, None)?;
    if let Some(l) = &layout {
        // The run keeps the rig it was trained for: eval on another dataset needs nothing else.
        l.save_json(&out.join("layout.json"))?;
    }
    let pos_weight = cfg.loss.cls_pos_weight.unwrap_or(train_side.pos_weight);
    let train_set = Arc::new(ClipSet::new(
        &cfg.data,
        train_side.clips,
        &featurizer,
        symmetries,
        true,
    )?);
    let test_set = if test_side.clips.is_empty() {
        None
    } else {
        let tta = crate::featurizer::tta(&cfg.model, &featurizer, layout.as_ref());
        Some(Arc::new(
            ClipSet::new(&cfg.data, test_side.clips, &featurizer, Vec::new(), false)?.with_tta(tta),
        ))
    };

    let spec = NetSpec::for_shape(cfg.model.clone(), featurizer.shape());
    let device = crate::backend::train_device();
    device.seed(cfg.optim.seed);
    let mut net = spec.init(&device);
    if let Some(init) = &opts.init {
        let meta: RunMeta = read_json(&init.join("net.json"))?;
        if meta.spec != spec {
            return Err(Error::invalid(
                "finetune.init",
                init.display(),
                &format!(
                    "its network ({:?}, {} mics, {} ch) differs from this one ({:?}, {mics} mics, {} ch)",
                    meta.spec.model.kind,
                    meta.spec.mics,
                    meta.spec.in_channels,
                    spec.model.kind,
                    spec.in_channels
                ),
            ));
        }
        let mut w = init.join("model.bpk");
        if !w.is_file() {
            w = init.join("checkpoint").join("model.bpk");
        }
        net = load_weights(net, &w)?;
    }
    let mut optim = AdamConfig::new()
        .with_weight_decay(Some(WeightDecayConfig::new(cfg.optim.weight_decay)))
        .with_grad_clipping(
            cfg.optim
                .grad_clip
                .map(burn::optim::grad_clipping::GradientClippingConfig::Norm),
        )
        .init();
    let mut state = State::default();
    let state_path = ckpt.join("state.json");
    if opts.resume && state_path.is_file() {
        // A checkpoint that cannot be read is an error, never a silent restart: the user
        // asked to continue, and starting over would overwrite what the run had learnt.
        state = read_json(&state_path).map_err(|e| Error::Record {
            path: state_path.clone(),
            msg: format!(
                "the checkpoint's state cannot be read ({e}); delete {} to start over",
                ckpt.display()
            ),
        })?;
        net = load_weights(net, &ckpt.join("model.bpk"))?;
        let op = ckpt.join("optim.bpk");
        optim = optim.load(&op).map_err(|e| Error::Record {
            path: op.clone(),
            msg: format!("{e:?}"),
        })?;
    }
    if opts.resume && !state_path.is_file() && ckpt.join("model.bpk").is_file() && !opts.quiet {
        eprintln!(
            "note: {} has weights but no state.json (the run stopped in its first epoch): \
             starting at epoch 1",
            ckpt.display()
        );
    }
    if opts.freeze_encoder {
        net = net.freeze_encoder();
    }
    cfg.save_json(&out.join("config.json"))?;
    let test_rooms = cfg.data.test_rooms.clone();
    let meta = RunMeta {
        spec: spec.clone(),
        features: cfg.features.kind,
        pos_weight,
        train_rooms: all_rooms
            .iter()
            .filter(|r| !test_rooms.contains(r))
            .cloned()
            .collect(),
        test_rooms: test_rooms.clone(),
    };
    write_json(&out.join("net.json"), &meta)?;

    let tty = std::io::stderr().is_terminal() && cfg.progress && !opts.quiet;
    let eval_device = crate::backend::device();
    let o = &cfg.optim;
    for epoch in state.epochs_done..o.epochs {
        let order = data::epoch_order(train_set.len(), o.seed, epoch, true);
        let augment = (train_set.aug.is_some() || !train_set.symmetries.is_empty())
            .then_some((o.seed, epoch));
        let loader = Loader::new(
            train_set.clone(),
            order,
            o.batch_size,
            true,
            augment,
            o.max_steps_per_epoch,
        );
        let n_batches = loader.n_batches;
        if n_batches == 0 {
            return Err(Error::Empty(format!(
                "{} training clips give no full batch of {} (drop_last); lower optim.batch_size",
                train_set.len(),
                o.batch_size
            )));
        }
        let bar = if tty {
            indicatif::ProgressBar::new(n_batches as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "epoch {prefix} [{bar:30}] {pos}/{len} {msg} ETA {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(format!("{}/{}", epoch + 1, o.epochs));
        let t0 = Instant::now();
        let (mut s_tot, mut s_ang, mut s_far, mut s_pres, mut n) =
            (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0usize);
        let mut wait = 0.0f64;
        let mut tw = Instant::now();
        for hb in loader {
            let mut hb = hb?;
            wait += tw.elapsed().as_secs_f64();
            let (x, e) = eval::batch_tensors(&mut hb, &device);
            let t = |v: &Vec<f32>| Tensor::<1>::from_floats(v.as_slice(), &device);
            let out_t = net.forward(x, e);
            let l = loss::losses(
                &out_t,
                t(&hb.theta),
                t(&hb.person),
                t(&hb.far),
                &cfg.loss,
                pos_weight,
            );
            let total: f32 = l.total.clone().into_scalar();
            if !total.is_finite() {
                return Err(Error::Numeric(format!(
                    "loss is {total} at epoch {} step {}",
                    epoch + 1,
                    state.steps + 1
                )));
            }
            s_tot += total as f64;
            s_ang += l.angle_px.clone().into_scalar::<f32>() as f64;
            s_far += l.far.clone().into_scalar::<f32>() as f64;
            s_pres += l.presence.clone().into_scalar::<f32>() as f64;
            n += 1;
            let grads = GradientsParams::from_grads(l.total.backward(), &net);
            net = optim.step(o.lr, net, grads);
            state.steps += 1;
            bar.set_message(format!(
                "loss {:.4} (angle {:.0} px)",
                s_tot / n as f64,
                s_ang / n as f64
            ));
            bar.inc(1);
            tw = Instant::now();
        }
        bar.finish_and_clear();
        let secs = t0.elapsed().as_secs_f64();
        let mut row = EpochRow {
            epoch: epoch + 1,
            step: state.steps,
            train_loss: s_tot / n as f64,
            train_angle_px: s_ang / n as f64,
            train_far: s_far / n as f64,
            train_presence: s_pres / n as f64,
            test_loss: f64::NAN,
            test_mae_deg: f64::NAN,
            test_presence_acc: f64::NAN,
            seconds: secs,
            data_wait_s: wait,
            samples_per_s: (n * o.batch_size) as f64 / secs,
        };
        let last_epoch = epoch + 1 == o.epochs;
        if let Some(ts) = &test_set {
            if o.eval_every_epoch || last_epoch {
                let r = eval::evaluate_net(
                    "epoch",
                    &net.valid(),
                    ts.clone(),
                    &test_rooms,
                    o.test_batch_size,
                    false,
                    &eval_device,
                    &cfg.loss,
                    pos_weight,
                )?;
                row.test_loss = r.loss.unwrap_or(f64::NAN);
                row.test_mae_deg = r.overall.mae_deg.unwrap_or(f64::NAN);
                row.test_presence_acc = r.overall.presence_acc.unwrap_or(f64::NAN);
            }
        }
        if !opts.quiet {
            eprintln!(
                "epoch {}/{}: train loss {:.4} (angle {:.0} px), test MAE {:.1}°, presence acc {:.3}, {:.1} samples/s ({:.1} s of {:.1} s waiting for data)",
                epoch + 1,
                o.epochs,
                row.train_loss,
                row.train_angle_px,
                row.test_mae_deg,
                row.test_presence_acc,
                row.samples_per_s,
                row.data_wait_s,
                row.seconds
            );
        }
        state.history.push(row);
        state.epochs_done = epoch + 1;
        save_net(&net, &ckpt.join("model.bpk"))?;
        let op = ckpt.join("optim.bpk");
        let tmp = ckpt.join("optim.bpk.tmp");
        optim.save(&tmp).map_err(|e| Error::Record {
            path: tmp.clone(),
            msg: format!("{e:?}"),
        })?;
        std::fs::rename(&tmp, &op).map_err(Error::io(&op))?;
        write_json(&state_path, &state)?;
        plot::write_csv(&out.join("metrics.csv"), &state.history)?;
        plot::write_png(&out.join("curves.png"), &state.history)?;
    }
    save_net(&net, &out.join("model.bpk"))?;
    let test = match &test_set {
        Some(ts) => {
            let name = out
                .file_name()
                .map_or("run".into(), |s| s.to_string_lossy().to_string());
            let r = eval::evaluate_net(
                &name,
                &net.valid(),
                ts.clone(),
                &test_rooms,
                o.test_batch_size,
                false,
                &eval_device,
                &cfg.loss,
                pos_weight,
            )?;
            write_json(&out.join("eval.json"), &r)?;
            std::fs::write(out.join("eval.md"), r.to_markdown())
                .map_err(Error::io(out.join("eval.md")))?;
            Some(r)
        }
        None => None,
    };
    let summary = RunSummary {
        out: out.clone(),
        epochs: state.epochs_done,
        steps: state.steps,
        train_clips: train_set.len(),
        test_clips: test_set.as_ref().map_or(0, |t| t.len()),
        mics,
        params: crate::model::trainable_params(&net),
        last: state.history.last().cloned(),
        test,
    };
    write_json(&out.join("summary.json"), &summary)?;
    Ok(summary)
}
