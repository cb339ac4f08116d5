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

/// DejaVu Sans, embedded so every PNG renders the same without system fonts (the file and
/// its licence: `assets/fonts/README.md`; sneak-gen embeds the same one).
static FONT: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/fonts/DejaVuSans.ttf"
));

/// Registers the embedded font as plotters' `sans-serif` once per process. A failure could
/// only leave text blank (the bytes are a valid font), never panic.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ =
            plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, FONT);
    });
}

/// Size of `curves.png` (px).
pub const CURVES_SIZE: (u32, u32) = (1100, 460);

/// Writes `curves.png`: loss per epoch (train and held-out, left) and held-out angular MAE
/// (right, with chance at 90° and the best epoch marked), titled, with labelled axes, ticks
/// and legends. Written to a temporary name and renamed, so a reader never sees half a PNG.
pub fn write_png(path: &Path, rows: &[EpochRow]) -> Result<()> {
    let err = |e: String| Error::Plot {
        path: path.into(),
        msg: e,
    };
    if rows.is_empty() {
        return Ok(());
    }
    // The bitmap backend picks the encoder from the extension: keep `.png` last.
    let stem = path
        .file_stem()
        .map_or("curves".into(), |s| s.to_string_lossy());
    let tmp = path.with_file_name(format!(".{stem}.partial.png"));
    {
        let root = BitMapBackend::new(&tmp, CURVES_SIZE).into_drawing_area();
        draw_curves(&root, rows).map_err(err)?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    std::fs::rename(&tmp, path).map_err(Error::io(path))
}

/// Draws the two panels of `curves.png` on any plotters drawing area.
pub fn draw_curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[EpochRow],
) -> std::result::Result<(), String> {
    register_font();
    let e = |x: &dyn std::fmt::Display| x.to_string();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let (w, _) = root.dim_in_pixel();
    let (l, r) = root.split_horizontally(w / 2);
    let xmax = rows.last().map_or(1, |r| r.epoch).max(2) as f64;
    let line = |f: &dyn Fn(&EpochRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter()
            .map(|r| (r.epoch as f64, f(r)))
            .filter(|p| p.1.is_finite())
            .collect()
    };
    let lmax = rows
        .iter()
        .flat_map(|r| [r.train_loss, r.test_loss])
        .filter(|v| v.is_finite())
        .fold(1e-6, f64::max)
        * 1.1;
    let mut c = ChartBuilder::on(&l)
        .caption("Loss per epoch", ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(1.0..xmax, 0.0..lmax)
        .map_err(|x| e(&x))?;
    let epoch_ticks = (xmax as usize).clamp(2, 10);
    c.configure_mesh()
        .x_desc("epoch")
        .y_desc("loss (weighted sum of the three terms)")
        .x_labels(epoch_ticks)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|x| e(&x))?;
    for (name, color, f) in [
        (
            "train",
            BLUE,
            &(|r: &EpochRow| r.train_loss) as &dyn Fn(&EpochRow) -> f64,
        ),
        ("held-out", RED, &|r: &EpochRow| r.test_loss),
    ] {
        c.draw_series(LineSeries::new(line(f), color.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    c.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|x| e(&x))?;

    let mae = line(&|r| r.test_mae_deg);
    let best = mae.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    let title = match best {
        Some((ep, v)) => format!("Held-out MAE: best {v:.1}° at epoch {ep:.0}"),
        None => "Held-out MAE: not evaluated (eval_every_epoch off)".to_string(),
    };
    let mmax = mae.iter().map(|p| p.1).fold(90.0, f64::max) * 1.3;
    let mut c2 = ChartBuilder::on(&r)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(1.0..xmax, 0.0..mmax)
        .map_err(|x| e(&x))?;
    c2.configure_mesh()
        .x_desc("epoch")
        .y_desc("angular MAE on person clips (°)")
        .x_labels(epoch_ticks)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|x| e(&x))?;
    let green = RGBColor(0, 140, 60);
    c2.draw_series(LineSeries::new(mae.clone(), green.stroke_width(2)))
        .map_err(|x| e(&x))?
        .label("held-out MAE")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], green.stroke_width(2)));
    c2.draw_series(LineSeries::new(
        vec![(1.0, 90.0), (xmax, 90.0)],
        RGBColor(200, 60, 60).stroke_width(2),
    ))
    .map_err(|x| e(&x))?
    .label("chance (uniform guess), 90°")
    .legend(|(x, y)| {
        PathElement::new(
            vec![(x, y), (x + 18, y)],
            RGBColor(200, 60, 60).stroke_width(2),
        )
    });
    if let Some(p) = best {
        c2.draw_series(std::iter::once(Circle::new(p, 5, green.filled())))
            .map_err(|x| e(&x))?;
    }
    c2.configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 14))
        .draw()
        .map_err(|x| e(&x))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<EpochRow> {
        (1..=6)
            .map(|i| EpochRow {
                epoch: i,
                step: 10 * i,
                train_loss: 2.0 / i as f64,
                train_angle_px: 300.0,
                train_far: 0.5,
                train_presence: 0.4,
                test_loss: 2.5 / i as f64 + 0.1,
                test_mae_deg: if i == 2 {
                    f64::NAN
                } else {
                    80.0 - 5.0 * i as f64
                },
                test_presence_acc: 0.8,
                seconds: 1.0,
                data_wait_s: 0.1,
                samples_per_s: 100.0,
            })
            .collect()
    }

    #[test]
    fn curves_are_written_atomically_and_deterministically() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
        write_png(&a, &rows()).unwrap();
        write_png(&b, &rows()).unwrap();
        // Look at it: SNEAK_PLOT_DUMP=/tmp/curves.png cargo test --release -p sneak-train plot
        if let Some(p) = std::env::var_os("SNEAK_PLOT_DUMP") {
            write_png(Path::new(&p), &rows()).unwrap();
        }
        let bytes = std::fs::read(&a).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
        assert_eq!(bytes, std::fs::read(&b).unwrap());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file left: {names:?}");
    }

    #[test]
    fn the_titles_and_axis_labels_are_drawn() {
        let (w, h) = CURVES_SIZE;
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            draw_curves(&root, &rows()).unwrap();
            root.present().unwrap();
        }
        // Dark pixels in a band: text was rendered there (the background is white).
        let dark = |x0: u32, x1: u32, y0: u32, y1: u32| {
            let mut n = 0;
            for y in y0..y1 {
                for x in x0..x1 {
                    let i = ((y * w + x) * 3) as usize;
                    if buf[i] < 100 && buf[i + 1] < 100 && buf[i + 2] < 100 {
                        n += 1;
                    }
                }
            }
            n
        };
        assert!(dark(w / 8, 3 * w / 8, 0, 34) > 100, "left title");
        assert!(dark(w / 2 + w / 16, w - w / 16, 0, 34) > 100, "right title");
        assert!(dark(w / 8, 3 * w / 8, h - 24, h) > 50, "x-axis label");
        // The right title carries the best epoch's figure: 50.0° at epoch 6.
        let mut other = rows();
        other[5].test_mae_deg = 70.0;
        let mut buf2 = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf2, (w, h)).into_drawing_area();
            draw_curves(&root, &other).unwrap();
            root.present().unwrap();
        }
        let title_row = |b: &[u8]| b[..(34 * w * 3) as usize].to_vec();
        assert_ne!(
            title_row(&buf),
            title_row(&buf2),
            "the best-MAE title changes with the data"
        );
    }
}
