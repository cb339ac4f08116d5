//! The person-to-noise ratio per walking style, one value per recording (from
//! `meta/clips.csv`; other datasets get a note instead).

use super::{caption, slots};
use crate::inspect::Inspection;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use sneak_plot::{DrawResult, LABEL_PX, PALETTE, legend, stroke, swatch};

/// The quantile `q` of sorted values (nearest rank).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The styles with values, each's values sorted, loudest style first (drawn at the bottom:
/// the y axis counts upwards), unknown styles after the known ones by name.
fn sorted_styles(ins: &Inspection) -> Vec<(&String, Vec<f64>)> {
    let mut styles: Vec<(&String, Vec<f64>)> = ins
        .pnr_db
        .iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(s, v)| (s, v.clone()))
        .collect();
    for (_, v) in &mut styles {
        v.sort_by(f64::total_cmp);
    }
    // Loudest at the bottom, quietest on top (the y axis counts upwards).
    let loudness = |s: &str| {
        ["loud", "normal", "sneaky", "still"]
            .iter()
            .position(|k| *k == s)
    };
    styles.sort_by_key(|(s, _)| (loudness(s).unwrap_or(4), s.to_string()));
    styles
}

/// The x axis' span, dB: the values' range with room on the right for the median labels
/// and the legend; a fixed span when there are none.
fn x_span(styles: &[(&String, Vec<f64>)]) -> (f64, f64) {
    let all = styles.iter().flat_map(|(_, v)| v.iter().copied());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if lo.is_finite() {
        (lo - 3.0, hi + 0.45 * (hi - lo).max(5.0))
    } else {
        (-10.0, 30.0)
    }
}

/// One horizontal box per walking style: min–max whisker, 25–75 % box, median tick.
pub(super) fn pnr<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, ins: &Inspection) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let title = "Person-to-noise ratio per style (one value per recording)";
    let styles = sorted_styles(ins);
    let (lo, hi) = x_span(&styles);
    // One empty slot on top holds the legend.
    let n = styles.len().max(1) + 1;
    let mut c = ChartBuilder::on(area)
        .caption(title, caption())
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi, slots(n))?;
    c.configure_mesh()
        .disable_y_mesh()
        .x_desc("person-to-noise ratio (dB)")
        .y_label_formatter(&|y| match y {
            SegmentValue::CenterOf(i) => styles.get(*i).map_or(String::new(), |s| s.0.clone()),
            _ => String::new(),
        })
        .label_style(("sans-serif", LABEL_PX))
        .light_line_style(WHITE)
        .draw()?;
    if styles.is_empty() {
        let note = "no meta/clips.csv: ratios are known for sneak-gen datasets only";
        let font = ("sans-serif", LABEL_PX)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Center));
        c.draw_series([Text::new(
            note,
            ((lo + hi) / 2.0, SegmentValue::CenterOf(0)),
            font,
        )])?;
        return Ok(());
    }
    let (boxc, whisker) = (PALETTE[1], BLACK.mix(0.7).stroke_width(2));
    // Boxes a third of their slot high.
    let pad = area.dim_in_pixel().1 / n as u32 / 3;
    for (i, (_, v)) in styles.iter().enumerate() {
        let at = |x: f64| (x, SegmentValue::CenterOf(i));
        c.draw_series([PathElement::new(
            vec![at(v[0]), at(v[v.len() - 1])],
            whisker,
        )])?;
        let mut b = Rectangle::new(
            [
                (quantile(v, 0.25), SegmentValue::Exact(i)),
                (quantile(v, 0.75), SegmentValue::Exact(i + 1)),
            ],
            boxc.mix(0.6).filled(),
        );
        b.set_margin(pad, pad, 0, 0);
        c.draw_series([b])?;
        let m = quantile(v, 0.5);
        let font = ("sans-serif", LABEL_PX)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        let text = format!("  median {m:.1} dB ({} rec.)", v.len());
        c.draw_series([Text::new(text, at(v[v.len() - 1]), font)])?;
    }
    // The median ticks last, over the boxes; the empty series only carry legend entries.
    let ticks = styles.iter().enumerate().map(|(i, (_, v))| {
        let m = quantile(v, 0.5);
        let mut tick = Rectangle::new(
            [(m, SegmentValue::Exact(i)), (m, SegmentValue::Exact(i + 1))],
            BLACK.stroke_width(3),
        );
        tick.set_margin(pad, pad, 0, 0);
        tick
    });
    c.draw_series(ticks)?
        .label("median")
        .legend(stroke(BLACK.stroke_width(3)));
    let none = std::iter::empty::<Circle<(f64, SegmentValue<usize>), i32>>;
    c.draw_series(none())?
        .label("middle half of recordings (25–75 %)")
        .legend(swatch(boxc.mix(0.6)));
    c.draw_series(none())?
        .label("lowest to highest")
        .legend(stroke(whisker));
    legend(&mut c, SeriesLabelPosition::UpperRight)
}
