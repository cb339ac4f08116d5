//! `sneak-gen init`: write the commented default config.

use anyhow::bail;
use sneak_gen::config::default_config_text;
use std::path::PathBuf;

/// Arguments of `sneak-gen init`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Write the commented default config",
    long_about = "Write the commented default config (every key with its default value and unit) to FILE, or print it with `-`. Edit it and pass it to `generate --config`."
)]
pub struct Args {
    /// Where to write it (`-` prints to stdout).
    #[arg(default_value = "sneak.toml", value_name = "FILE")]
    pub file: PathBuf,
    /// Overwrite FILE if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> anyhow::Result<()> {
    if a.file.as_os_str() == "-" {
        print!("{}", default_config_text());
        return Ok(());
    }
    if a.file.exists() && !a.force {
        bail!("{} exists; pass --force to overwrite it", a.file.display());
    }
    sneak_format::write_atomic(&a.file, default_config_text().as_bytes())?;
    println!("wrote {}", a.file.display());
    Ok(())
}
