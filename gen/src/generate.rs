//! `generate`, `merge`: the driver that renders the plan's recordings in parallel and writes
//! them, resumably and shardably, into one dataset folder.

use crate::config::{FS_HZ, GenConfig};
use crate::dataset::finish::{Manifest, finish};
use crate::dataset::writer::{marker_path, read_marker, write_recording};
use crate::error::{GenError, Result};
use crate::plan::{Recording, in_shard, plan};
use crate::render::{Renderer, layout_json};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use sneak_format::{copy_atomic, write_atomic};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// How to run a generation (everything that is not part of the dataset's content).
#[derive(Clone, Debug)]
pub struct GenerateOptions {
    /// Output folder (the original code's `--data_dir`).
    pub out: PathBuf,
    /// This process's shard (0-based).
    pub shard: usize,
    /// Number of shards; 1 = the whole dataset.
    pub num_shards: usize,
    /// Continue a killed run in `out` instead of refusing a non-empty folder.
    pub resume: bool,
    /// Draw a progress bar on stderr.
    pub progress: bool,
}

/// What a generation did, for printing.
#[derive(Clone, Debug)]
pub struct Summary {
    /// Recordings rendered by this run (not counting those a resume skipped).
    pub rendered: usize,
    /// Recordings skipped because they were already complete.
    pub skipped: usize,
    /// Seconds of multichannel audio rendered by this run.
    pub audio_s: f64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Bytes written.
    pub bytes: u64,
    /// The manifest, when this run finished the dataset (unsharded runs).
    pub manifest: Option<Manifest>,
}

impl Summary {
    /// Real-time factor: audio seconds produced per wall second.
    pub fn realtime_factor(&self) -> f64 {
        self.audio_s / self.wall_s.max(1e-9)
    }
}

/// The effective config as stored in `meta/config.toml` (the identity a resume checks).
fn config_text(cfg: &GenConfig) -> Result<String> {
    toml::to_string_pretty(cfg)
        .map_err(|e| GenError::Invalid(format!("cannot serialise the config: {e}")))
}

/// Makes `out` ready: new (empty or absent) folder, or — with `resume` — one written by the same config.
fn prepare_out(out: &Path, cfg_text: &str, resume: bool) -> Result<()> {
    let stored = out.join("meta").join("config.toml");
    let non_empty = std::fs::read_dir(out)
        .map(|mut d| d.next().is_some())
        .unwrap_or(false);
    if non_empty {
        match std::fs::read_to_string(&stored) {
            Ok(prev) if prev == cfg_text => {
                if !resume {
                    return Err(GenError::Output {
                        path: out.to_path_buf(),
                        reason: "already holds a dataset of this config; pass --resume to finish it, or choose an empty folder".into(),
                    });
                }
                remove_partials(out)?;
            }
            Ok(_) => {
                return Err(GenError::Output {
                    path: out.to_path_buf(),
                    reason: "holds a dataset of a different config or seed (see its meta/config.toml); choose an empty folder".into(),
                });
            }
            Err(_) => {
                return Err(GenError::Output {
                    path: out.to_path_buf(),
                    reason: "is not empty and is not a sneak-gen dataset; choose an empty folder"
                        .into(),
                });
            }
        }
    }
    std::fs::create_dir_all(out.join("meta").join("recordings"))
        .map_err(|e| GenError::io(out, e))?;
    Ok(write_atomic(&stored, cfg_text.as_bytes())?)
}

/// Deletes the temporary files (`.*.partial`) a killed run left behind.
fn remove_partials(dir: &Path) -> Result<()> {
    for entry in std::fs::read_dir(dir).map_err(|e| GenError::io(dir, e))? {
        let p = entry.map_err(|e| GenError::io(dir, e))?.path();
        if p.is_dir() {
            remove_partials(&p)?;
        } else if p
            .file_name()
            .is_some_and(|n| n.to_string_lossy().ends_with(".partial"))
        {
            std::fs::remove_file(&p).map_err(|e| GenError::io(&p, e))?;
        }
    }
    Ok(())
}

/// Renders and writes the recordings of `opts.shard` that are not complete yet, then — for an
/// unsharded run — writes the tables and manifest.
pub fn generate(cfg: &GenConfig, opts: &GenerateOptions) -> Result<Summary> {
    cfg.validate()?;
    if opts.num_shards == 0 || opts.shard >= opts.num_shards {
        return Err(GenError::field(
            "--shard",
            format!("{} of {}", opts.shard, opts.num_shards),
            "needs 0 <= shard < num-shards",
        ));
    }
    let renderer = Renderer::new(cfg)?; // loads layouts and banks: fails before any file exists
    let text = config_text(cfg)?;
    prepare_out(&opts.out, &text, opts.resume)?;
    write_atomic(
        &opts.out.join("meta").join("layout.json"),
        layout_json(&renderer)?.as_bytes(),
    )?;

    let all = plan(cfg);
    let mine: Vec<&Recording> = all
        .iter()
        .filter(|r| in_shard(r.index, opts.shard, opts.num_shards))
        .collect();
    let todo: Vec<&Recording> = mine
        .iter()
        .copied()
        .filter(|r| read_marker(&opts.out, r).is_none())
        .collect();
    let skipped = mine.len() - todo.len();
    let total_audio: f64 = todo.iter().map(|r| r.length_s).sum();

    let bar = if opts.progress {
        let b = ProgressBar::new((total_audio * 1000.0) as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} {percent:>3}% audio  ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let start = Instant::now();
    let bytes = Mutex::new(0u64);
    let done_audio = Mutex::new(0.0f64);
    todo.par_iter().try_for_each(|rec| -> Result<()> {
        let rendered = renderer.render(rec)?;
        let b = write_recording(&opts.out, FS_HZ, cfg.storage, cfg.sample_format, &rendered)?;
        *bytes.lock().unwrap_or_else(|p| p.into_inner()) += b;
        let mut d = done_audio.lock().unwrap_or_else(|p| p.into_inner());
        *d += rec.length_s;
        let wall = start.elapsed().as_secs_f64().max(1e-9);
        bar.set_position((*d * 1000.0) as u64);
        bar.set_message(format!("{:.0}x real time", *d / wall));
        Ok(())
    })?;
    bar.finish_and_clear();
    let manifest = if opts.num_shards == 1 {
        Some(finish(&opts.out, cfg, &all)?)
    } else {
        None
    };
    Ok(Summary {
        rendered: todo.len(),
        skipped,
        audio_s: total_audio,
        wall_s: start.elapsed().as_secs_f64(),
        bytes: bytes.into_inner().unwrap_or_else(|p| p.into_inner()),
        manifest,
    })
}

/// Joins shard folders (each made by `generate --shard I --num-shards N` with one config)
/// into `out`, which then equals the unsharded dataset byte for byte.
pub fn merge(out: &Path, shards: &[PathBuf]) -> Result<Manifest> {
    let first = shards
        .first()
        .ok_or_else(|| GenError::Invalid("merge needs at least one shard folder".into()))?;
    let cfg_path = first.join("meta").join("config.toml");
    let text = std::fs::read_to_string(&cfg_path).map_err(|e| GenError::io(&cfg_path, e))?;
    for s in &shards[1..] {
        let p = s.join("meta").join("config.toml");
        let t = std::fs::read_to_string(&p).map_err(|e| GenError::io(&p, e))?;
        if t != text {
            return Err(GenError::Output {
                path: s.clone(),
                reason: format!(
                    "was generated with a different config than {}",
                    first.display()
                ),
            });
        }
    }
    let cfg = GenConfig::from_toml_str(&text, &cfg_path)?;
    prepare_out(out, &text, true)?;
    let layout = first.join("meta").join("layout.json");
    let bytes = std::fs::read(&layout).map_err(|e| GenError::io(&layout, e))?;
    write_atomic(&out.join("meta").join("layout.json"), &bytes)?;
    let all = plan(&cfg);
    for rec in &all {
        if read_marker(out, rec).is_some() {
            continue;
        }
        let Some((dir, marker)) = shards
            .iter()
            .find_map(|s| read_marker(s, rec).map(|m| (s, m)))
        else {
            continue; // reported by finish() with the list of missing recordings
        };
        for (rel, _) in &marker.files {
            copy_atomic(&dir.join(rel), &out.join(rel))?;
        }
        copy_atomic(&marker_path(dir, rec), &marker_path(out, rec))?;
    }
    finish(out, &cfg, &all)
}
