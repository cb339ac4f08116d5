//! `curves.png`: loss per epoch (train and held-out) and held-out angular MAE per epoch.

use super::metrics::{CHANCE_DEG, EpochRow, best, mae_curve};
use crate::error::Result;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use sneak_plot::{DrawResult, LABEL_PX, PALETTE, TITLE_PX, legend};
use std::path::Path;

/// A chart with f64 axes (epochs × degrees, or losses).
pub type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Size of `curves.png` (px).
pub const CURVES_SIZE: (u32, u32) = (1100, 460);

/// Writes `curves.png`: loss per epoch (train and held-out, left) and held-out angular MAE
/// (right, with chance at 90° and the best epoch marked), titled, with labelled axes, ticks
/// and legends, atomically ([`sneak_plot::write_png`]). Nothing is written for no rows.
pub fn write_png(path: &Path, rows: &[EpochRow]) -> Result<()> {
    if rows.is_empty() {
        return Ok(());
    }
    Ok(sneak_plot::write_png(path, CURVES_SIZE, |root| {
        draw_curves(root, rows)
    })?)
}

/// The x axis of a per-epoch chart: epochs 1..=last (at least 2, so the range is not empty).
pub fn epoch_axis(last_epoch: usize) -> (f64, usize) {
    let xmax = last_epoch.max(2) as f64;
    (xmax, (xmax as usize).clamp(2, 10))
}

/// Draws the two panels of `curves.png` on any plotters drawing area.
pub fn draw_curves<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    rows: &[EpochRow],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    sneak_plot::register_font();
    root.fill(&WHITE)?;
    let (w, _) = root.dim_in_pixel();
    let (l, r) = root.split_horizontally(w / 2);
    let (xmax, epoch_ticks) = epoch_axis(rows.last().map_or(1, |r| r.epoch));
    let line = |f: fn(&EpochRow) -> f64| -> Vec<(f64, f64)> {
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
        .caption("Loss per epoch", ("sans-serif", TITLE_PX))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(1.0..xmax, 0.0..lmax)?;
    c.configure_mesh()
        .x_desc("epoch")
        .y_desc("loss (weighted sum of the three terms)")
        .x_labels(epoch_ticks)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", LABEL_PX))
        .draw()?;
    let train_loss: fn(&EpochRow) -> f64 = |r| r.train_loss;
    let test_loss: fn(&EpochRow) -> f64 = |r| r.test_loss;
    for (name, color, f) in [
        ("train", PALETTE[0], train_loss),
        ("held-out", PALETTE[3], test_loss),
    ] {
        c.draw_series(LineSeries::new(line(f), color.stroke_width(2)))?
            .label(name)
            .legend(sneak_plot::stroke(color.stroke_width(2)));
    }
    legend(&mut c, SeriesLabelPosition::UpperRight)?;

    let mae = mae_curve(rows);
    let best = best(&mae);
    let title = match best {
        Some((ep, v)) => format!("Held-out MAE: best {v:.1}° at epoch {ep:.0}"),
        None => "Held-out MAE: not evaluated (eval_every_epoch off)".to_string(),
    };
    let mmax = mae.iter().map(|p| p.1).fold(CHANCE_DEG, f64::max) * 1.3;
    let mut c2 = ChartBuilder::on(&r)
        .caption(title, ("sans-serif", TITLE_PX))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(1.0..xmax, 0.0..mmax)?;
    mae_mesh(&mut c2, epoch_ticks)?;
    let green = PALETTE[2];
    c2.draw_series(LineSeries::new(mae.clone(), green.stroke_width(2)))?
        .label("held-out MAE")
        .legend(sneak_plot::stroke(green.stroke_width(2)));
    chance_line(&mut c2, xmax)?;
    if let Some(p) = best {
        c2.draw_series(std::iter::once(Circle::new(p, 5, green.filled())))?;
    }
    legend(&mut c2, SeriesLabelPosition::UpperRight)
}

/// The mesh of an angular-MAE-per-epoch chart.
pub fn mae_mesh<DB: DrawingBackend>(c: &mut XyChart<'_, DB>, epoch_ticks: usize) -> DrawResult
where
    DB::ErrorType: 'static,
{
    c.configure_mesh()
        .x_desc("epoch")
        .y_desc("angular MAE on held-out person clips (°)")
        .x_labels(epoch_ticks)
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", LABEL_PX))
        .draw()?;
    Ok(())
}

/// The dashed 90° chance line of an MAE-per-epoch chart, with its legend entry.
pub fn chance_line<DB: DrawingBackend>(c: &mut XyChart<'_, DB>, xmax: f64) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let grey = sneak_plot::REFERENCE;
    c.draw_series(DashedLineSeries::new(
        [(1.0, CHANCE_DEG), (xmax, CHANCE_DEG)],
        8,
        5,
        grey.stroke_width(2),
    ))?
    .label("chance (uniform guess), 90°")
    .legend(sneak_plot::stroke(grey.stroke_width(2)));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::{dark, render, written_twice};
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
        let bytes = written_twice(|p| write_png(p, &rows()));
        // Look at it: SNEAK_PLOT_DUMP=/tmp/curves.png cargo test --release -p sneak-train plot
        if let Some(p) = std::env::var_os("SNEAK_PLOT_DUMP") {
            std::fs::write(p, &bytes).unwrap();
        }
    }

    #[test]
    fn the_titles_and_axis_labels_are_drawn() {
        let (w, h) = CURVES_SIZE;
        let buf = render(CURVES_SIZE, |root| draw_curves(root, &rows()));
        // Dark pixels in a band: text was rendered there (the background is white).
        assert!(
            dark(&buf, w, (w / 8, 3 * w / 8), (0, 34)) > 100,
            "left title"
        );
        assert!(
            dark(&buf, w, (w / 2 + w / 16, w - w / 16), (0, 34)) > 100,
            "right title"
        );
        assert!(
            dark(&buf, w, (w / 8, 3 * w / 8), (h - 24, h)) > 50,
            "x-axis label"
        );
        // The right title carries the best epoch's figure: 50.0° at epoch 6.
        let mut other = rows();
        other[5].test_mae_deg = 70.0;
        let buf2 = render(CURVES_SIZE, |root| draw_curves(root, &other));
        let title_row = |b: &[u8]| b[..(34 * w * 3) as usize].to_vec();
        assert_ne!(
            title_row(&buf),
            title_row(&buf2),
            "the best-MAE title changes with the data"
        );
    }
}
