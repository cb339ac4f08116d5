//! The two charts of the comparison figure: MAE per bucket and MAE per epoch.

use super::curves::{chance_line, epoch_axis, mae_mesh};
use super::metrics::{CHANCE_DEG, best};
use super::series::{CompareSeries, SeriesKind, chart_buckets, colour, fill};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sneak_plot::{DrawResult, LABEL_PX, TITLE_PX};

/// Grouped bars: one group per bucket (names under it), one bar per series.
pub(super) fn bars<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[CompareSeries],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let buckets = chart_buckets(series);
    let groups = buckets.len() as f64;
    let values = series
        .iter()
        .flat_map(|s| buckets.iter().filter_map(|b| s.mae(b)));
    let ymax = values.fold(CHANCE_DEG, f64::max) * 1.12;
    // How many clips each bar averages: few clips make a noisy bar.
    let n = series
        .iter()
        .flat_map(|s| s.report.buckets.values())
        .map(|m| m.n_person);
    let (lo, hi) = n
        .filter(|&k| k > 0)
        .fold((usize::MAX, 0), |(a, b), k| (a.min(k), b.max(k)));
    let title = match (lo, hi) {
        (usize::MAX, _) => "Held-out MAE per bucket (movement, robot)".to_string(),
        (a, b) if a == b => {
            format!("Held-out MAE per bucket (movement, robot): {a} person clips each")
        }
        (a, b) => format!("Held-out MAE per bucket (movement, robot): {a}–{b} person clips each"),
    };
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", TITLE_PX))
        .margin(12)
        .x_label_area_size(34)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..groups, 0.0..ymax)?;
    c.configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc("angular MAE on person clips (°)")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", LABEL_PX))
        .draw()?;
    let width = 0.84 / series.len().max(1) as f64;
    for (k, s) in series.iter().enumerate() {
        let style = fill(s, k);
        c.draw_series(buckets.iter().enumerate().filter_map(|(g, b)| {
            let x0 = g as f64 + 0.08 + width * k as f64;
            Some(Rectangle::new(
                [(x0, 0.0), (x0 + width * 0.92, s.mae(b)?)],
                style,
            ))
        }))?;
    }
    c.draw_series(DashedLineSeries::new(
        [(0.0, CHANCE_DEG), (groups, CHANCE_DEG)],
        8,
        5,
        sneak_plot::REFERENCE.stroke_width(2),
    ))?;
    // Bucket names centred under their groups, horizontal ("sneaky static").
    let label = ("sans-serif", LABEL_PX + 2)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (g, b) in buckets.iter().enumerate() {
        let (x, y) = c.backend_coord(&(g as f64 + 0.5, 0.0));
        area.draw(&Text::new(
            b.replace('_', " "),
            (x - area.get_base_pixel().0, y - area.get_base_pixel().1 + 8),
            label.clone(),
        ))?;
    }
    Ok(())
}

/// Held-out MAE per epoch: a line per run (dot at its best epoch), a flat dashed line per
/// baseline at its overall MAE, and the chance line.
pub(super) fn curves<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[CompareSeries],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let last = series
        .iter()
        .flat_map(|s| s.curve.iter())
        .map(|p| p.0 as usize)
        .max();
    let (xmax, ticks) = epoch_axis(last.unwrap_or(1));
    let ys = series
        .iter()
        .flat_map(|s| s.curve.iter().map(|p| p.1).chain(s.mae("overall")));
    let ymax = ys.fold(CHANCE_DEG, f64::max) * 1.12;
    let mut c = ChartBuilder::on(area)
        .caption(
            "Held-out MAE per epoch (baselines: overall, flat)",
            ("sans-serif", TITLE_PX),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(1.0..xmax, 0.0..ymax)?;
    mae_mesh(&mut c, ticks)?;
    for (k, s) in series.iter().enumerate() {
        let col = colour(k);
        match s.kind {
            SeriesKind::Run => {
                c.draw_series(LineSeries::new(s.curve.clone(), col.stroke_width(2)))?;
                c.draw_series(best(&s.curve).map(|p| Circle::new(p, 5, col.filled())))?;
            }
            SeriesKind::Baseline => {
                if let Some(v) = s.mae("overall") {
                    let line = [(1.0, v), (xmax, v)];
                    c.draw_series(DashedLineSeries::new(line, 4, 4, col.stroke_width(2)))?;
                }
            }
        }
    }
    chance_line(&mut c, xmax)
}
