//! `sneak-train`: parses arguments and calls the library. See `docs/train.md`.

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};
use sneak_train::config::ExperimentConfig;
use sneak_train::features::FeatureKind;
use sneak_train::model::{ModelConfig, ModelKind, NetSpec};
use sneak_train::training::TrainOptions;
use sneak_train::{baselines, bench, cv, eval, finetune, fixture, predict, training};
use std::path::PathBuf;
use std::process::ExitCode;

#[cfg(feature = "ablate")]
mod cmd_ablate;
mod cmd_compare;

/// Train and evaluate acoustic person localisation ("The Un-Kidnappable Robot", ICRA 2024) on
/// datasets in the Robot Kidnapper layout: DIR/data.csv + DIR/<path>/audio.wav, empty-room
/// recordings in DIR/empty/ (empty_aug.csv, <emptycond>.wav), optional DIR/meta/layout.json.
///
/// Quick start (CPU, minutes):
///   sneak-train fixture --out /tmp/fx --per-bucket 8 --empty-per-robot 4
///   sneak-train pretrain --data /tmp/fx --test-room room-c --model small --features logmag-ipd \
///       --epochs 20 --batch 16 --lr 1e-3 --grad-clip 1.0 --subsample 1 --out runs/fx
///   sneak-train eval --run runs/fx --data /tmp/fx --test-room room-c
///   sneak-train baselines --data /tmp/fx --test-room room-c --subsample 1
#[derive(Parser)]
#[command(name = "sneak-train", version, about, long_about, verbatim_doc_comment)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Train from scratch (e.g. on synthetic data), holding out --test-room.
    Pretrain(TrainArgs),
    /// Continue training a run (--init) on other (e.g. recorded) data: lr ÷ 10 and 10 epochs unless given.
    Finetune {
        /// The pretrained run folder.
        #[arg(long, value_name = "RUN")]
        init: PathBuf,
        /// Freeze the shared per-mic encoder and the back-sub branch.
        #[arg(long)]
        freeze_encoder: bool,
        #[command(flatten)]
        train: TrainArgs,
    },
    /// Leave-one-room-out cross-validation over all rooms (or --rooms); runs go to OUT/<room>/.
    Cv {
        /// Rooms to hold out in turn (default: every room of data.csv).
        #[arg(long, num_args = 1.., value_name = "ROOM")]
        rooms: Vec<String>,
        #[command(flatten)]
        train: TrainArgs,
    },
    /// Evaluate a run on a test room: the paper's per-bucket table as Markdown (stdout) and JSON.
    Eval {
        /// The run folder.
        #[arg(long, value_name = "RUN")]
        run: PathBuf,
        /// Dataset root.
        #[arg(long, value_name = "DIR")]
        data: PathBuf,
        /// Empty-room folder (default DIR/empty).
        #[arg(long, value_name = "DIR")]
        empty_dir: Option<PathBuf>,
        /// Held-out room(s).
        #[arg(long = "test-room", required = true, num_args = 1.., value_name = "ROOM")]
        test_rooms: Vec<String>,
        /// Also write the report as JSON.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
        /// Batch size.
        #[arg(long, default_value_t = 16)]
        batch: usize,
        /// Drop the last partial batch, as the original's test loader does.
        #[arg(long)]
        drop_last: bool,
    },
    /// Table I baselines on a test room: uniform, constant front and GCC-PHAT (oracle pair), SRP-PHAT.
    Baselines {
        /// Dataset root.
        #[arg(long, value_name = "DIR")]
        data: PathBuf,
        /// Held-out room(s).
        #[arg(long = "test-room", required = true, num_args = 1.., value_name = "ROOM")]
        test_rooms: Vec<String>,
        /// Mic layout (JSON/TOML: {"mics":[{"position":[x,y,z]},…]}, metres, x fwd, y left, z up).
        #[arg(long, value_name = "FILE")]
        layout: Option<PathBuf>,
        /// Person-row subsampling (as training).
        #[arg(long, default_value_t = 2)]
        subsample: usize,
        /// Also write the reports as JSON.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
        /// Seed of the uniform baseline.
        #[arg(long, default_value_t = 0)]
        seed: u64,
    },
    /// Slide a 1-s window (0.25-s hop) over a multichannel WAV; print θ, near/far, presence per window.
    Predict {
        /// The run folder.
        #[arg(long, value_name = "RUN")]
        run: PathBuf,
        /// The recording (any hound-readable WAV with the run's channel count).
        #[arg(value_name = "AUDIO.wav")]
        audio: PathBuf,
        /// Hop between windows, seconds.
        #[arg(long, default_value_t = 0.25)]
        hop: f64,
        /// Empty-room recording for the background profile (default: the recording's first 20 s).
        #[arg(long, value_name = "FILE")]
        empty: Option<PathBuf>,
        /// Repeat the whole inference N times and report windows/s (benchmark).
        #[arg(long, default_value_t = 1)]
        repeat: usize,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Print a model's layer summary and parameter count.
    Info {
        /// paper | small | compact | circular.
        #[arg(long, default_value = "paper", value_parser = parse_model)]
        model: ModelKind,
        /// Mic count (ignored with --layout).
        #[arg(long, default_value_t = 4)]
        mics: usize,
        /// paper | logmag-ipd | gcc-phat | srp-phat (sets the input channels per mic).
        #[arg(long, default_value = "paper", value_parser = parse_features)]
        features: FeatureKind,
        /// Mic layout file (JSON/TOML, e.g. a dataset's meta/layout.json); gcc-phat needs one.
        #[arg(long, value_name = "FILE")]
        layout: Option<PathBuf>,
        /// Without the learned background subtraction.
        #[arg(long)]
        no_backsub: bool,
    },
    /// Benchmark training samples/s and inference windows/s on random inputs.
    Bench {
        /// paper | small.
        #[arg(long, default_value = "paper", value_parser = parse_model)]
        model: ModelKind,
        /// Mic count.
        #[arg(long, default_value_t = 4)]
        mics: usize,
        /// Training batch.
        #[arg(long, default_value_t = 4)]
        batch: usize,
        /// Timed training steps (after one warm-up).
        #[arg(long, default_value_t = 3)]
        steps: usize,
        /// Also write JSON.
        #[arg(long, value_name = "FILE")]
        json: Option<PathBuf>,
    },
    // No doc comment: it would replace the long help (with its example) that CompareArgs carries.
    Compare(cmd_compare::CompareArgs),
    // No doc comment: it would replace the long help (with its example) that AblateArgs carries.
    #[cfg(feature = "ablate")]
    Ablate(cmd_ablate::AblateArgs),
    /// Write the small synthetic fixture dataset (for the quick start and tests).
    Fixture {
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Number of rooms (room-a, room-b, …).
        #[arg(long, default_value_t = 3)]
        rooms: usize,
        /// Person clips per room × movement × robot state.
        #[arg(long, default_value_t = 6)]
        per_bucket: usize,
        /// Empty clips per room × robot state.
        #[arg(long, default_value_t = 6)]
        empty_per_robot: usize,
        /// Seed.
        #[arg(long, default_value_t = 7)]
        seed: u64,
    },
}

fn parse_model(s: &str) -> std::result::Result<ModelKind, String> {
    ModelKind::parse(s)
        .ok_or_else(|| format!("unknown model {s:?}: use paper, small, compact or circular"))
}
fn parse_features(s: &str) -> std::result::Result<FeatureKind, String> {
    FeatureKind::parse(s).ok_or_else(|| {
        format!("unknown feature set {s:?}: use paper, logmag-ipd, gcc-phat or srp-phat")
    })
}

/// Training flags; each overrides the TOML config (--config), whose defaults are the paper's.
#[derive(Args)]
struct TrainArgs {
    /// Dataset root (holds data.csv).
    #[arg(long, value_name = "DIR")]
    data: PathBuf,
    /// Empty-room folder (default DIR/empty).
    #[arg(long, value_name = "DIR")]
    empty_dir: Option<PathBuf>,
    /// Held-out room(s) (the `room` field of `path`).
    #[arg(long = "test-room", num_args = 1.., value_name = "ROOM")]
    test_rooms: Vec<String>,
    /// Run folder (checkpoints, curves, reports).
    #[arg(long, value_name = "RUN")]
    out: PathBuf,
    /// TOML experiment config (sections [data] [features] [model] [loss] [optim]); flags override it.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// paper | small | compact | circular.
    #[arg(long, value_parser = parse_model)]
    model: Option<ModelKind>,
    /// paper | logmag-ipd | gcc-phat | srp-phat.
    #[arg(long, value_parser = parse_features)]
    features: Option<FeatureKind>,
    /// Epochs (paper 75).
    #[arg(long)]
    epochs: Option<usize>,
    /// Batch size (paper 40).
    #[arg(long)]
    batch: Option<usize>,
    /// Learning rate (paper 1e-4).
    #[arg(long)]
    lr: Option<f64>,
    /// Steps per epoch at most.
    #[arg(long)]
    max_steps: Option<usize>,
    /// Person-row subsampling (paper 2).
    #[arg(long)]
    subsample: Option<usize>,
    /// Clip gradients to this L2 norm (paper: none).
    #[arg(long)]
    grad_clip: Option<f32>,
    /// Disable empty-room augmentation.
    #[arg(long)]
    no_aug: bool,
    /// Evaluate on the test room only at the end, not after every epoch.
    #[arg(long)]
    no_epoch_eval: bool,
    /// Seed.
    #[arg(long)]
    seed: Option<u64>,
    /// Continue a killed run from OUT/checkpoint.
    #[arg(long)]
    resume: bool,
    /// No progress bar or per-epoch lines.
    #[arg(long)]
    quiet: bool,
}

impl TrainArgs {
    fn config(&self) -> Result<ExperimentConfig> {
        let mut c = match &self.config {
            Some(p) => ExperimentConfig::load(p)?,
            None => ExperimentConfig::default(),
        };
        c.data.data_dir = self.data.clone();
        if self.empty_dir.is_some() {
            c.data.empty_dir = self.empty_dir.clone();
        }
        if !self.test_rooms.is_empty() {
            c.data.test_rooms = self.test_rooms.clone();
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
    fn opts(&self) -> TrainOptions {
        TrainOptions {
            resume: self.resume,
            quiet: self.quiet,
            ..Default::default()
        }
    }
}

fn print_summary(s: &training::RunSummary) {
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

fn run(cli: Cli) -> Result<()> {
    match cli.cmd {
        Cmd::Pretrain(a) => {
            let c = a.config()?;
            print_summary(&training::train(&c, &a.opts())?);
        }
        Cmd::Finetune {
            init,
            freeze_encoder,
            train,
        } => {
            let mut c = train.config()?;
            if train.lr.is_none() {
                let src = ExperimentConfig::load(&init.join("config.json"))
                    .with_context(|| format!("reading the init run {}", init.display()))?;
                c.optim.lr = src.optim.lr * finetune::LR_FACTOR;
            }
            if train.epochs.is_none() {
                c.optim.epochs = finetune::EPOCHS;
            }
            print_summary(&finetune::finetune(
                &c,
                &init,
                freeze_encoder,
                train.resume,
            )?);
        }
        Cmd::Cv { rooms, train } => {
            let c = train.config()?;
            let avg = cv::cross_validate(&c, &rooms, &train.opts())?;
            println!("{}", avg.to_markdown());
            println!("written: {}", c.out.join("cv.md").display());
        }
        Cmd::Eval {
            run,
            data,
            empty_dir,
            test_rooms,
            json,
            batch,
            drop_last,
        } => {
            let d = sneak_train::config::DataConfig {
                data_dir: data,
                empty_dir,
                test_rooms,
                ..Default::default()
            };
            let r = eval::evaluate(&run, &d, batch, drop_last)?;
            println!("{}", eval::table_markdown(std::slice::from_ref(&r)));
            println!("{}", r.to_markdown());
            if let Some(p) = json {
                std::fs::write(&p, serde_json::to_string_pretty(&r)?)
                    .with_context(|| format!("writing {}", p.display()))?;
            }
        }
        Cmd::Baselines {
            data,
            test_rooms,
            layout,
            subsample,
            json,
            seed,
        } => {
            let d = sneak_train::config::DataConfig {
                data_dir: data,
                test_rooms,
                layout,
                subsample,
                ..Default::default()
            };
            let rs = baselines::run(&d, seed)?;
            println!("{}", eval::table_markdown(&rs));
            if let Some(p) = json {
                std::fs::write(&p, serde_json::to_string_pretty(&rs)?)
                    .with_context(|| format!("writing {}", p.display()))?;
            }
        }
        Cmd::Predict {
            run,
            audio,
            hop,
            empty,
            repeat,
            json,
        } => {
            if !(hop > 0.0) {
                bail!("--hop must be positive, got {hop}");
            }
            let r = predict::predict_file(
                &run,
                &audio,
                &predict::PredictOptions {
                    hop_s: hop,
                    empty,
                    repeat,
                    ..Default::default()
                },
            )?;
            if json {
                println!("{}", serde_json::to_string_pretty(&r)?);
            } else {
                println!("start_s\ttheta_deg\tp_far\tp_present");
                for w in &r.windows {
                    println!(
                        "{:.2}\t{:.1}\t{:.3}\t{:.3}",
                        w.start_s, w.theta_deg, w.far_prob, w.presence_prob
                    );
                }
                eprintln!(
                    "{} windows × {repeat}: {:.2} windows/s",
                    r.windows.len(),
                    r.windows_per_s
                );
            }
        }
        Cmd::Info {
            model,
            mics,
            features,
            layout,
            no_backsub,
        } => {
            let layout = layout
                .map(|p| sneak_train::layout::Layout::load(&p))
                .transpose()?;
            let mics = layout.as_ref().map_or(mics, |l| l.mics.len());
            if mics == 0 {
                bail!("--mics must be at least 1");
            }
            let fcfg = sneak_train::config::FeatureConfig {
                kind: features,
                ..Default::default()
            };
            let feat = sneak_train::featurizer::Featurizer::new(&fcfg, mics, layout.as_ref())?;
            let spec = NetSpec::for_shape(
                ModelConfig {
                    kind: model,
                    background_sub: !no_backsub,
                    ..Default::default()
                },
                feat.shape(),
            );
            spec.validate()?;
            let net = spec.init(&burn::tensor::Device::flex());
            use burn::module::Module;
            println!("{net}");
            println!("\nparts:");
            for (name, n) in net.parts() {
                println!("  {name:<40} {n:>10}");
            }
            println!(
                "total learnable parameters: {}",
                sneak_train::model::trainable_params(&net)
            );
            println!(
                "(burn's num_params, which also counts BatchNorm running statistics: {})",
                net.num_params()
            );
        }
        Cmd::Bench {
            model,
            mics,
            batch,
            steps,
            json,
        } => {
            if mics == 0 || batch == 0 {
                bail!("--mics and --batch must be at least 1");
            }
            let r = bench::bench(model, mics, batch, steps)?;
            println!(
                "{:?} model, {} mics, {} params, batch {}, {} threads: train step median {:.3} s = {:.2} samples/s; inference batch 1: {:.1} ms = {:.2} windows/s; features {:.1} ms/clip",
                r.model,
                r.mics,
                r.params,
                r.batch,
                r.threads,
                r.train_step_s,
                r.train_samples_per_s,
                r.infer_ms,
                r.infer_windows_per_s,
                r.features_ms
            );
            if let Some(p) = json {
                std::fs::write(&p, serde_json::to_string_pretty(&r)?)
                    .with_context(|| format!("writing {}", p.display()))?;
            }
        }
        Cmd::Compare(a) => cmd_compare::run(a)?,
        #[cfg(feature = "ablate")]
        Cmd::Ablate(a) => cmd_ablate::run(a)?,
        Cmd::Fixture {
            out,
            rooms,
            per_bucket,
            empty_per_robot,
            seed,
        } => {
            if rooms == 0 {
                bail!("--rooms must be at least 1");
            }
            let c = fixture::FixtureConfig {
                rooms: (0..rooms)
                    .map(|i| format!("room-{}", (b'a' + (i % 26) as u8) as char))
                    .collect(),
                per_bucket,
                empty_per_robot,
                seed,
                ..Default::default()
            };
            let n = fixture::write_fixture(&out, &c)?;
            println!("wrote {n} clips to {}", out.display());
        }
    }
    Ok(())
}

/// Rust ignores SIGPIPE, so `println!` into a closed pipe (`sneak-… | head`) panics. Restore the
/// default action: the process ends quietly, as Unix tools do.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_sigpipe();
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
