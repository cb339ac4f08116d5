//! `sneak-gen generate`: render a dataset.

use anyhow::Context;
use sneak_format::Storage;
use sneak_gen::config::GenConfig;
use sneak_gen::generate::{GenerateOptions, generate};
use sneak_gen::preset::Preset;
use std::path::PathBuf;

/// Arguments of `sneak-gen generate`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Render a labelled dataset in the Robot Kidnapper layout (the main job)",
    long_about = "Render a labelled dataset in the Robot Kidnapper layout.\n\n\
OUT gets data.csv and one folder per 1-s clip (the original code's --data_dir), OUT/empty/ with \
empty_aug.csv and the <emptycond>.wav background recordings (its --empty_data_dir), OUT/meta/ with \
per-clip geometry, per-recording DCASE tables and the mic layout, and OUT/manifest.json, written \
last. The same config and seed give the same bytes on any thread count and any sharding.\n\n\
Example: sneak-gen generate --out data/synth\n         sneak-gen generate --preset tiny --rooms 3 --seed 7 --out data/t\n         sneak-gen generate --preset pretrain --config changes.toml --out data/p"
)]
pub struct Args {
    /// Output folder (created; must be empty unless --resume).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Config file (TOML; `sneak-gen init` writes the commented default).
    #[arg(
        long,
        value_name = "FILE",
        long_help = "Config file (TOML). Keys it leaves out take the preset's values (--preset, the default preset unless given); unknown keys are errors. `sneak-gen init` writes the commented default."
    )]
    pub config: Option<PathBuf>,
    /// Starting point: the config, or the values a --config file leaves out.
    #[arg(long, value_enum, default_value = "default")]
    pub preset: Preset,
    /// Number of rooms (overrides the config).
    #[arg(long, value_name = "N")]
    pub rooms: Option<usize>,
    /// Minutes of person recordings per room (overrides the config).
    #[arg(
        long,
        value_name = "M",
        long_help = "Minutes of person recordings per room, spread evenly over the styles and both robot states. Empty-room recordings come on top (config key empty_fraction)."
    )]
    pub minutes: Option<f64>,
    /// Master seed (overrides the config).
    #[arg(long, value_name = "SEED")]
    pub seed: Option<u64>,
    /// Mic layout: a preset name (see `sneak-gen layouts`) or a layout TOML file.
    #[arg(long, value_name = "NAME|FILE")]
    pub layout: Option<String>,
    /// Folder of recorded multichannel empty-room WAVs to use instead of synthesised noise.
    #[arg(
        long,
        value_name = "DIR",
        long_help = "Folder of recorded multichannel empty-room WAVs (any rate: resampled to 44.1 kHz; channel count must equal the layout's mic count). Replaces the synthesised room noise."
    )]
    pub noise_dir: Option<PathBuf>,
    /// Folder of recorded robot-driving WAVs to use as self-noise.
    #[arg(
        long,
        value_name = "DIR",
        long_help = "Folder of recorded multichannel WAVs of the robot driving in an empty room (e.g. the dataset's empty dynamic recordings). Mixed in when the robot drives, instead of the synthesised self-noise."
    )]
    pub self_noise_dir: Option<PathBuf>,
    /// Folder of mono footstep WAVs to use instead of synthesised steps.
    #[arg(long, value_name = "DIR")]
    pub footstep_dir: Option<PathBuf>,
    /// This process's shard, 0-based [default: $SLURM_ARRAY_TASK_ID or $JOB_COMPLETION_INDEX or 0].
    #[arg(long, value_name = "I")]
    pub shard: Option<usize>,
    /// Number of shards [default: $SLURM_ARRAY_TASK_COUNT or 1].
    #[arg(
        long,
        value_name = "N",
        long_help = "Number of shards. Shard I renders recordings I, I+N, I+2N, ... into its own folder; `sneak-gen merge` joins the folders into the dataset an unsharded run writes, byte for byte. Defaults from SLURM_ARRAY_TASK_COUNT, else 1."
    )]
    pub num_shards: Option<usize>,
    /// Store one WAV per recording plus a clip index instead of the clip folders.
    #[arg(
        long,
        long_help = "Store the compact form: one WAV per recording (OUT/recordings/NNNNN.wav, in the config's sample_format, 16-bit by default) plus the clip index OUT/recordings/index.csv, instead of a float32 folder per 1-s clip. About a fifth of the bytes; sneak-train reads it like the clip folders (same samples, same features); the original code needs the clip folders. Same as storage = \"compact\" in the config."
    )]
    pub compact: bool,
    /// Finish a killed run in OUT (same config); the result equals an uninterrupted run.
    #[arg(long)]
    pub resume: bool,
    /// Worker threads [default: all cores]; the output does not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

fn env_usize(name: &str) -> anyhow::Result<Option<usize>> {
    match std::env::var(name) {
        Ok(v) => Ok(Some(v.trim().parse().with_context(|| {
            format!("environment variable {name}={v:?} is not a non-negative integer")
        })?)),
        Err(_) => Ok(None),
    }
}

/// Builds the effective config from the file or preset plus the flags.
pub fn effective_config(a: &Args) -> anyhow::Result<GenConfig> {
    let mut cfg = match &a.config {
        Some(p) => GenConfig::load_over(p, &a.preset.config())?,
        None => a.preset.config(),
    };
    if let Some(v) = a.rooms {
        cfg.rooms = v;
    }
    if let Some(v) = a.minutes {
        cfg.minutes = v;
    }
    if let Some(v) = a.seed {
        cfg.seed = v;
    }
    if a.compact {
        cfg.storage = Storage::Compact;
    }
    if let Some(v) = &a.layout {
        cfg.scene.layout = v.clone();
    }
    if let Some(v) = &a.noise_dir {
        cfg.sources.noise_dir = Some(v.clone());
    }
    if let Some(v) = &a.self_noise_dir {
        cfg.sources.self_noise_dir = Some(v.clone());
    }
    if let Some(v) = &a.footstep_dir {
        cfg.sources.footstep_dir = Some(v.clone());
    }
    cfg.validate()?;
    Ok(cfg)
}

/// Runs the subcommand.
pub fn run(a: Args) -> anyhow::Result<()> {
    let cfg = effective_config(&a)?;
    let shard = match a.shard {
        Some(s) => s,
        None => env_usize("SLURM_ARRAY_TASK_ID")?
            .or(env_usize("JOB_COMPLETION_INDEX")?)
            .unwrap_or(0),
    };
    let num_shards = match a.num_shards {
        Some(n) => n,
        None => {
            env_usize("SLURM_ARRAY_TASK_COUNT")?.unwrap_or(if shard > 0 { shard + 1 } else { 1 })
        }
    };
    let opts = GenerateOptions {
        out: a.out.clone(),
        shard,
        num_shards,
        resume: a.resume,
        progress: !a.quiet && std::io::IsTerminal::is_terminal(&std::io::stderr()),
    };
    let run = || generate(&cfg, &opts);
    let result = match a.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start the worker threads")?
            .install(run),
        None => run(),
    };
    let summary = result.map_err(|e| {
        // A write failed part-way (full disk, quota, permissions): say what state OUT is in.
        let unfinished = matches!(e, sneak_gen::GenError::Io { .. })
            && a.out.is_dir()
            && !a.out.join("manifest.json").exists();
        let e = anyhow::Error::new(e);
        if unfinished {
            e.context(format!(
                "{} is unfinished (no manifest.json; completed recordings are kept): fix the cause and rerun with --resume",
                a.out.display()
            ))
        } else {
            e
        }
    })?;
    println!(
        "rendered {} recordings ({} already complete), {:.1} s of audio in {:.1} s: {:.0}x real time, {:.1} MB written",
        summary.rendered,
        summary.skipped,
        summary.audio_s,
        summary.wall_s,
        summary.realtime_factor(),
        summary.bytes as f64 / 1e6
    );
    match summary.manifest {
        Some(m) => {
            println!(
                "{}: {} clips, {} emptycond recordings, dataset sha256 {}",
                a.out.display(),
                m.clips,
                m.emptycond,
                m.dataset_sha256
            );
            for (bucket, n) in &m.buckets {
                println!("  {bucket:16} {n:6} clips");
            }
        }
        None => println!(
            "shard {shard} of {num_shards} done in {}; join all shards with `sneak-gen merge --out OUT SHARD_DIR...`",
            a.out.display()
        ),
    }
    Ok(())
}
