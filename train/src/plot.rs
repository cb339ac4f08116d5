//! Training curves to CSV and PNG (plotters, bitmap backend, built-in font-free drawing).

use crate::error::{Error, Result};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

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

/// Writes `metrics.csv`.
pub fn write_csv(path: &Path, rows: &[EpochRow]) -> Result<()> {
    let mut w = csv::Writer::from_path(path).map_err(|source| Error::Csv {
        path: path.into(),
        source,
    })?;
    for r in rows {
        w.serialize(r).map_err(|source| Error::Csv {
            path: path.into(),
            source,
        })?;
    }
    w.flush().map_err(Error::io(path))
}

/// Draws train/test loss (left) and test MAE (right) against epoch into a PNG. Text is not
/// drawn (no font dependency): blue = train loss, red = test loss, green = test MAE (°, right
/// panel); the CSV carries the numbers.
pub fn write_png(path: &Path, rows: &[EpochRow]) -> Result<()> {
    let err = |e: String| Error::Plot {
        path: path.into(),
        msg: e,
    };
    if rows.is_empty() {
        return Ok(());
    }
    let root = BitMapBackend::new(path, (960, 400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let (l, r) = root.split_horizontally(480);
    let xmax = rows.last().map_or(1, |r| r.epoch).max(2) as f64;
    let fin = |v: f64| v.is_finite();
    let lmax = rows
        .iter()
        .flat_map(|r| [r.train_loss, r.test_loss])
        .filter(|v| fin(*v))
        .fold(1e-6, f64::max)
        * 1.1;
    let mut c = ChartBuilder::on(&l)
        .margin(20)
        .build_cartesian_2d(1.0..xmax, 0.0..lmax)
        .map_err(|e| err(e.to_string()))?;
    let line = |f: &dyn Fn(&EpochRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.epoch as f64, f(r)))
            .filter(|p| p.1.is_finite())
            .collect()
    };
    c.draw_series(LineSeries::new(line(&|r| r.train_loss), &BLUE))
        .map_err(|e| err(e.to_string()))?;
    c.draw_series(LineSeries::new(line(&|r| r.test_loss), &RED))
        .map_err(|e| err(e.to_string()))?;
    let mmax = rows
        .iter()
        .map(|r| r.test_mae_deg)
        .filter(|v| fin(*v))
        .fold(90.0, f64::max)
        * 1.1;
    let mut c2 = ChartBuilder::on(&r)
        .margin(20)
        .build_cartesian_2d(1.0..xmax, 0.0..mmax)
        .map_err(|e| err(e.to_string()))?;
    c2.draw_series(LineSeries::new(line(&|r| r.test_mae_deg), &GREEN))
        .map_err(|e| err(e.to_string()))?;
    c2.draw_series(LineSeries::new(
        vec![(1.0, 90.0), (xmax, 90.0)],
        &BLACK.mix(0.3),
    ))
    .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))
}
