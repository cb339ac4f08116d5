//! `sneak-gen layouts` (not written yet).

/// Arguments of `sneak-gen layouts`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Runs the subcommand.
pub fn run(_args: Args) -> anyhow::Result<()> {
    anyhow::bail!("`sneak-gen layouts` is not implemented yet")
}
