//! The PNG of [`Inspection`]: azimuth and distance histograms (with the median), the bucket
//! counts, and each room's spread of directions.

use super::{Inspection, R_BIN_M, THETA_BIN_DEG};
use crate::error::{GenError, Result};
use crate::font;
use plotters::prelude::*;
use std::path::Path;

impl Inspection {
    /// Draws the two histograms and the bucket counts side by side into a PNG at `path`.
    pub fn plot(&self, path: &Path) -> Result<()> {
        font::register();
        let tmp = crate::io::partial_name(path).with_extension("png");
        let draw = || -> std::result::Result<(), Box<dyn std::error::Error>> {
            let root = BitMapBackend::new(&tmp, (2000, 420)).into_drawing_area();
            root.fill(&WHITE)?;
            let panels = root.split_evenly((1, 4));
            let hist = |area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
                        title: &str,
                        xlabel: &str,
                        w: f64,
                        v: &[usize]|
             -> std::result::Result<(), Box<dyn std::error::Error>> {
                let ymax = v.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
                let mut c = ChartBuilder::on(area)
                    .caption(title, ("sans-serif", 20))
                    .margin(10)
                    .x_label_area_size(35)
                    .y_label_area_size(50)
                    .build_cartesian_2d(0.0..w * v.len() as f64, 0.0..ymax)?;
                c.configure_mesh().x_desc(xlabel).y_desc("clips").draw()?;
                c.draw_series(v.iter().enumerate().map(|(i, n)| {
                    Rectangle::new(
                        [(i as f64 * w, 0.0), ((i as f64 + 0.9) * w, *n as f64)],
                        BLUE.mix(0.6).filled(),
                    )
                }))?;
                Ok(())
            };
            hist(
                &panels[0],
                "azimuth of person clips",
                "deg (ccw from front)",
                THETA_BIN_DEG,
                &self.theta_hist,
            )?;
            let median = self.depth_median_m();
            hist(
                &panels[1],
                &format!("distance of person clips, median {median:.2} m"),
                "m",
                R_BIN_M,
                &self.r_hist,
            )?;
            let names: Vec<&String> = self.buckets.keys().collect();
            let counts: Vec<usize> = self.buckets.values().copied().collect();
            let ymax = counts.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.1;
            let mut c = ChartBuilder::on(&panels[2])
                .caption("clips per bucket", ("sans-serif", 20))
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d((0..names.len()).into_segmented(), 0.0..ymax)?;
            c.configure_mesh()
                .x_label_formatter(&|x| match x {
                    SegmentValue::CenterOf(i) => names
                        .get(*i)
                        .map(|s| s.replace('_', " "))
                        .unwrap_or_default(),
                    _ => String::new(),
                })
                .x_label_style(("sans-serif", 11))
                .y_desc("clips")
                .draw()?;
            c.draw_series(counts.iter().enumerate().map(|(i, n)| {
                Rectangle::new(
                    [
                        (SegmentValue::Exact(i), 0.0),
                        (SegmentValue::Exact(i + 1), *n as f64),
                    ],
                    GREEN.mix(0.6).filled(),
                )
            }))?;
            // Per room: the constant-front oracle (bar; 45° = uniform directions, dashed)
            // and the largest empty arc of azimuth / 4 (dot), both in degrees.
            let spreads = self.room_spreads();
            let mut c = ChartBuilder::on(&panels[3])
                .caption(
                    "per room: const-front (bar), largest gap/4 (dot), deg",
                    ("sans-serif", 16),
                )
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(50)
                .build_cartesian_2d((0..spreads.len().max(1)).into_segmented(), 0.0..90.0)?;
            c.configure_mesh()
                .x_label_formatter(&|x| match x {
                    SegmentValue::CenterOf(i) => {
                        spreads.get(*i).map(|s| s.room.clone()).unwrap_or_default()
                    }
                    _ => String::new(),
                })
                .x_label_style(("sans-serif", 11))
                .y_desc("deg")
                .draw()?;
            c.draw_series(spreads.iter().enumerate().map(|(i, s)| {
                Rectangle::new(
                    [
                        (SegmentValue::Exact(i), 0.0),
                        (SegmentValue::Exact(i + 1), s.const_front_deg),
                    ],
                    RED.mix(0.5).filled(),
                )
            }))?;
            c.draw_series(spreads.iter().enumerate().map(|(i, s)| {
                Circle::new(
                    (SegmentValue::CenterOf(i), s.largest_gap_deg / 4.0),
                    5,
                    BLACK.filled(),
                )
            }))?;
            c.draw_series(DashedLineSeries::new(
                [
                    (SegmentValue::Exact(0), 45.0),
                    (SegmentValue::Exact(spreads.len().max(1)), 45.0),
                ],
                6,
                4,
                BLACK.stroke_width(1),
            ))?;
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| GenError::Output {
            path: path.to_path_buf(),
            reason: format!("cannot draw the plot: {e}"),
        })?;
        std::fs::rename(&tmp, path).map_err(|e| GenError::io(path, e))
    }
}
