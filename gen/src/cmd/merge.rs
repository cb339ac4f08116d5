//! `sneak-gen merge`: join shard folders into one dataset.

use sneak_gen::generate::merge;
use std::path::PathBuf;

/// Arguments of `sneak-gen merge`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Join shard folders into one dataset, identical to an unsharded run",
    long_about = "Join the folders written by `generate --shard I --num-shards N` (same config) into OUT. \
The result is byte-identical to an unsharded run. Files are hard-linked where possible, else copied; the shards are left as they are."
)]
pub struct Args {
    /// The merged dataset folder (created; may already hold some of the recordings).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Shard folders.
    #[arg(required = true, value_name = "SHARD_DIR")]
    pub shards: Vec<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> anyhow::Result<()> {
    let m = merge(&a.out, &a.shards)?;
    println!(
        "{}: {} recordings, {} clips, dataset sha256 {}",
        a.out.display(),
        m.recordings,
        m.clips,
        m.dataset_sha256
    );
    Ok(())
}
