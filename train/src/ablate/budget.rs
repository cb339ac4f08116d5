//! [`Budget`]: how much data and training every ablation row gets (`--budget`).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How much data and training each row gets: the same for every row.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Budget {
    /// Rooms generated (the last `test_rooms` of them are held out; default the last one).
    pub rooms: usize,
    /// Minutes of person recordings per room (empties come on top, `empty_fraction`).
    pub minutes: f64,
    /// Training epochs.
    pub epochs: usize,
    /// Optimiser steps per epoch at most (None = the whole training split).
    pub steps: Option<usize>,
    /// Training batch size.
    pub batch: usize,
    /// Adam learning rate.
    pub lr: f64,
}

impl Budget {
    /// A few minutes on 2 CPU cores: 3 rooms × 0.4 min, 3 epochs, batch 8.
    pub fn tiny() -> Budget {
        Budget {
            rooms: 3,
            minutes: 0.4,
            epochs: 3,
            steps: None,
            batch: 8,
            lr: 1e-3,
        }
    }
    /// Tens of minutes on 2 cores: 4 rooms × 1 min, 8 epochs.
    pub fn small() -> Budget {
        Budget {
            rooms: 4,
            minutes: 1.0,
            epochs: 8,
            steps: None,
            batch: 8,
            lr: 1e-3,
        }
    }
    /// Hours on a CPU, minutes on a GPU: 8 rooms × 4 min, 20 epochs, batch 16.
    pub fn medium() -> Budget {
        Budget {
            rooms: 8,
            minutes: 4.0,
            epochs: 20,
            steps: None,
            batch: 16,
            lr: 1e-3,
        }
    }

    /// Parses `PRESET[,key=value…]` or `key=value[,…]` (over `tiny`). Presets: `tiny`, `small`,
    /// `medium`; keys: `rooms`, `minutes`, `epochs`, `steps` (per epoch; `all` = no limit),
    /// `batch`, `lr`. Example: `small,epochs=4,steps=20`.
    pub fn parse(s: &str) -> Result<Budget> {
        let mut b = Budget::tiny();
        for (i, part) in s
            .split(',')
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .enumerate()
        {
            let Some((k, v)) = part.split_once('=') else {
                b = match part {
                    "tiny" if i == 0 => Budget::tiny(),
                    "small" if i == 0 => Budget::small(),
                    "medium" if i == 0 => Budget::medium(),
                    _ => {
                        return Err(Error::invalid(
                            "--budget",
                            part,
                            "use a preset (tiny, small, medium) first, then key=value (rooms, minutes, epochs, steps, batch, lr)",
                        ));
                    }
                };
                continue;
            };
            let (k, v) = (k.trim(), v.trim());
            let bad = |why: &str| Error::invalid(&format!("--budget {k}"), v, why);
            match k {
                "rooms" => b.rooms = v.parse().map_err(|_| bad("must be an integer >= 2"))?,
                "minutes" => {
                    b.minutes = v.parse().map_err(|_| bad("must be a number of minutes"))?
                }
                "epochs" => b.epochs = v.parse().map_err(|_| bad("must be an integer >= 1"))?,
                "steps" => {
                    b.steps = if v == "all" {
                        None
                    } else {
                        Some(v.parse().map_err(|_| bad("must be an integer or `all`"))?)
                    }
                }
                "batch" => b.batch = v.parse().map_err(|_| bad("must be an integer >= 1"))?,
                "lr" => b.lr = v.parse().map_err(|_| bad("must be a number"))?,
                _ => {
                    return Err(Error::invalid(
                        "--budget",
                        k,
                        "unknown key: use rooms, minutes, epochs, steps, batch, lr",
                    ));
                }
            }
        }
        b.validate()?;
        Ok(b)
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if self.rooms < 2 {
            return Err(Error::invalid(
                "budget.rooms",
                self.rooms,
                "needs at least 2 rooms (train + held out)",
            ));
        }
        if !(self.minutes.is_finite() && self.minutes > 0.0) {
            return Err(Error::invalid(
                "budget.minutes",
                self.minutes,
                "must be positive",
            ));
        }
        if self.epochs == 0 || self.batch == 0 || self.steps == Some(0) {
            return Err(Error::invalid(
                "budget",
                format!(
                    "epochs {} batch {} steps {:?}",
                    self.epochs, self.batch, self.steps
                ),
                "must be >= 1",
            ));
        }
        Ok(())
    }

    /// One line for tables: `3 rooms × 0.4 min, 3 epochs × all steps, batch 8, lr 0.001`.
    pub fn describe(&self) -> String {
        format!(
            "{} rooms × {} min of person recordings, {} epochs × {} steps, batch {}, lr {}",
            self.rooms,
            self.minutes,
            self.epochs,
            self.steps.map_or("all".to_string(), |s| format!("≤ {s}")),
            self.batch,
            self.lr
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_parses_presets_and_keys() {
        assert_eq!(Budget::parse("tiny").unwrap(), Budget::tiny());
        let b = Budget::parse("small,epochs=2,steps=5").unwrap();
        assert_eq!((b.rooms, b.epochs, b.steps), (4, 2, Some(5)));
        let b = Budget::parse("minutes=0.2,rooms=2").unwrap();
        assert_eq!((b.rooms, b.minutes, b.epochs), (2, 0.2, 3));
        assert!(Budget::parse("rooms=1").is_err());
        assert!(Budget::parse("epocs=1").is_err());
        assert!(Budget::parse("epochs=2,small").is_err());
    }
}
