//! Draws held-out MAE against the number of training rooms (docs/transfer.md's room-count
//! study) from a CSV of `rooms,series,mae_deg` rows: one line per series on a log₂ room axis,
//! chance (90°) as a grey line.
//!
//! ```sh
//! cargo run --release -p sneak-train --example room_curve -- curve.csv docs/img/transfer-rooms.png
//! ```

use plotters::prelude::*;
use std::collections::BTreeMap;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [csv_path, out] = args.as_slice() else {
        anyhow::bail!("usage: room_curve CURVE.csv OUT.png (columns rooms,series,mae_deg)");
    };
    let mut series: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    let mut order: Vec<String> = Vec::new();
    let mut rdr = csv::Reader::from_path(csv_path)?;
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec?;
        let field = |k: usize, name: &str| -> anyhow::Result<String> {
            rec.get(k)
                .map(|s| s.trim().to_string())
                .ok_or_else(|| anyhow::anyhow!("{csv_path}: row {}: no {name} column", i + 1))
        };
        let rooms: f64 = field(0, "rooms")?.parse()?;
        let name = field(1, "series")?;
        let mae: f64 = field(2, "mae_deg")?.parse()?;
        if !order.contains(&name) {
            order.push(name.clone());
        }
        series.entry(name).or_default().push((rooms.log2(), mae));
    }
    let x_max = series
        .values()
        .flatten()
        .map(|p| p.0)
        .fold(2.0f64, f64::max);
    sneak_plot::write_png(std::path::Path::new(out), (760, 460), |root| {
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(root)
            .caption(
                "Held-out MAE against training rooms (fixed sample budget)",
                ("sans-serif", sneak_plot::TITLE_PX),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(1.5f64..x_max + 0.5, 0f64..100f64)?;
        chart
            .configure_mesh()
            .x_desc("training rooms")
            .y_desc("MAE (deg)")
            .x_label_formatter(&|x| format!("{}", 2f64.powf(*x).round()))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style(("sans-serif", sneak_plot::LABEL_PX))
            .draw()?;
        chart.draw_series(LineSeries::new(
            [(1.5, 90.0), (x_max + 0.5, 90.0)],
            ShapeStyle::from(&BLACK.mix(0.5)).stroke_width(1),
        ))?;
        for (k, name) in order.iter().enumerate() {
            let mut pts = series[name].clone();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let c = sneak_plot::PALETTE[k % sneak_plot::PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    pts.clone(),
                    ShapeStyle::from(&c).stroke_width(2),
                ))?
                .label(name.as_str())
                .legend(sneak_plot::stroke(ShapeStyle::from(&c).stroke_width(2)));
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::Coordinate(440, 60))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", sneak_plot::LABEL_PX))
            .draw()?;
        Ok(())
    })?;
    println!("wrote {out}");
    Ok(())
}
