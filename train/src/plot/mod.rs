//! The trainer's figures: `metrics.csv` rows, `curves.png` ([`write_png`]) and the run
//! comparison ([`draw_compare`], driven by [`crate::compare`]).
//!
//! Every PNG is drawn as the generator's are ([`sneak_plot`]: the embedded DejaVu Sans, its
//! sizes and palette, a title, labelled axes with units and a legend) and written through
//! [`sneak_plot::write_png`], so a reader never sees half a file.

mod compare;
mod compare_panels;
mod curves;
mod metrics;
mod series;

pub use compare::{COMPARE_SIZE, draw_compare};
pub use curves::{CURVES_SIZE, draw_curves, write_png};
pub use metrics::{CHANCE_DEG, EpochRow, best, mae_curve, read_csv, write_csv};
pub use series::{CompareSeries, SeriesKind, chart_buckets};

pub use sneak_plot::{DrawResult, LABEL_PX, PALETTE, TITLE_PX, legend, register_font};

#[cfg(test)]
pub(crate) mod testing;
