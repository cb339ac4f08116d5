//! `sneak-train info`: the backends compiled in, the device found, a model's layer summary and
//! parameter count.

use super::train_args::{parse_features, parse_model};
use anyhow::{Result, bail};
use sneak_train::features::FeatureKind;
use sneak_train::model::{ModelConfig, ModelKind, NetSpec};
use std::path::PathBuf;

/// Arguments of `sneak-train info`.
#[derive(clap::Args)]
pub struct Args {
    /// paper | small | compact | circular.
    #[arg(long, default_value = "paper", value_parser = parse_model)]
    pub model: ModelKind,
    /// Mic count (ignored with --layout).
    #[arg(long, default_value_t = 4)]
    pub mics: usize,
    /// paper | logmag-ipd | gcc-phat | srp-phat (sets the input channels per mic).
    #[arg(long, default_value = "paper", value_parser = parse_features)]
    pub features: FeatureKind,
    /// Mic layout file (JSON/TOML, e.g. a dataset's meta/layout.json); gcc-phat needs one.
    #[arg(long, value_name = "FILE")]
    pub layout: Option<PathBuf>,
    /// Without the learned background subtraction.
    #[arg(long)]
    pub no_backsub: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        model,
        mics,
        features,
        layout,
        no_backsub,
    } = a;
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
    let backend = sneak_train::backend::selected();
    let opened = sneak_train::backend::select(backend)?;
    println!(
        "backends compiled in: {}\ndevice: {backend}: {}\n",
        sneak_train::backend::compiled_names(),
        opened.description
    );
    let net = spec.init(&sneak_train::backend::device());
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
    Ok(())
}
