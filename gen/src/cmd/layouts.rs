//! `sneak-gen layouts`: lists the built-in mic layouts, or prints one as TOML.

use sneak_scenes::{MicLayout, StretchGeometry};
use std::io::Write;

/// Arguments of `sneak-gen layouts`.
///
/// Without arguments, lists every built-in mic layout: its name, mic count, and each mic's
/// position in the robot frame (x forward, y left, z up, metres), polar pattern and look
/// direction (azimuth counter-clockwise from the robot's forward axis, elevation, degrees).
/// Channel order is the order listed. A layout TOML file given wherever a layout name is
/// accepted (`--layout FILE`, `layout = "FILE"` in a config) replaces the presets; copy
/// one with `--show NAME > my.toml` and edit it.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print this layout (a preset name or a layout file) as TOML instead of listing.
    #[arg(long, value_name = "NAME|FILE")]
    pub show: Option<String>,
    /// Also list (and validate) these layout files.
    #[arg(value_name = "FILE")]
    pub files: Vec<String>,
}

/// Runs the subcommand. A closed pipe (`sneak-gen layouts | head`) is not an error.
pub fn run(args: Args) -> anyhow::Result<()> {
    let text = render(args)?;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}

/// The text the subcommand prints.
fn render(args: Args) -> anyhow::Result<String> {
    use std::fmt::Write as _;
    let mut out = String::new();
    let robot = StretchGeometry::RE1;
    if let Some(name) = args.show {
        match MicLayout::preset_toml(&name) {
            Some(text) if !std::path::Path::new(&name).is_file() => out.push_str(text),
            _ => out.push_str(&MicLayout::load(&name, &robot)?.to_toml_string()?),
        }
        return Ok(out);
    }
    let mut layouts: Vec<MicLayout> = MicLayout::preset_names()
        .into_iter()
        .map(MicLayout::preset)
        .collect::<Result<_, _>>()?;
    for f in &args.files {
        layouts.push(MicLayout::load(f, &robot)?);
    }
    for (i, l) in layouts.iter().enumerate() {
        let default = if i == 0 { " (default)" } else { "" };
        writeln!(
            out,
            "{}{default}: {} mic(s) - {}",
            l.name,
            l.len(),
            l.description
        )?;
        for (k, m) in l.mics.iter().enumerate() {
            let [x, y, z] = m.position_m;
            writeln!(
                out,
                "  mic {k}: position ({x:+.3}, {y:+.3}, {z:.3}) m  {:<13} look az {:+7.2} deg, el {:+6.2} deg",
                m.pattern.name(),
                m.look_azimuth_deg,
                m.look_elevation_deg
            )?;
        }
    }
    Ok(out)
}
