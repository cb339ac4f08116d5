//! `sneak-gen`: the command line over the `sneak-gen` library.
//!
//! Each subcommand lives in `cmd/<name>.rs` with its own clap `Args` and a `run` function;
//! this file only dispatches; `sneak-cli` prints the error and picks the exit status (README).

use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd;

/// Synthetic footstep datasets around a robot, in the Robot Kidnapper layout.
#[derive(Parser, Debug)]
#[command(name = "sneak-gen", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    // These seven carry `about` and `long_about` (with examples) in their Args: a doc comment here
    // would replace the long help with the one-line summary.
    Generate(cmd::generate::Args),
    Bench(cmd::bench::Args),
    Merge(cmd::merge::Args),
    Init(cmd::init::Args),
    Inspect(cmd::inspect::Args),
    Rir(cmd::rir::Args),
    Footsteps(cmd::footsteps::Args),
    /// Draw a sampled scene from above (walls, furniture, robot and person paths, footsteps).
    Plot(cmd::plot::Args),
    /// List the built-in mic layouts.
    Layouts(cmd::layouts::Args),
}

fn main() -> ExitCode {
    sneak_cli::keep_freed_memory();
    sneak_cli::restore_sigpipe();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(a) => cmd::generate::run(a),
        Command::Bench(a) => cmd::bench::run(a),
        Command::Merge(a) => cmd::merge::run(a),
        Command::Init(a) => cmd::init::run(a),
        Command::Inspect(a) => cmd::inspect::run(a),
        Command::Rir(a) => cmd::rir::run(a),
        Command::Footsteps(a) => cmd::footsteps::run(a),
        Command::Plot(a) => cmd::plot::run(a),
        Command::Layouts(a) => cmd::layouts::run(a),
    };
    sneak_cli::finish(result)
}
