//! `sneak-gen inspect`: summarise a dataset folder.

use sneak_gen::inspect::inspect;
use std::path::PathBuf;

/// Arguments of `sneak-gen inspect`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Summarise a dataset: clips per bucket, per-room angles and distances, PNR (text + PNG)",
    long_about = "Summarise a dataset folder in the Robot Kidnapper layout (ours or the recorded one): \
clips per bucket and room, azimuth and distance histograms of the person clips, the distance median, \
each room's angle spread (person clips per quadrant, largest empty arc of azimuth, the constant-front \
oracle's mean error: 45 deg for directions all around) and the oracle per bucket, and — for sneak-gen \
datasets — the person-to-noise ratios per style. Prints text and writes one PNG of six titled panels with labelled axes and legends: clips per bucket, each room's share of person clips per 30 deg of azimuth and per 0.5 m of distance (with its median), each room's constant-front oracle error and largest empty arc, the person-to-noise ratio per style (quartiles, min-max) and the distance histogram of all rooms with its median.\n\n\
Example: sneak-gen generate --out data/synth && sneak-gen inspect data/synth"
)]
pub struct Args {
    /// The dataset folder (holding data.csv).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Where to write the figure [default: DIR/meta/inspect.png, or ./inspect.png if DIR has no meta/].
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(a: Args) -> anyhow::Result<()> {
    let ins = inspect(&a.dir)?;
    print!("{ins}");
    let png = a.png.unwrap_or_else(|| {
        let meta = a.dir.join("meta");
        if meta.is_dir() {
            meta.join("inspect.png")
        } else {
            PathBuf::from("inspect.png")
        }
    });
    ins.plot(&png)?;
    println!("wrote {}", png.display());
    Ok(())
}
