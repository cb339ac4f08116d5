//! `sneak-train bench`: training samples/s (with its forward / backward / Adam split) and
//! inference windows/s on random inputs, on the device `--device` selects.

use super::train_args::{parse_features, parse_model};
use anyhow::{Context, Result, bail};
use sneak_train::bench;
use sneak_train::config::FeatureConfig;
use sneak_train::features::FeatureKind;
use sneak_train::featurizer::Featurizer;
use sneak_train::layout::Layout;
use sneak_train::model::{ModelConfig, ModelKind};
use std::path::PathBuf;

/// Arguments of `sneak-train bench`.
#[derive(clap::Args)]
#[command(after_help = "Examples:
  RAYON_NUM_THREADS=2 sneak-train bench --model paper --batch 4 --steps 3
  sneak-train --device wgpu bench --model paper --batch 40
  sneak-train bench --model compact --features gcc-phat --layout scenes/layouts/stretch4.toml \\
      --batch 64 --steps 20")]
pub struct Args {
    /// paper | small | compact | circular.
    #[arg(long, default_value = "paper", value_parser = parse_model)]
    pub model: ModelKind,
    /// Mic count (ignored with --layout).
    #[arg(long, default_value_t = 4)]
    pub mics: usize,
    /// paper | logmag-ipd | gcc-phat | srp-phat (compact takes gcc-phat, circular srp-phat).
    #[arg(long, default_value = "paper", value_parser = parse_features)]
    pub features: FeatureKind,
    /// Mic layout file (JSON/TOML); gcc-phat and srp-phat need one.
    #[arg(long, value_name = "FILE")]
    pub layout: Option<PathBuf>,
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
        features,
        layout,
        batch,
        steps,
        json,
    } = a;
    let layout = layout.map(|p| Layout::load(&p)).transpose()?;
    let mics = layout.as_ref().map_or(mics, |l| l.mics.len());
    if mics == 0 || batch == 0 {
        bail!("--mics and --batch must be at least 1");
    }
    let fcfg = FeatureConfig {
        kind: features,
        ..Default::default()
    };
    let featurizer = Featurizer::new(&fcfg, mics, layout.as_ref())?;
    let cfg = ModelConfig {
        kind: model,
        ..Default::default()
    };
    let r = bench::bench(cfg, &featurizer, batch, steps)?;
    println!(
        "{:?} model on {}, {} mics, {} params, batch {}, {} threads: train step median {:.3} s = {:.2} samples/s (forward {:.3} s, backward {:.3} s, Adam {:.3} s); inference batch 1: {:.1} ms = {:.2} windows/s; features {:.1} ms/clip",
        r.model,
        r.device,
        r.mics,
        r.params,
        r.batch,
        r.threads,
        r.train_step_s,
        r.train_samples_per_s,
        r.forward_s,
        r.backward_s,
        r.optimizer_s,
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
