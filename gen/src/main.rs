//! `sneak-gen`: the command line over the `sneak-gen` library.
//!
//! Each subcommand lives in `cmd/<name>.rs` with its own clap `Args` and a `run` function;
//! this file only dispatches and prints the error chain.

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
    // These six carry `about` and `long_about` (with examples) in their Args: a doc comment here
    // would replace the long help with the one-line summary.
    Generate(cmd::generate::Args),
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
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Generate(a) => cmd::generate::run(a),
        Command::Merge(a) => cmd::merge::run(a),
        Command::Init(a) => cmd::init::run(a),
        Command::Inspect(a) => cmd::inspect::run(a),
        Command::Rir(a) => cmd::rir::run(a),
        Command::Footsteps(a) => cmd::footsteps::run(a),
        Command::Plot(a) => cmd::plot::run(a),
        Command::Layouts(a) => cmd::layouts::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            let mut shown = e.to_string();
            for cause in e.chain().skip(1) {
                // thiserror messages often embed their source already; print it once.
                let c = cause.to_string();
                if !shown.contains(&c) {
                    eprintln!("  caused by: {c}");
                    shown = c;
                }
            }
            ExitCode::FAILURE
        }
    }
}
