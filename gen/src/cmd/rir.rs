//! `sneak-gen rir` (not written yet).

/// Arguments of `sneak-gen rir`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sneak-gen rir` is not implemented yet")
}
