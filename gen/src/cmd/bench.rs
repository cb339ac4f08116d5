//! `sneak-gen bench`: the cost of each realism factor (BENCHMARKS.md).

use anyhow::Context;
use sneak_gen::bench::{BenchOptions, bench};
use sneak_gen::config::GenConfig;
use sneak_gen::preset::Preset;
use sneak_gen::render::cost::Factor;
use std::path::PathBuf;

/// Arguments of `sneak-gen bench`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Measure where generation time goes: CPU per realism factor, standing and driving robot",
    long_about = "Render and write a config's recordings one after the other on one thread, through \
the same renderer and writer as `generate`, into a scratch folder (removed afterwards), and print the \
CPU time per realism factor — footstep sounds, their RIRs' image sources, the diffuse RIR tails, the \
footsteps' convolution, the diffuse room noise, the directional room sources, the robot's fans, its \
driving noise, mixing, labels, writing — in milliseconds per second of audio, for the recordings with \
the robot standing and driving, and each factor's share. On one thread each figure is CPU time; compare \
builds by running them one after the other on the same machine.\n\n\
Example: sneak-gen bench\n         sneak-gen bench --recordings 60 --repeat 3"
)]
pub struct Args {
    /// Config file (TOML); keys it leaves out take the preset's values [default: the preset].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Starting point: the config, or the values a --config file leaves out.
    #[arg(long, value_enum, default_value = "default")]
    pub preset: Preset,
    /// Number of rooms (overrides the config).
    #[arg(long, value_name = "N")]
    pub rooms: Option<usize>,
    /// Master seed (overrides the config).
    #[arg(long, value_name = "SEED")]
    pub seed: Option<u64>,
    /// Render at most N recordings, evenly spaced over the plan [default: all].
    #[arg(long, value_name = "N")]
    pub recordings: Option<usize>,
    /// Measure this many times and print each (the first includes the rooms' set-up).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub repeat: usize,
    /// Scratch folder for the written files [default: a new folder in the system temp dir].
    #[arg(long, value_name = "DIR")]
    pub scratch: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> anyhow::Result<()> {
    let mut cfg: GenConfig = match &a.config {
        Some(p) => GenConfig::load_over(p, &a.preset.config())?,
        None => a.preset.config(),
    };
    if let Some(v) = a.rooms {
        cfg.rooms = v;
    }
    if let Some(v) = a.seed {
        cfg.seed = v;
    }
    cfg.validate()?;
    let scratch = a.scratch.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("sneak-gen-bench-{}", std::process::id()))
    });
    if scratch.exists() {
        anyhow::bail!(
            "{}: the scratch folder exists; bench writes into a new folder and removes it",
            scratch.display()
        );
    }
    for k in 0..a.repeat.max(1) {
        let opts = BenchOptions {
            recordings: a.recordings,
            scratch: scratch.clone(),
        };
        let r = bench(&cfg, &opts).with_context(|| format!("bench run {}", k + 1))?;
        let all = r.all();
        println!(
            "run {}: {} recordings, {:.1} s of audio ({} standing, {} driving), 1 thread",
            k + 1,
            all.recordings,
            all.audio_s,
            r.standing.recordings,
            r.driving.recordings
        );
        println!(
            "  {:32} {:>10} {:>10} {:>10} {:>6}",
            "factor (ms per s of audio)", "standing", "driving", "all", "share"
        );
        let total = all.costs.total().as_secs_f64().max(1e-12);
        for f in Factor::ALL {
            println!(
                "  {:32} {:>10.2} {:>10.2} {:>10.2} {:>5.1}%",
                f.name(),
                r.standing.ms_per_audio_s(f),
                r.driving.ms_per_audio_s(f),
                all.ms_per_audio_s(f),
                100.0 * all.costs.get(f).as_secs_f64() / total
            );
        }
        let ms = |s: &sneak_gen::bench::StateCosts| {
            1e3 * s.costs.total().as_secs_f64() / s.audio_s.max(1e-9)
        };
        println!(
            "  {:32} {:>10.2} {:>10.2} {:>10.2}",
            "total",
            ms(&r.standing),
            ms(&r.driving),
            ms(&all)
        );
        println!(
            "  {:32} {:>9.0}x {:>9.0}x {:>9.0}x",
            "real time, 1 thread",
            r.standing.realtime_factor(),
            r.driving.realtime_factor(),
            all.realtime_factor()
        );
    }
    Ok(())
}
