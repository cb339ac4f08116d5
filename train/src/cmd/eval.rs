//! `sneak-train eval`: a run on a test room, the paper's per-bucket table as Markdown and JSON.

use anyhow::{Context, Result};
use sneak_train::{clip_predictions, eval};
use std::path::PathBuf;

/// Arguments of `sneak-train eval`.
#[derive(clap::Args)]
pub struct Args {
    /// The run folder.
    #[arg(long, value_name = "RUN")]
    pub run: PathBuf,
    /// Dataset root.
    #[arg(long, value_name = "DIR")]
    pub data: PathBuf,
    /// Empty-room folder (default DIR/empty).
    #[arg(long, value_name = "DIR")]
    pub empty_dir: Option<PathBuf>,
    /// Held-out room(s).
    #[arg(long = "test-room", required = true, num_args = 1.., value_name = "ROOM")]
    pub test_rooms: Vec<String>,
    /// Also write the report as JSON.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Also write each clip's labels and predictions (azimuth, P(far), P(present)) as CSV.
    #[arg(long, value_name = "FILE")]
    pub predictions: Option<PathBuf>,
    /// Batch size.
    #[arg(long, default_value_t = 16)]
    pub batch: usize,
    /// Drop the last partial batch, as the original's test loader does.
    #[arg(long)]
    pub drop_last: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        run,
        data,
        empty_dir,
        test_rooms,
        json,
        predictions,
        batch,
        drop_last,
    } = a;
    let d = sneak_train::config::DataConfig {
        data_dir: data,
        empty_dir,
        test_rooms,
        ..Default::default()
    };
    let (r, clips, preds) = eval::evaluate_clips(&run, &d, batch, drop_last)?;
    println!("{}", eval::table_markdown(std::slice::from_ref(&r)));
    println!("{}", r.to_markdown());
    if let Some(p) = json {
        std::fs::write(&p, serde_json::to_string_pretty(&r)?)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = predictions {
        clip_predictions::write_csv(&p, &clip_predictions::rows(&clips, &preds))?;
    }
    Ok(())
}
