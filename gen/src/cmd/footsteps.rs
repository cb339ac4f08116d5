//! `sneak-gen footsteps` (not written yet).

/// Arguments of `sneak-gen footsteps`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sneak-gen footsteps` is not implemented yet")
}
