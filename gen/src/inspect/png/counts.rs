//! The panels over the whole dataset: clips per bucket and the distance histogram of all rooms.

use super::{bucket_order, caption, slots};
use crate::inspect::{Inspection, R_BIN_M};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sneak_plot::{DrawResult, LABEL_PX, PALETTE, legend, stroke, swatch};

/// The recorded dataset's median person distance, which is also the near/far threshold (m).
const RECORDED_MEDIAN_M: f64 = 1.7;

/// Horizontal bars, one per bucket, with the bucket names on the y axis and the counts at the
/// bar ends.
pub(super) fn buckets<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    // Top to bottom in table order: the y axis counts upwards, so reverse.
    let mut names = bucket_order(ins.buckets.keys().cloned());
    names.reverse();
    let n = names.len().max(1);
    let xmax = ins.buckets.values().copied().max().unwrap_or(1).max(1) as f64 * 1.25;
    let mut c = ChartBuilder::on(area)
        .caption("Clips per bucket (movement, robot)", caption())
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(130)
        .build_cartesian_2d(0.0..xmax, slots(n))?;
    c.configure_mesh()
        .disable_y_mesh()
        .x_desc("clips (1-s windows)")
        .y_label_formatter(&|y| match y {
            SegmentValue::CenterOf(i) => {
                names.get(*i).map_or(String::new(), |s| s.replace('_', " "))
            }
            _ => String::new(),
        })
        .x_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    let (person, empty) = (PALETTE[0], PALETTE[7]);
    for (is_empty, label, colour) in [
        (false, "person clips", person),
        (true, "empty-room clips", empty),
    ] {
        let bars = names
            .iter()
            .enumerate()
            .filter(|(_, b)| b.starts_with("empty") == is_empty);
        let bars = bars.map(|(i, b)| {
            let mut r = Rectangle::new(
                [
                    (0.0, SegmentValue::Exact(i)),
                    (ins.buckets[b] as f64, SegmentValue::Exact(i + 1)),
                ],
                colour.filled(),
            );
            r.set_margin(3, 3, 0, 0);
            r
        });
        c.draw_series(bars)?.label(label).legend(swatch(colour));
    }
    let font = ("sans-serif", LABEL_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    c.draw_series(names.iter().enumerate().map(|(i, b)| {
        let v = ins.buckets[b];
        Text::new(
            format!(" {v}"),
            (v as f64, SegmentValue::CenterOf(i)),
            font.clone(),
        )
    }))?;
    legend(&mut c, SeriesLabelPosition::UpperRight)
}

/// Person clips per 0.5-m distance bin over all rooms, with the median and the recorded
/// dataset's median.
pub(super) fn distance_all<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let median = ins.depth_median_m();
    let xmax = R_BIN_M * ins.r_hist.len() as f64;
    let ymax = ins.r_hist.iter().copied().max().unwrap_or(1).max(1) as f64 * 1.3;
    let title = format!("Distance of person clips, all rooms: median {median:.2} m");
    let mut c = ChartBuilder::on(area)
        .caption(title, caption())
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..xmax, 0.0..ymax)?;
    c.configure_mesh()
        .x_desc(format!(
            "distance from the robot (m; the last bin holds {:.1} m and beyond)",
            xmax - R_BIN_M
        ))
        .y_desc("person clips")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    let bars = ins.r_hist.iter().enumerate().map(|(i, n)| {
        let x = i as f64 * R_BIN_M;
        Rectangle::new(
            [(x + 0.03, 0.0), (x + R_BIN_M - 0.03, *n as f64)],
            PALETTE[0].mix(0.7).filled(),
        )
    });
    c.draw_series(bars)?
        .label(format!("person clips per {R_BIN_M} m"))
        .legend(swatch(PALETTE[0].mix(0.7)));
    for (x, label, style) in [
        (
            median,
            format!("median, {median:.2} m"),
            BLACK.stroke_width(2),
        ),
        (
            RECORDED_MEDIAN_M,
            format!("recorded dataset's median, {RECORDED_MEDIAN_M} m"),
            PALETTE[3].stroke_width(2),
        ),
    ] {
        if x.is_finite() {
            c.draw_series(DashedLineSeries::new([(x, 0.0), (x, ymax)], 6, 4, style))?
                .label(label)
                .legend(stroke(style));
        }
    }
    legend(&mut c, SeriesLabelPosition::UpperRight)
}
