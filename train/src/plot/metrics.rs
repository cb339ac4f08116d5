//! `metrics.csv`: one [`EpochRow`] per epoch, and the curves read from it.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The chance line of angular MAE plots: a uniform guess is 90° off on average.
pub const CHANCE_DEG: f64 = 90.0;

/// JSON writes NaN as `null`; read `null` back as NaN.
fn nan_or<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One epoch's row of `metrics.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct EpochRow {
    /// Epoch, 1-based.
    pub epoch: usize,
    /// Optimiser steps so far.
    pub step: usize,
    /// Mean training loss of the epoch.
    #[serde(deserialize_with = "nan_or")]
    pub train_loss: f64,
    /// Mean training angle loss, pixels.
    #[serde(deserialize_with = "nan_or")]
    pub train_angle_px: f64,
    /// Mean training near/far BCE.
    #[serde(deserialize_with = "nan_or")]
    pub train_far: f64,
    /// Mean training presence BCE.
    #[serde(deserialize_with = "nan_or")]
    pub train_presence: f64,
    /// Test loss (NaN when not evaluated).
    #[serde(deserialize_with = "nan_or")]
    pub test_loss: f64,
    /// Test angular MAE, degrees (NaN when not evaluated).
    #[serde(deserialize_with = "nan_or")]
    pub test_mae_deg: f64,
    /// Test presence accuracy (NaN when not evaluated).
    #[serde(deserialize_with = "nan_or")]
    pub test_presence_acc: f64,
    /// Wall seconds of the epoch's training.
    #[serde(deserialize_with = "nan_or")]
    pub seconds: f64,
    /// Seconds of the epoch the training loop waited for the loader.
    #[serde(deserialize_with = "nan_or")]
    pub data_wait_s: f64,
    /// Training samples per second.
    #[serde(deserialize_with = "nan_or")]
    pub samples_per_s: f64,
}

fn csv_error(path: &Path) -> impl Fn(csv::Error) -> Error + '_ {
    move |source| {
        sneak_format::FormatError::Csv {
            path: path.into(),
            source,
        }
        .into()
    }
}

/// Writes `metrics.csv`.
pub fn write_csv(path: &Path, rows: &[EpochRow]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).map_err(csv_error(path))?;
    for r in rows {
        w.serialize(r).map_err(csv_error(path))?;
    }
    w.flush().map_err(Error::io(path))
}

/// Reads a `metrics.csv` written by [`write_csv`].
pub fn read_csv(path: &Path) -> Result<Vec<EpochRow>> {
    let mut r = csv::Reader::from_path(path).map_err(csv_error(path))?;
    r.deserialize()
        .map(|row| row.map_err(csv_error(path)))
        .collect()
}

/// The held-out MAE curve of `rows`: (epoch, degrees) of the epochs that were evaluated.
pub fn mae_curve(rows: &[EpochRow]) -> Vec<(f64, f64)> {
    rows.iter()
        .map(|r| (r.epoch as f64, r.test_mae_deg))
        .filter(|p| p.1.is_finite())
        .collect()
}

/// The lowest point of a curve (first one on ties).
pub fn best(curve: &[(f64, f64)]) -> Option<(f64, f64)> {
    curve
        .iter()
        .copied()
        .reduce(|a, b| if b.1 < a.1 { b } else { a })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn best_takes_the_lowest_and_the_first_on_ties() {
        assert_eq!(
            best(&[(1.0, 5.0), (2.0, 3.0), (3.0, 3.0)]),
            Some((2.0, 3.0))
        );
        assert_eq!(best(&[]), None);
    }
}
