//! `sneak-train ablate` in a build without the `ablate` feature: the generator is not linked,
//! so the subcommand only says how to get it.

use anyhow::{Result, bail};

/// Whatever was passed to `ablate` (ignored).
#[derive(clap::Args)]
#[command(disable_help_flag = true)]
pub struct Args {
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, num_args = 0..)]
    rest: Vec<String>,
}

/// Fails with the rebuild hint.
pub fn run(_: Args) -> Result<()> {
    bail!(
        "this sneak-train was built without the `ablate` feature (it links the generator, \
         sneak-gen); rebuild with `--features ablate`, e.g. \
         `cargo install --path train --features ablate` or \
         `cargo run --release -p sneak-train --features ablate -- ablate …`"
    )
}
