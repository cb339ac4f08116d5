//! The trainer's figures: `metrics.csv` rows, `curves.png` ([`write_png`]) and the run
//! comparison ([`draw_compare`], driven by [`crate::compare`]).
//!
//! Every PNG is drawn the same way: the embedded DejaVu Sans at the sizes below, the palette
//! [`PALETTE`], a title, labelled axes with units and a legend, and is written through
//! [`write_atomic`] so a reader never sees half a file.

mod compare;
mod compare_panels;
mod curves;

pub use compare::{COMPARE_SIZE, CompareSeries, SeriesKind, chart_buckets, draw_compare};
pub use curves::{CURVES_SIZE, draw_curves, write_png};

use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What the drawing functions return: plotters' errors boxed (their types differ per backend).
pub type DrawResult = std::result::Result<(), Box<dyn std::error::Error>>;

// Font sizes are even: plotters 0.3.7 places each glyph at `trunc(size / 2 + top)`, which for
// an odd size rounds glyphs above and below the half-size line in opposite directions, so dots
// and commas float a pixel off the baseline.

/// Font size of panel titles (px).
pub const TITLE_PX: u32 = 22;
/// Font size of axis descriptions, tick labels and legends (px).
pub const LABEL_PX: u32 = 14;

/// Series colours, in order (Tableau 10: distinguishable, also in greyscale print).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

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
    move |source| Error::Csv {
        path: path.into(),
        source,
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

/// DejaVu Sans, embedded so every PNG renders the same without system fonts (the file and
/// its licence: `assets/fonts/README.md`; sneak-gen embeds the same one).
static FONT: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/fonts/DejaVuSans.ttf"
));

/// Registers the embedded font as plotters' `sans-serif` once per process. A failure could
/// only leave text blank (the bytes are a valid font), never panic.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}

/// The legend box every chart uses.
pub fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    c: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    c.configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", LABEL_PX))
        .draw()?;
    Ok(())
}

/// Draws a `size` PNG with `draw` into `.{stem}.partial.png` beside `path`, then renames it to
/// `path`: `path` appears only complete, and a failed drawing leaves no file behind.
pub fn write_atomic(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> Result<()> {
    register_font();
    // The bitmap backend picks the encoder from the extension: keep `.png` last.
    let stem = path
        .file_stem()
        .map_or("plot".into(), |s| s.to_string_lossy());
    let tmp = path.with_file_name(format!(".{stem}.partial.png"));
    let drawn = {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        draw(&root).and_then(|()| Ok(root.present()?))
    };
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::Plot {
            path: path.into(),
            msg: e.to_string(),
        });
    }
    std::fs::rename(&tmp, path).map_err(Error::io(path))
}

#[cfg(test)]
pub(crate) mod testing;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_drawing_leaves_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        let e = write_atomic(&p, (50, 50), |_| Err("no data".into())).unwrap_err();
        assert!(e.to_string().contains("no data"), "{e}");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn best_takes_the_lowest_and_the_first_on_ties() {
        assert_eq!(
            best(&[(1.0, 5.0), (2.0, 3.0), (3.0, 3.0)]),
            Some((2.0, 3.0))
        );
        assert_eq!(best(&[]), None);
    }
}
