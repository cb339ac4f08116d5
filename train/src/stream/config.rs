//! `[generate]`: where streamed training data comes from (a sneak-gen preset or config file),
//! how the pool of rooms is drawn, and the held-out rooms.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// How the training rooms are drawn over the epochs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pool {
    /// The generator config's rooms, rendered once; their features are kept and every epoch
    /// goes over them (what training on the written dataset of that config does).
    #[default]
    Fixed,
    /// `rooms_per_epoch` new rooms every epoch: epoch e trains on rooms
    /// `[e·R, (e+1)·R)` of the config with `epochs × R` rooms; the next epoch's rooms render
    /// in the background while this one trains.
    Fresh,
}

/// The `[generate]` section: streaming instead of `data.data_dir`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct GenerateConfig {
    /// A sneak-gen preset (`default`, `tiny`, `large`, `pretrain`), used when `config` is unset.
    pub preset: String,
    /// A sneak-gen config file (TOML, as `sneak-gen init` writes); replaces the preset.
    pub config: Option<PathBuf>,
    /// The data seed (the generator config's `seed`); unset: the config's.
    pub seed: Option<u64>,
    /// Rooms of a fixed pool; unset: the generator config's `rooms`.
    pub rooms: Option<usize>,
    /// Fixed pool or fresh rooms every epoch.
    pub pool: Pool,
    /// New rooms per epoch of a fresh pool.
    pub rooms_per_epoch: usize,
    /// A dataset folder (either storage form) to hold out instead of generated rooms; its
    /// rooms `data.test_rooms` (all when empty) are the test side.
    pub test_data: Option<PathBuf>,
    /// Held-out generated rooms (named `heldout-NN`, drawn with `test_seed`) when there is no
    /// `test_data`; 0: no test side.
    pub test_rooms: usize,
    /// The held-out rooms' data seed.
    pub test_seed: u64,
    /// Rooms rendered ahead of the trainer (bounds memory: each is its clips' features).
    pub prefetch_rooms: usize,
}

impl Default for GenerateConfig {
    fn default() -> Self {
        GenerateConfig {
            preset: "pretrain".into(),
            config: None,
            seed: None,
            rooms: None,
            pool: Pool::Fixed,
            rooms_per_epoch: 64,
            test_data: None,
            test_rooms: 4,
            test_seed: 1_000_001,
            prefetch_rooms: 8,
        }
    }
}

impl GenerateConfig {
    /// Checks the counts; errors name the field and value.
    pub fn validate(&self) -> Result<()> {
        if self.pool == Pool::Fresh && self.rooms_per_epoch == 0 {
            return Err(Error::invalid(
                "generate.rooms_per_epoch",
                0,
                "must be >= 1 for a fresh pool",
            ));
        }
        if self.rooms == Some(0) {
            return Err(Error::invalid("generate.rooms", 0, "must be >= 1"));
        }
        if self.prefetch_rooms == 0 {
            return Err(Error::invalid("generate.prefetch_rooms", 0, "must be >= 1"));
        }
        Ok(())
    }
}
