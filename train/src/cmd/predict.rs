//! `sneak-train predict`: sliding-window inference over a multichannel WAV.

use anyhow::{Result, bail};
use sneak_train::predict;
use std::path::PathBuf;

/// Arguments of `sneak-train predict`.
#[derive(clap::Args)]
pub struct Args {
    /// The run folder.
    #[arg(long, value_name = "RUN")]
    pub run: PathBuf,
    /// The recording (any hound-readable WAV with the run's channel count).
    #[arg(value_name = "AUDIO.wav")]
    pub audio: PathBuf,
    /// Hop between windows, seconds.
    #[arg(long, default_value_t = 0.25)]
    pub hop: f64,
    /// Empty-room recording for the background profile (default: the recording's first 20 s).
    #[arg(long, value_name = "FILE")]
    pub empty: Option<PathBuf>,
    /// Repeat the whole inference N times and report windows/s (benchmark).
    #[arg(long, default_value_t = 1)]
    pub repeat: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let Args {
        run,
        audio,
        hop,
        empty,
        repeat,
        json,
    } = a;
    if hop.is_nan() || hop <= 0.0 {
        bail!("--hop must be positive, got {hop}");
    }
    let r = predict::predict_file(
        &run,
        &audio,
        &predict::PredictOptions {
            hop_s: hop,
            empty,
            repeat,
            ..Default::default()
        },
    )?;
    if json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!("start_s\ttheta_deg\tp_far\tp_present");
        for w in &r.windows {
            println!(
                "{:.2}\t{:.1}\t{:.3}\t{:.3}",
                w.start_s, w.theta_deg, w.far_prob, w.presence_prob
            );
        }
        eprintln!(
            "{} windows × {repeat}: {:.2} windows/s",
            r.windows.len(),
            r.windows_per_s
        );
    }
    Ok(())
}
