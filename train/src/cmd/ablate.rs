//! `sneak-train ablate`: arguments and printing; the work is [`sneak_train::ablate`].

use anyhow::{Context, Result};
use sneak_train::ablate::{self, AblateConfig, Budget, Factor};
use sneak_train::config::ExperimentConfig;
use sneak_train::features::FeatureKind;
use sneak_train::model::ModelKind;
use std::path::PathBuf;

/// Arguments of `sneak-train ablate`.
#[derive(clap::Args)]
#[command(
    about = "Mic-layout ablation on paired synthetic datasets (sneak-gen): table (Markdown, JSON) and bar chart.",
    long_about = "Mic-layout ablation on paired synthetic datasets.\n\n\
For each layout, sneak-gen renders a dataset from one generator config that differs only in \
scene.layout (same rooms, walks, footsteps and noise draws; checked from meta/clips.csv). The \
same model is trained with the same budget on each, evaluated on the held-out synthetic room, \
and the classical baselines run on the same clips. --factors adds rows on the first layout \
without the learned background subtraction (backsub) or the empty-room augmentation (aug).\n\n\
Writes OUT/ablation.md, OUT/ablation.json and OUT/ablation.png; datasets in OUT/data/<layout>/ \
and runs in OUT/runs/<row>/ are reused by a rerun with the same settings.\n\n\
Example (the paper's 1/2/4-mic and component ablation, a few minutes on 2 cores):\n  \
sneak-train ablate --layouts mono,front2,stretch4 --factors backsub,aug --budget tiny --out runs/ablate"
)]
pub struct Args {
    /// Layouts, comma-separated: sneak-gen presets (stretch4, front2, mono, tetra4, line4, circle8, …) or layout TOML files.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "stretch4,front2,mono",
        value_name = "NAME|FILE,…"
    )]
    layouts: Vec<String>,
    /// Extra rows on the first layout: backsub (learned background subtraction off), aug (empty-room augmentation off).
    #[arg(long, value_delimiter = ',', value_name = "backsub,aug")]
    factors: Vec<String>,
    /// Data and training budget: tiny | small | medium, then key=value overrides (rooms, minutes, epochs, steps, batch, lr), e.g. `small,epochs=4`.
    #[arg(long, default_value = "tiny", value_name = "BUDGET")]
    budget: String,
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// sneak-gen config (TOML) every dataset starts from; rooms, minutes and scene.layout are set by ablate.
    #[arg(long, value_name = "FILE")]
    gen_config: Option<PathBuf>,
    /// Generator seed (overrides --gen-config).
    #[arg(long)]
    seed: Option<u64>,
    /// Trainer config (TOML, as `pretrain --config`); the schedule comes from --budget.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// paper | small (default small, unless --config sets it).
    #[arg(long, value_parser = |s: &str| ModelKind::parse(s).ok_or_else(|| format!("unknown model {s:?}: use paper or small")))]
    model: Option<ModelKind>,
    /// paper | logmag-ipd (default logmag-ipd, unless --config sets it).
    #[arg(long, value_parser = |s: &str| FeatureKind::parse(s).ok_or_else(|| format!("unknown feature set {s:?}: use paper or logmag-ipd")))]
    features: Option<FeatureKind>,
    /// Held-out room(s) (default: the last generated room, e.g. synth-02).
    #[arg(long = "test-room", num_args = 1.., value_name = "ROOM")]
    test_rooms: Vec<String>,
    /// Skip the classical baselines.
    #[arg(long)]
    no_baselines: bool,
    /// No progress lines.
    #[arg(long)]
    quiet: bool,
}

/// Runs `ablate`.
pub fn run(a: Args) -> Result<()> {
    let budget = Budget::parse(&a.budget)?;
    let layouts: Vec<&str> = a
        .layouts
        .iter()
        .map(String::as_str)
        .filter(|s| !s.trim().is_empty())
        .collect();
    let mut cfg = AblateConfig::new(a.out.clone(), &layouts, budget);
    cfg.factors = a
        .factors
        .iter()
        .filter(|s| !s.trim().is_empty())
        .map(|s| {
            Factor::parse(s)
                .with_context(|| format!("unknown --factors entry {s:?}: use backsub, aug"))
        })
        .collect::<Result<_>>()?;
    if let Some(p) = &a.gen_config {
        cfg.generator = sneak_gen::config::GenConfig::load(p)
            .with_context(|| format!("reading {}", p.display()))?;
    }
    if let Some(s) = a.seed {
        cfg.generator.seed = s;
    }
    if let Some(p) = &a.config {
        cfg.train = ExperimentConfig::load(p)?;
    }
    if let Some(m) = a.model {
        cfg.train.model.kind = m;
    }
    if let Some(f) = a.features {
        cfg.train.features.kind = f;
    }
    cfg.test_rooms = a.test_rooms.clone();
    cfg.baselines = !a.no_baselines;
    cfg.quiet = a.quiet;
    let mut report = ablate::run(&cfg)?;
    let args: Vec<String> = std::env::args().skip(1).collect();
    report.command = Some(format!("sneak-train {}", args.join(" ")));
    ablate::write_outputs(&cfg.out, &report)?;
    println!("{}", ablate::to_markdown(&report));
    for f in ["ablation.md", "ablation.json", "ablation.png"] {
        println!("written: {}", cfg.out.join(f).display());
    }
    Ok(())
}
