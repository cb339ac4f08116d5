//! `sneak-train cv`: leave-one-room-out cross-validation.

use super::train_args::TrainArgs;
use anyhow::Result;
use sneak_train::cv;

/// Arguments of `sneak-train cv`.
#[derive(clap::Args)]
pub struct Args {
    /// Rooms to hold out in turn (default: every room of data.csv).
    #[arg(long, num_args = 1.., value_name = "ROOM")]
    pub rooms: Vec<String>,
    #[command(flatten)]
    pub train: TrainArgs,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let c = a.train.config()?;
    if c.generate.is_some() {
        anyhow::bail!(
            "cv holds out each room of a dataset folder in turn: pass --data DIR, not a [generate] section"
        );
    }
    let avg = cv::cross_validate(&c, &a.rooms, &a.train.opts())?;
    println!("{}", avg.to_markdown());
    println!("written: {}", c.out.join("cv.md").display());
    Ok(())
}
