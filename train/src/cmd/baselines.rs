//! `sneak-train baselines`: the classical baselines of Table I on a test room.

use anyhow::{Context, Result};
use sneak_train::{baselines, eval};
use std::path::PathBuf;

/// Arguments of `sneak-train baselines`.
#[derive(clap::Args)]
pub struct Args {
    /// Dataset root.
    #[arg(long, value_name = "DIR")]
    pub data: PathBuf,
    /// Held-out room(s).
    #[arg(long = "test-room", required = true, num_args = 1.., value_name = "ROOM")]
    pub test_rooms: Vec<String>,
    /// Mic layout (JSON/TOML: {"mics":[{"position":[x,y,z]},…]}, metres, x fwd, y left, z up).
    #[arg(long, value_name = "FILE")]
    pub layout: Option<PathBuf>,
    /// Person-row subsampling (as training).
    #[arg(long, default_value_t = 2)]
    pub subsample: usize,
    /// Also write the reports as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Seed of the uniform baseline.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        data,
        test_rooms,
        layout,
        subsample,
        json,
        seed,
    } = a;
    let d = sneak_train::config::DataConfig {
        data_dir: data,
        test_rooms,
        layout,
        subsample,
        ..Default::default()
    };
    let rs = baselines::run(&d, seed)?;
    println!("{}", eval::table_markdown(&rs));
    if let Some(p) = json {
        std::fs::write(&p, serde_json::to_string_pretty(&rs)?)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    Ok(())
}
