//! One ablation dataset: generated with `sneak-gen`, or reused when it is already there.

use crate::error::{Error, Result};
use sneak_gen::config::GenConfig;
use sneak_gen::generate::{GenerateOptions, generate};
use std::path::Path;

/// Generates (or reuses) the dataset of `cfg` in `dir`. A folder holding a finished dataset of
/// the same config is reused; one of another config is replaced (it lives under ablate's `out`).
/// Returns whether anything was rendered (false = reused).
pub fn generate_dataset(cfg: &GenConfig, dir: &Path, progress: bool) -> Result<bool> {
    let text = toml::to_string_pretty(cfg)
        .map_err(|e| Error::invalid("generator config", "", &e.to_string()))?;
    let stored = std::fs::read_to_string(dir.join("meta").join("config.toml")).ok();
    if stored.as_deref() == Some(text.as_str()) && dir.join("manifest.json").is_file() {
        return Ok(false);
    }
    if dir.exists() && stored.as_deref() != Some(text.as_str()) {
        std::fs::remove_dir_all(dir).map_err(Error::io(dir))?;
    }
    let opts = GenerateOptions {
        out: dir.to_path_buf(),
        shard: 0,
        num_shards: 1,
        resume: true,
        progress,
    };
    generate(cfg, &opts)
        .map_err(|e| Error::invalid("sneak-gen generate", dir.display(), &e.to_string()))?;
    Ok(true)
}
