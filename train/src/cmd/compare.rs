//! `sneak-train compare`: arguments and printing; the work is [`sneak_train::compare`].

use anyhow::Result;
use sneak_train::compare::{self, CompareOptions};
use std::path::PathBuf;

/// Arguments of `sneak-train compare`.
#[derive(clap::Args)]
#[command(
    about = "Several runs and the classical baselines on one held-out split: one PNG and a Markdown table",
    long_about = "Held-out MAE of several runs and the classical baselines, side by side.\n\n\
Reads each RUN/eval.json (the held-out report written at the end of training) and \
RUN/metrics.csv (held-out MAE per epoch). With --baselines DATA, scores constant front and \
GCC-PHAT with the oracle mic pair and SRP-PHAT over all mics on DATA's held-out rooms, with the \
first run's data settings (subsampling, depth threshold), so on the runs' dataset they see the \
same clips. Writes one PNG (grouped bars of MAE per bucket, MAE-per-epoch curves, a legend with \
each series' overall and best MAE) and the same numbers as a Markdown table beside it \
(FILE.md), which is also printed.\n\n\
Example:\n  \
sneak-train compare runs/a runs/b runs/c --baselines data/synth --out runs/compare.png"
)]
pub struct Args {
    /// Run folders (each with eval.json; metrics.csv for its curve).
    #[arg(required = true, num_args = 1.., value_name = "RUN")]
    runs: Vec<PathBuf>,
    /// Dataset on which to score the classical baselines (the runs' dataset, for the same clips).
    #[arg(long, value_name = "DATA")]
    baselines: Option<PathBuf>,
    /// The baselines' held-out room(s) [default: the rooms the runs were evaluated on].
    #[arg(long = "test-room", num_args = 1.., value_name = "ROOM", requires = "baselines")]
    test_rooms: Vec<String>,
    /// Mic layout for the baselines [default: DATA/meta/layout.json].
    #[arg(long, value_name = "FILE", requires = "baselines")]
    layout: Option<PathBuf>,
    /// The PNG to write; the table goes beside it with the extension .md.
    #[arg(long, value_name = "FILE.png")]
    out: PathBuf,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let c = compare::compare(&CompareOptions {
        runs: a.runs,
        baselines: a.baselines,
        test_rooms: a.test_rooms,
        layout: a.layout,
    })?;
    let md = c.write(&a.out)?;
    println!("{}", c.to_markdown());
    println!("wrote {} and {}", a.out.display(), md.display());
    Ok(())
}
