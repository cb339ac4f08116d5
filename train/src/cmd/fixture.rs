//! `sneak-train fixture`: the small synthetic fixture dataset (quick start and tests).

use anyhow::{Result, bail};
use sneak_train::fixture;
use std::path::PathBuf;

/// Arguments of `sneak-train fixture`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folder.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Number of rooms (room-a, room-b, …).
    #[arg(long, default_value_t = 3)]
    pub rooms: usize,
    /// Person clips per room × movement × robot state.
    #[arg(long, default_value_t = 6)]
    pub per_bucket: usize,
    /// Empty clips per room × robot state.
    #[arg(long, default_value_t = 6)]
    pub empty_per_robot: usize,
    /// Seed.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        out,
        rooms,
        per_bucket,
        empty_per_robot,
        seed,
    } = a;
    if rooms == 0 {
        bail!("--rooms must be at least 1");
    }
    let c = fixture::FixtureConfig {
        rooms: (0..rooms)
            .map(|i| format!("room-{}", (b'a' + (i % 26) as u8) as char))
            .collect(),
        per_bucket,
        empty_per_robot,
        seed,
        ..Default::default()
    };
    let n = fixture::write_fixture(&out, &c)?;
    println!("wrote {n} clips to {}", out.display());
    Ok(())
}
