//! The comparison figure of [`crate::compare`]: held-out MAE per bucket as grouped bars (top),
//! held-out MAE per epoch of every run with the baselines as flat lines (bottom), and one legend
//! for both with each series' key numbers (right).

use super::compare_panels as panels;
use super::series::{CompareSeries, fill};
use plotters::coord::Shift;
use plotters::prelude::*;
use sneak_plot::{DrawResult, LABEL_PX, TITLE_PX};

/// Size of the comparison PNG (px).
pub const COMPARE_SIZE: (u32, u32) = (1500, 940);

/// Draws the figure; `title` goes on top (e.g. the held-out rooms and clip count).
pub fn draw_compare<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    series: &[CompareSeries],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    sneak_plot::register_font();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", TITLE_PX + 4))?;
    let (w, h) = root.dim_in_pixel();
    let (charts, key) = root.split_horizontally(w.saturating_sub(400));
    let (top, bottom) = charts.split_vertically(h * 53 / 100);
    panels::bars(&top, series)?;
    panels::curves(&bottom, series)?;
    draw_key(&key, series)
}

/// The shared legend: a swatch, the name and its key numbers per series, then the chance line.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    series: &[CompareSeries],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let font = |px: u32| ("sans-serif", px).into_font().color(&BLACK);
    area.draw(&Text::new("Series", (10, 20), font(TITLE_PX)))?;
    let mut y = 60;
    for (k, s) in series.iter().enumerate() {
        area.draw(&Rectangle::new([(10, y), (28, y + 18)], fill(s, k)))?;
        area.draw(&Text::new(s.name.clone(), (36, y), font(LABEL_PX + 2)))?;
        area.draw(&Text::new(s.summary(), (36, y + 20), font(LABEL_PX)))?;
        y += 50;
    }
    let grey = sneak_plot::REFERENCE.stroke_width(2);
    area.draw(&PathElement::new(vec![(10, y + 9), (28, y + 9)], grey))?;
    area.draw(&Text::new(
        "chance (uniform guess), 90°",
        (36, y),
        font(LABEL_PX + 2),
    ))?;
    let notes = [
        "Bars: MAE per bucket; solid = run,",
        "pale = baseline. Curves: dot = best epoch;",
        "dashed = a baseline's overall MAE.",
    ];
    for (i, n) in notes.iter().enumerate() {
        area.draw(&Text::new(*n, (10, y + 40 + 20 * i as i32), font(LABEL_PX)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::{dark, render, report, written_twice};
    use super::super::{SeriesKind, chart_buckets};
    use super::*;

    fn series() -> Vec<CompareSeries> {
        let run = |name: &str, base: f64| CompareSeries {
            name: name.into(),
            kind: SeriesKind::Run,
            report: report(name, base),
            curve: (1..=6)
                .map(|e| (e as f64, 90.0 - base / 6.0 * e as f64))
                .collect(),
        };
        let mut v = vec![run("seed-1", 30.0), run("seed-2", 42.0)];
        v.push(CompareSeries {
            kind: SeriesKind::Baseline,
            curve: Vec::new(),
            ..run("SRP-PHAT (all mics)", 60.0)
        });
        v
    }

    #[test]
    fn buckets_follow_the_paper_then_overall() {
        assert_eq!(
            chart_buckets(&series()),
            ["sneaky_static", "normal_static", "loud_dynamic", "overall"]
        );
        let s = &series()[0];
        assert_eq!(s.summary(), "run, overall 37.0°; best 60.0° at epoch 6");
        assert_eq!(series()[2].summary(), "baseline, overall 67.0°");
    }

    #[test]
    fn compare_png_is_atomic_deterministic_and_has_text() {
        let title = "2 runs and 1 baseline on held-out room-c";
        let bytes = written_twice(|p| {
            Ok(sneak_plot::write_png(p, COMPARE_SIZE, |r| {
                draw_compare(r, title, &series())
            })?)
        });
        // Look at it: SNEAK_PLOT_DUMP=/tmp/x.png cargo test --release -p sneak-train compare_png
        if let Some(p) = std::env::var_os("SNEAK_PLOT_DUMP") {
            std::fs::write(p, &bytes).unwrap();
        }
        let (w, h) = COMPARE_SIZE;
        let buf = render(COMPARE_SIZE, |r| draw_compare(r, title, &series()));
        assert!(
            dark(&buf, w, (w / 4, 3 * w / 4), (0, 30)) > 300,
            "figure title"
        );
        assert!(
            dark(&buf, w, (w - 390, w), (40, 80)) > 100,
            "legend heading"
        );
        // Bucket names under the bars: the band just below the bar chart's x axis.
        let y0 = h * 53 / 100 - 50;
        assert!(
            dark(&buf, w, (80, w - 420), (y0, y0 + 30)) > 200,
            "bucket labels"
        );
        let other = render(COMPARE_SIZE, |r| {
            draw_compare(r, "another title", &series())
        });
        assert_ne!(buf[..(30 * w * 3) as usize], other[..(30 * w * 3) as usize]);
    }
}
