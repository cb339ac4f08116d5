//! The comparison figure of [`crate::compare`]: held-out MAE per bucket as grouped bars (top),
//! held-out MAE per epoch of every run with the baselines as flat lines (bottom), and one legend
//! for both with each series' key numbers (right).

use super::compare_panels as panels;
use super::{DrawResult, LABEL_PX, PALETTE, TITLE_PX, best};
use crate::eval::EvalReport;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Size of the comparison PNG (px).
pub const COMPARE_SIZE: (u32, u32) = (1500, 940);

/// A trained run or a classical baseline.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeriesKind {
    /// A trained network (has a per-epoch curve when it was evaluated every epoch).
    Run,
    /// A baseline without training (drawn as a flat line on the curves).
    Baseline,
}

/// One series of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareSeries {
    /// Legend and table name.
    pub name: String,
    /// Run or baseline.
    pub kind: SeriesKind,
    /// Its held-out report.
    pub report: EvalReport,
    /// Held-out MAE per epoch, (epoch, degrees); empty for baselines.
    pub curve: Vec<(f64, f64)>,
}

impl CompareSeries {
    /// MAE of a bucket (`"overall"` for all clips), degrees.
    pub fn mae(&self, bucket: &str) -> Option<f64> {
        if bucket == "overall" {
            return self.report.overall.mae_deg;
        }
        self.report.buckets.get(bucket).and_then(|m| m.mae_deg)
    }

    /// The legend's line of key numbers.
    pub fn summary(&self) -> String {
        let overall = self
            .mae("overall")
            .map_or("–".into(), |v| format!("{v:.1}°"));
        match (self.kind, best(&self.curve)) {
            (SeriesKind::Baseline, _) => format!("baseline, overall {overall}"),
            (SeriesKind::Run, Some((ep, v))) => {
                format!("run, overall {overall}; best {v:.1}° at epoch {ep:.0}")
            }
            (SeriesKind::Run, None) => format!("run, overall {overall}; no per-epoch eval"),
        }
    }
}

/// The person buckets any series scored, in the paper's order (then any others by name),
/// followed by `"overall"`.
pub fn chart_buckets(series: &[CompareSeries]) -> Vec<String> {
    let order = ["sneaky", "normal", "loud", "still"]
        .into_iter()
        .flat_map(|m| [format!("{m}_static"), format!("{m}_dynamic")]);
    let scored: std::collections::BTreeSet<String> = series
        .iter()
        .flat_map(|s| s.report.buckets.iter())
        .filter(|(_, m)| m.mae_deg.is_some())
        .map(|(k, _)| k.clone())
        .collect();
    let mut v: Vec<String> = order.filter(|b| scored.contains(b)).collect();
    v.extend(
        scored
            .iter()
            .filter(|b| !v.contains(b))
            .cloned()
            .collect::<Vec<_>>(),
    );
    v.push("overall".into());
    v
}

/// The colour of the `i`-th series.
pub(super) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The bar and swatch fill of series `s`, the `i`-th: solid for runs, pale for baselines.
pub(super) fn fill(s: &CompareSeries, i: usize) -> ShapeStyle {
    match s.kind {
        SeriesKind::Run => colour(i).filled(),
        SeriesKind::Baseline => colour(i).mix(0.45).filled(),
    }
}

/// Draws the figure; `title` goes on top (e.g. the held-out rooms and clip count).
pub fn draw_compare<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    series: &[CompareSeries],
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    super::register_font();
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
