//! `sneak-train pretrain`: train from scratch on a dataset folder holding out `--test-room`,
//! or on rooms streamed from the generator (`--generate`).

use super::train_args::{TrainArgs, print_summary};
use anyhow::Result;
use clap::Args as ClapArgs;
use sneak_train::config::ExperimentConfig;
use sneak_train::stream::{GenerateConfig, Pool};
use sneak_train::training;
use std::path::PathBuf;

fn parse_pool(s: &str) -> std::result::Result<Pool, String> {
    match s {
        "fixed" => Ok(Pool::Fixed),
        "fresh" => Ok(Pool::Fresh),
        "rolling" => Ok(Pool::Rolling),
        _ => Err(format!("unknown pool {s:?}: use fixed, fresh or rolling")),
    }
}

/// Arguments of `sneak-train pretrain`.
#[derive(ClapArgs)]
#[command(
    after_long_help = "Streaming (needs a build with `--features generate`):\n  \
sneak-train pretrain --generate pretrain --config train/configs/transfer.toml --out RUN\n  \
sneak-train pretrain --generate gen.toml --pool fresh --rooms-per-epoch 50 --test-data T --out RUN\n\n\
With --generate no dataset is written: each room is rendered by sneak-gen's library on a \
background thread (the same samples `sneak-gen generate` writes for that config and seed), \
reduced to its clips' features and background profiles, and dropped. Held out: 4 generated \
rooms (heldout-00..03, seed generate.test_seed) or --test-data DIR (its --test-room rooms, \
all if none). The [generate] section of --config sets the same keys."
)]
pub struct Args {
    #[command(flatten)]
    pub train: TrainArgs,
    /// Stream rooms from the generator instead of reading --data: a sneak-gen preset
    /// (default, tiny, large, pretrain) or a sneak-gen config file.
    #[arg(long, value_name = "PRESET|FILE")]
    pub generate: Option<String>,
    /// fixed: the config's rooms, rendered once, every epoch over them; fresh: --rooms-per-epoch
    /// new rooms every epoch; rolling: a window of --rooms rooms, --rooms-per-epoch replaced each epoch.
    #[arg(long, value_parser = parse_pool)]
    pub pool: Option<Pool>,
    /// Rooms of a fixed pool or a rolling window (overrides the generator config's `rooms`).
    #[arg(long, value_name = "N")]
    pub rooms: Option<usize>,
    /// New rooms per epoch of a fresh pool or a rolling window.
    #[arg(long, value_name = "N")]
    pub rooms_per_epoch: Option<usize>,
    /// The data seed of the streamed rooms (overrides the generator config's `seed`).
    #[arg(long, value_name = "SEED")]
    pub data_seed: Option<u64>,
    /// Hold out this dataset folder's rooms (with --test-room: those) instead of generated ones.
    #[arg(long, value_name = "DIR")]
    pub test_data: Option<PathBuf>,
}

impl Args {
    /// The experiment config: the training flags, then the streaming flags.
    pub fn config(&self) -> Result<ExperimentConfig> {
        let mut c = self.train.config_over(ExperimentConfig::default())?;
        let streams = self.generate.is_some()
            || self.pool.is_some()
            || self.rooms.is_some()
            || self.rooms_per_epoch.is_some()
            || self.data_seed.is_some()
            || self.test_data.is_some();
        if streams {
            let g = c.generate.get_or_insert_with(GenerateConfig::default);
            if let Some(v) = &self.generate {
                if std::path::Path::new(v).is_file() {
                    g.config = Some(v.into());
                } else {
                    g.preset = v.clone();
                    g.config = None;
                }
            }
            if let Some(v) = self.pool {
                g.pool = v;
            }
            if self.rooms.is_some() {
                g.rooms = self.rooms;
            }
            if let Some(v) = self.rooms_per_epoch {
                g.rooms_per_epoch = v;
            }
            if self.data_seed.is_some() {
                g.seed = self.data_seed;
            }
            if self.test_data.is_some() {
                g.test_data = self.test_data.clone();
            }
        }
        self.train.checked(c)
    }
}

/// Runs the subcommand.
pub fn run(a: Args) -> Result<()> {
    let c = a.config()?;
    print_summary(&training::train(&c, &a.train.opts())?);
    Ok(())
}
