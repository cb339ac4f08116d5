//! `sneak-gen plot` (not written yet).

/// Arguments of `sneak-gen plot`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sneak-gen plot` is not implemented yet")
}
