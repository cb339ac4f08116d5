//! The series of the comparison figure ([`CompareSeries`]: a run or a baseline with its report
//! and curve), the buckets it charts and each series' colour.

use super::metrics::best;
use crate::eval::EvalReport;
use plotters::prelude::*;
use sneak_plot::PALETTE;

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
