//! `sneak-train`: parses arguments and calls the library. See `docs/train.md`.
//!
//! Each subcommand lives in `cmd/<name>.rs` with its clap `Args` and a `run` function; this
//! file only dispatches; `sneak-cli` prints the error and picks the exit status (README).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd;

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
    /// Compute device: cpu (burn's flex) | wgpu | cuda. The GPU ones need a build with that
    /// cargo feature (`sneak-train info` lists what this build has); one that is absent or
    /// cannot be opened is an error, never a fall back to the CPU.
    #[arg(long, global = true, env = "SNEAK_TRAIN_DEVICE", default_value = "cpu")]
    device: sneak_train::backend::Backend,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Train from scratch on a dataset (holding out --test-room) or on streamed rooms (--generate).
    Pretrain(cmd::pretrain::Args),
    /// Continue training a run (--init) on other (e.g. recorded) data with its own settings (or
    /// --config): half its lr and its epochs (at most 20) unless given, every second batch from its
    /// pretraining data (--rehearsal), the init kept if it ends worse on the training clips.
    Finetune(cmd::finetune::Args),
    /// Leave-one-room-out cross-validation over all rooms (or --rooms); runs go to OUT/<room>/.
    Cv(cmd::cv::Args),
    /// Evaluate a run on a test room: the paper's per-bucket table as Markdown (stdout) and JSON.
    Eval(cmd::eval::Args),
    /// Average two runs' weights, (1 - alpha)·FROM + alpha·TO (WiSE-FT; runs of one network).
    Interpolate(cmd::interpolate::Args),
    /// Table I baselines on a test room: uniform, constant front and GCC-PHAT (oracle pair), SRP-PHAT.
    Baselines(cmd::baselines::Args),
    /// Slide a 1-s window (0.25-s hop) over a multichannel WAV; print θ, near/far, presence per window.
    Predict(cmd::predict::Args),
    /// Print the backends compiled in, the device found, a model's layers and parameter count.
    Info(cmd::info::Args),
    /// Benchmark training samples/s and inference windows/s on random inputs.
    Bench(cmd::bench::Args),
    // No doc comment: it would replace the long help (with its example) that compare's Args carries.
    Compare(cmd::compare::Args),
    // No doc comment: it would replace the long help (with its example) that ablate's Args carries.
    #[cfg(feature = "ablate")]
    Ablate(cmd::ablate::Args),
    /// Not in this build: rebuild with `--features ablate` (the generator).
    #[cfg(not(feature = "ablate"))]
    #[command(hide = true)]
    Ablate(cmd::ablate_off::Args),
    /// Write the small synthetic fixture dataset (for the quick start and tests).
    Fixture(cmd::fixture::Args),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    sneak_train::backend::select(cli.device)?;
    match cli.cmd {
        Cmd::Pretrain(a) => cmd::pretrain::run(a),
        Cmd::Finetune(a) => cmd::finetune::run(a),
        Cmd::Cv(a) => cmd::cv::run(a),
        Cmd::Eval(a) => cmd::eval::run(a),
        Cmd::Interpolate(a) => cmd::interpolate::run(a),
        Cmd::Baselines(a) => cmd::baselines::run(a),
        Cmd::Predict(a) => cmd::predict::run(a),
        Cmd::Info(a) => cmd::info::run(a),
        Cmd::Bench(a) => cmd::bench::run(a),
        Cmd::Compare(a) => cmd::compare::run(a),
        #[cfg(feature = "ablate")]
        Cmd::Ablate(a) => cmd::ablate::run(a),
        #[cfg(not(feature = "ablate"))]
        Cmd::Ablate(a) => cmd::ablate_off::run(a),
        Cmd::Fixture(a) => cmd::fixture::run(a),
    }
}

fn main() -> ExitCode {
    sneak_cli::keep_freed_memory();
    sneak_cli::restore_sigpipe();
    sneak_cli::finish(run(Cli::parse()))
}
