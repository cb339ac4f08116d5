//! The per-room panels: the share of a room's person clips per 30° of azimuth and per 0.5 m of
//! distance (one line per room, in the room's colour), and the constant-front oracle error per
//! room with its largest empty arc.

use super::{caption, slots};
use crate::inspect::spread::median;
use crate::inspect::{Inspection, R_BIN_M, R_MAX_M, THETA_BIN_DEG};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sneak_plot::{DrawResult, LABEL_PX, legend, stroke, swatch};
use std::collections::BTreeMap;

/// Shares (%) of `values` per bin of `width` from 0; the last bin also takes everything beyond.
fn shares(values: &[f64], width: f64, bins: usize) -> Vec<f64> {
    let mut h = vec![0usize; bins];
    for v in values {
        h[((v.max(0.0) / width) as usize).min(bins - 1)] += 1;
    }
    let n = values.len().max(1) as f64;
    h.into_iter().map(|k| 100.0 * k as f64 / n).collect()
}

/// A per-room line chart: each room's share of values per bin of `width`.
struct RoomLines<'a> {
    title: &'a str,
    x_desc: &'a str,
    per_room: &'a BTreeMap<String, Vec<f64>>,
    width: f64,
    bins: usize,
    /// The distance between x ticks.
    tick: f64,
    /// A dashed horizontal reference line: its share (%) and legend entry.
    reference: Option<(f64, String)>,
}

/// Draws the lines (points at the bin centres) with `label(room, values)` in the legend.
fn room_lines<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
    spec: RoomLines<'_>,
    label: impl Fn(&str, &[f64]) -> String,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let (width, bins) = (spec.width, spec.bins);
    let lines: Vec<(&String, Vec<f64>)> = spec
        .per_room
        .iter()
        .map(|(r, v)| (r, shares(v, width, bins)))
        .collect();
    let top = lines.iter().flat_map(|(_, s)| s.iter().copied());
    // Head room above the lines for the legend.
    let ymax = top.fold(100.0 / bins as f64, f64::max) * 1.8;
    let x = (0.0..width * bins as f64).step(spec.tick);
    let mut c = ChartBuilder::on(area)
        .caption(spec.title, caption())
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x, 0.0..ymax)?;
    c.configure_mesh()
        .x_desc(spec.x_desc)
        .y_desc("share of the room's person clips (%)")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    for (room, s) in &lines {
        let col = ins.room_colour(room);
        let pts: Vec<(f64, f64)> = s
            .iter()
            .enumerate()
            .map(|(i, v)| ((i as f64 + 0.5) * width, *v))
            .collect();
        c.draw_series(LineSeries::new(pts.clone(), col.stroke_width(2)))?
            .label(label(room, &spec.per_room[*room]))
            .legend(stroke(col.stroke_width(2)));
        c.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, col.filled())))?;
    }
    if let Some((y, text)) = spec.reference {
        let grey = sneak_plot::REFERENCE.stroke_width(2);
        let line = [(0.0, y), (width * bins as f64, y)];
        c.draw_series(DashedLineSeries::new(line, 6, 4, grey))?
            .label(text)
            .legend(stroke(grey));
    }
    legend(&mut c, SeriesLabelPosition::UpperRight)
}

/// Per room: the share of person clips per 30° of azimuth, against uniform directions.
pub(super) fn azimuth<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let bins = (360.0 / THETA_BIN_DEG) as usize;
    let uniform = 100.0 / bins as f64;
    let spec = RoomLines {
        title: "Person direction per room (share per 30°)",
        x_desc: "azimuth, counter-clockwise from the robot's front (°)",
        per_room: &ins.room_theta_deg,
        width: THETA_BIN_DEG,
        bins,
        tick: THETA_BIN_DEG,
        reference: Some((uniform, format!("uniform directions, {uniform:.1} %"))),
    };
    room_lines(area, ins, spec, |room, v| {
        format!("{room} ({} clips)", v.len())
    })
}

/// Per room: the share of person clips per 0.5 m of distance, with each room's median.
pub(super) fn distance<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let x_desc = format!(
        "distance from the robot (m; the last bin holds {:.1} m and beyond)",
        R_MAX_M - R_BIN_M
    );
    let spec = RoomLines {
        title: "Person distance per room (share per 0.5 m)",
        x_desc: &x_desc,
        per_room: &ins.room_depths_m,
        width: R_BIN_M,
        bins: (R_MAX_M / R_BIN_M) as usize,
        tick: 1.0,
        reference: None,
    };
    room_lines(area, ins, spec, |room, v| {
        format!("{room}: median {:.2} m", median(v))
    })
}

/// Per room: the constant-front oracle's mean error (bar), labelled with the largest arc of
/// azimuth holding no person clip, against 45° for directions all around.
pub(super) fn spread<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ins: &Inspection,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let spreads = ins.room_spreads();
    let n = spreads.len().max(1);
    let mut c = ChartBuilder::on(area)
        .caption("Constant-front oracle error per room", caption())
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(slots(n), 0.0..100.0)?;
    c.configure_mesh()
        .disable_x_mesh()
        .x_label_formatter(&|x| match x {
            SegmentValue::CenterOf(i) => spreads.get(*i).map_or(String::new(), |s| s.room.clone()),
            _ => String::new(),
        })
        .x_desc("room (bar label: mean error, largest arc without a person clip)")
        .y_desc("error of facing the nearer mic pair (°)")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    let bars = spreads.iter().enumerate().map(|(i, s)| {
        let mut r = Rectangle::new(
            [
                (SegmentValue::Exact(i), 0.0),
                (SegmentValue::Exact(i + 1), s.const_front_deg),
            ],
            ins.room_colour(&s.room).mix(0.75).filled(),
        );
        r.set_margin(0, 0, 12, 12);
        r
    });
    c.draw_series(bars)?
        .label("constant-front oracle MAE (room colours)")
        .legend(swatch(BLACK.mix(0.35)));
    // At the bar's foot, clear of the 45° line whatever the bar's height.
    let font = ("sans-serif", LABEL_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    c.draw_series(spreads.iter().enumerate().map(|(i, s)| {
        let text = format!("{:.1}°, gap {:.0}°", s.const_front_deg, s.largest_gap_deg);
        Text::new(text, (SegmentValue::CenterOf(i), 2.0), font.clone())
    }))?;
    let grey = sneak_plot::REFERENCE.stroke_width(2);
    let line = [
        (SegmentValue::Exact(0), 45.0),
        (SegmentValue::Exact(n), 45.0),
    ];
    c.draw_series(DashedLineSeries::new(line, 6, 4, grey))?
        .label("directions all around, 45°")
        .legend(stroke(grey));
    legend(&mut c, SeriesLabelPosition::UpperRight)
}
