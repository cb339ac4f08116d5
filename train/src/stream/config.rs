//! `[generate]`: where streamed training data comes from (a sneak-gen preset or config file),
//! how the pool of rooms is drawn, and the held-out rooms.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// How the training rooms are drawn over the epochs: a window of rooms that moves on by a
/// fixed number each epoch ([`GenerateConfig::window`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pool {
    /// The generator config's rooms (or `rooms`), rendered once; their features are kept and
    /// every epoch goes over them (what training on the written dataset of that config does).
    #[default]
    Fixed,
    /// `rooms_per_epoch` new rooms every epoch: epoch e trains on rooms `[e·R, (e+1)·R)`.
    Fresh,
    /// A window of `rooms` rooms of which the `rooms_per_epoch` oldest are replaced by new ones
    /// every epoch: epoch e trains on rooms `[e·k, e·k + W)`. Each room is seen W/k times, so
    /// the cost of rendering it is shared by that many epochs.
    Rolling,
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
    /// Rooms of a fixed pool or of a rolling window; unset: the generator config's `rooms`.
    pub rooms: Option<usize>,
    /// Fixed pool or fresh rooms every epoch.
    pub pool: Pool,
    /// New rooms per epoch of a fresh pool or a rolling window.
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
    /// Rendering threads (unset: one per core).
    pub render_threads: Option<usize>,
    /// Niceness of the rendering threads (0–19; Linux): above 0 the trainer's threads go
    /// first, so while an epoch trains rendering uses mostly what the trainer leaves idle
    /// (at 10 it gets about a tenth of a contended core; at 19 other jobs on the machine
    /// starve it too). Only timing changes, never what is rendered.
    pub render_nice: i32,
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
            render_threads: None,
            render_nice: 10,
        }
    }
}

impl GenerateConfig {
    /// Checks the counts; errors name the field and value.
    pub fn validate(&self) -> Result<()> {
        if self.pool != Pool::Fixed && self.rooms_per_epoch == 0 {
            return Err(Error::invalid(
                "generate.rooms_per_epoch",
                0,
                "must be >= 1 for a fresh pool or a rolling window",
            ));
        }
        if let (Pool::Rolling, Some(w)) = (self.pool, self.rooms)
            && self.rooms_per_epoch > w
        {
            return Err(Error::invalid(
                "generate.rooms_per_epoch",
                self.rooms_per_epoch,
                &format!("is more than the rolling window of {w} rooms (use pool = \"fresh\")"),
            ));
        }
        if !(0..=19).contains(&self.render_nice) {
            return Err(Error::invalid(
                "generate.render_nice",
                self.render_nice,
                "must be in 0..=19",
            ));
        }
        if self.render_threads == Some(0) {
            return Err(Error::invalid("generate.render_threads", 0, "must be >= 1"));
        }
        if self.rooms == Some(0) {
            return Err(Error::invalid("generate.rooms", 0, "must be >= 1"));
        }
        if self.prefetch_rooms == 0 {
            return Err(Error::invalid("generate.prefetch_rooms", 0, "must be >= 1"));
        }
        Ok(())
    }

    /// (window W, step k) over the generator config's rooms given its `rooms`: epoch e trains
    /// on rooms `[e·k, e·k + W)`; fixed is k = 0, fresh is k = W.
    pub fn window(&self, config_rooms: usize) -> (usize, usize) {
        let w = self.rooms.unwrap_or(config_rooms);
        match self.pool {
            Pool::Fixed => (w, 0),
            Pool::Fresh => (self.rooms_per_epoch, self.rooms_per_epoch),
            Pool::Rolling => (w, self.rooms_per_epoch),
        }
    }

    /// Rooms a run of `epochs` epochs renders: W + (epochs − 1)·k.
    pub fn total_rooms(&self, config_rooms: usize, epochs: usize) -> usize {
        let (w, k) = self.window(config_rooms);
        w + epochs.saturating_sub(1) * k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pools_are_windows_over_the_generated_rooms() {
        let mut g = GenerateConfig {
            rooms_per_epoch: 8,
            ..Default::default()
        };
        assert_eq!((g.window(64), g.total_rooms(64, 20)), ((64, 0), 64));
        g.pool = Pool::Fresh;
        assert_eq!((g.window(64), g.total_rooms(64, 20)), ((8, 8), 160));
        g.pool = Pool::Rolling;
        g.rooms = Some(32);
        assert_eq!(
            (g.window(64), g.total_rooms(64, 20)),
            ((32, 8), 32 + 19 * 8)
        );
        g.rooms_per_epoch = 33;
        assert!(
            g.validate()
                .unwrap_err()
                .to_string()
                .contains("rolling window")
        );
    }
}
