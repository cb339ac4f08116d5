//! The training flags shared by `pretrain`, `finetune` and `cv` ([`TrainArgs`]), the value
//! parsers of `--model` and `--features`, and the summary line every training command prints.

use anyhow::Result;
use clap::Args;
use sneak_train::config::ExperimentConfig;
use sneak_train::features::FeatureKind;
use sneak_train::model::ModelKind;
use sneak_train::training::{self, TrainOptions};
use std::path::PathBuf;

/// Parses `--model`.
pub fn parse_model(s: &str) -> std::result::Result<ModelKind, String> {
    ModelKind::parse(s)
        .ok_or_else(|| format!("unknown model {s:?}: use paper, small, compact or circular"))
}
/// Parses `--features`.
pub fn parse_features(s: &str) -> std::result::Result<FeatureKind, String> {
    FeatureKind::parse(s).ok_or_else(|| {
        format!("unknown feature set {s:?}: use paper, logmag-ipd, gcc-phat or srp-phat")
    })
}

/// Training flags; each overrides the TOML config (--config), whose defaults are the paper's.
#[derive(Args)]
pub struct TrainArgs {
    /// Dataset root (holds data.csv; clip folders or the compact form). Required unless the
    /// config or `pretrain --generate` streams the data.
    #[arg(long, value_name = "DIR")]
    pub data: Option<PathBuf>,
    /// Empty-room folder (default DIR/empty).
    #[arg(long, value_name = "DIR")]
    pub empty_dir: Option<PathBuf>,
    /// Mic layout file (JSON/TOML) [default: DIR/meta/layout.json; `finetune`: else the init
    /// run's layout.json].
    #[arg(long, value_name = "FILE")]
    pub layout: Option<PathBuf>,
    /// Held-out room(s) (the `room` field of `path`).
    #[arg(long = "test-room", num_args = 1.., value_name = "ROOM")]
    pub test_rooms: Vec<String>,
    /// Room(s) held out from training whose clips set the near/far decision threshold after
    /// training (the head's bias moves to the threshold a logistic fit on them gives).
    #[arg(long = "calibration-room", num_args = 1.., value_name = "ROOM")]
    pub calibration_rooms: Vec<String>,
    /// Run folder (checkpoints, curves, reports).
    #[arg(long, value_name = "RUN")]
    pub out: PathBuf,
    /// TOML experiment config (sections [data] [features] [model] [loss] [optim]); flags override it.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// paper | small | compact | circular.
    #[arg(long, value_parser = parse_model)]
    pub model: Option<ModelKind>,
    /// paper | logmag-ipd | gcc-phat | srp-phat.
    #[arg(long, value_parser = parse_features)]
    pub features: Option<FeatureKind>,
    /// Epochs (paper 75).
    #[arg(long)]
    pub epochs: Option<usize>,
    /// Batch size (paper 40).
    #[arg(long)]
    pub batch: Option<usize>,
    /// Learning rate (paper 1e-4).
    #[arg(long)]
    pub lr: Option<f64>,
    /// Steps per epoch at most.
    #[arg(long)]
    pub max_steps: Option<usize>,
    /// Person-row subsampling (paper 2).
    #[arg(long)]
    pub subsample: Option<usize>,
    /// Clip gradients to this L2 norm (paper: none).
    #[arg(long)]
    pub grad_clip: Option<f32>,
    /// Disable empty-room augmentation.
    #[arg(long)]
    pub no_aug: bool,
    /// Evaluate on the test room only at the end, not after every epoch.
    #[arg(long)]
    pub no_epoch_eval: bool,
    /// Seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Continue a killed run from OUT/checkpoint.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar or per-epoch lines.
    #[arg(long)]
    pub quiet: bool,
}

impl TrainArgs {
    /// The experiment config: `--config` (else the defaults) with the flags applied.
    pub fn config(&self) -> Result<ExperimentConfig> {
        self.checked(self.config_over(ExperimentConfig::default())?)
    }

    /// `c`, if it has data to train on: `--data`, or a `[generate]` section (streaming).
    pub fn checked(&self, c: ExperimentConfig) -> Result<ExperimentConfig> {
        if self.data.is_none() && c.generate.is_none() {
            anyhow::bail!(
                "--data DIR is required (the dataset folder; `pretrain --generate` streams rooms instead)"
            );
        }
        Ok(c)
    }

    /// The experiment config: `--config` if given, else `base`, with the flags applied.
    pub fn config_over(&self, base: ExperimentConfig) -> Result<ExperimentConfig> {
        let mut c = match &self.config {
            Some(p) => ExperimentConfig::load(p)?,
            None => base,
        };
        if let Some(d) = &self.data {
            c.data.data_dir = d.clone();
        }
        if self.empty_dir.is_some() {
            c.data.empty_dir = self.empty_dir.clone();
        }
        if self.layout.is_some() {
            c.data.layout = self.layout.clone();
        }
        if !self.test_rooms.is_empty() {
            c.data.test_rooms = self.test_rooms.clone();
        }
        if !self.calibration_rooms.is_empty() {
            c.data.calibration_rooms = self.calibration_rooms.clone();
        }
        c.out = self.out.clone();
        if let Some(m) = self.model {
            c.model.kind = m;
        }
        if let Some(f) = self.features {
            c.features.kind = f;
        }
        if let Some(v) = self.epochs {
            c.optim.epochs = v;
        }
        if let Some(v) = self.batch {
            c.optim.batch_size = v;
        }
        if let Some(v) = self.lr {
            c.optim.lr = v;
        }
        if self.max_steps.is_some() {
            c.optim.max_steps_per_epoch = self.max_steps;
        }
        if let Some(v) = self.subsample {
            c.data.subsample = v;
        }
        if self.grad_clip.is_some() {
            c.optim.grad_clip = self.grad_clip;
        }
        if self.no_aug {
            c.data.empty_aug = false;
        }
        if self.no_epoch_eval {
            c.optim.eval_every_epoch = false;
        }
        if let Some(s) = self.seed {
            c.optim.seed = s;
        }
        c.progress = !self.quiet;
        Ok(c)
    }
    /// The options beyond the config.
    pub fn opts(&self) -> TrainOptions {
        TrainOptions {
            resume: self.resume,
            quiet: self.quiet,
            ..Default::default()
        }
    }
}

/// Prints a finished run: its shape, then its held-out report.
pub fn print_summary(s: &training::RunSummary) {
    println!(
        "run {}: {} epochs, {} steps, {} train / {} test clips, {} mics, {} parameters",
        s.out.display(),
        s.epochs,
        s.steps,
        s.train_clips,
        s.test_clips,
        s.mics,
        s.params
    );
    if let Some(r) = &s.test {
        println!("{}", r.to_markdown());
    }
}
