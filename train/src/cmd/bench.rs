//! `sneak-train bench`: training samples/s and inference windows/s on random inputs.

use super::train_args::parse_model;
use anyhow::{Context, Result, bail};
use sneak_train::bench;
use sneak_train::model::ModelKind;
use std::path::PathBuf;

/// Arguments of `sneak-train bench`.
#[derive(clap::Args)]
pub struct Args {
    /// paper | small.
    #[arg(long, default_value = "paper", value_parser = parse_model)]
    pub model: ModelKind,
    /// Mic count.
    #[arg(long, default_value_t = 4)]
    pub mics: usize,
    /// Training batch.
    #[arg(long, default_value_t = 4)]
    pub batch: usize,
    /// Timed training steps (after one warm-up).
    #[arg(long, default_value_t = 3)]
    pub steps: usize,
    /// Also write JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        model,
        mics,
        batch,
        steps,
        json,
    } = a;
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
    Ok(())
}
