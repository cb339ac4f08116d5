//! `ablation.png`: overall MAE per row beside the classical baselines ([`write_chart`]).

use super::report::{AblationReport, AblationRow, baseline_mae};
use crate::error::Result;
use crate::plot;
use plotters::prelude::*;
use std::path::Path;

/// A grouped bar chart of overall MAE per row: the model, GCC-PHAT, SRP-PHAT and constant
/// front in [`plot::PALETTE`]'s first colours; a dashed line at 90° (uniform guessing). Drawn
/// like every trainer PNG ([`plot`]: embedded font, legend, atomic write).
pub fn write_chart(path: &Path, r: &AblationReport) -> Result<()> {
    let n = r.rows.len().max(1);
    let w = (180 * n as u32 + 160).max(640);
    Ok(sneak_plot::write_png(path, (w, 480), |root| {
        draw_chart(root, r)
    })?)
}

fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    r: &AblationReport,
) -> plot::DrawResult
where
    DB::ErrorType: 'static,
{
    let n = r.rows.len().max(1);
    let series: [(&str, RGBColor); 4] = [
        ("model", plot::PALETTE[0]),
        ("GCC-PHAT (oracle pair)", plot::PALETTE[1]),
        ("SRP-PHAT (all mics)", plot::PALETTE[2]),
        ("Constant front (oracle pair)", RGBColor(150, 150, 150)),
    ];
    let value = |row: &AblationRow, k: usize| -> Option<f64> {
        match k {
            0 => row.model.overall.mae_deg,
            _ => baseline_mae(row, series[k].0),
        }
    };
    let ymax = r
        .rows
        .iter()
        .flat_map(|row| (0..4).filter_map(move |k| value(row, k)))
        .fold(100.0f64, f64::max)
        * 1.45; // head room for the legend
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(
            format!(
                "Overall MAE on the held-out room ({})",
                r.test_rooms.join(", ")
            ),
            ("sans-serif", plot::TITLE_PX),
        )
        .margin(16)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..n as f64, 0.0..ymax)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .x_desc("row (layout, mics)")
        .y_desc("angular MAE on held-out person clips (°)")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .label_style(("sans-serif", plot::LABEL_PX))
        .draw()?;
    for (k, (name, colour)) in series.iter().enumerate() {
        let bars = r.rows.iter().enumerate().filter_map(|(i, row)| {
            let v = value(row, k)?;
            let x0 = i as f64 + 0.1 + 0.2 * k as f64;
            Some(Rectangle::new([(x0, 0.0), (x0 + 0.18, v)], colour.filled()))
        });
        chart
            .draw_series(bars)?
            .label(*name)
            .legend(sneak_plot::swatch(*colour));
    }
    chart
        .draw_series(DashedLineSeries::new(
            vec![(0.0, plot::CHANCE_DEG), (n as f64, plot::CHANCE_DEG)],
            8,
            5,
            sneak_plot::REFERENCE.stroke_width(2),
        ))?
        .label("chance (uniform guess), 90°")
        .legend(sneak_plot::stroke(sneak_plot::REFERENCE.stroke_width(2)));
    plot::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    let label = ("sans-serif", plot::LABEL_PX)
        .into_font()
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Top,
        ));
    for (i, row) in r.rows.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        let mics = format!("{} mic{}", row.mics, if row.mics == 1 { "" } else { "s" });
        let text = format!("{} ({mics})", row.variant.name);
        root.draw(&Text::new(text, (px, py + 8), label.clone()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    use super::super::{Budget, Variant};
    use crate::features::FeatureKind;
    use crate::model::ModelKind;
    use std::path::PathBuf;

    fn report(maes: &[f64]) -> AblationReport {
        let row = |i: usize, mae: f64| {
            let mut base = crate::plot::testing::report("SRP-PHAT (all mics)", mae + 10.0);
            base.overall.mae_deg = Some(mae + 10.0);
            AblationRow {
                variant: Variant {
                    name: format!("layout-{i}"),
                    layout: "stretch4".into(),
                    background_sub: true,
                    empty_aug: true,
                },
                mics: 4,
                dataset: PathBuf::new(),
                run: PathBuf::new(),
                train_clips: 100,
                test_clips: 80,
                params: 1,
                steps: 1,
                train_s: 0.0,
                model: crate::plot::testing::report("model", mae),
                baselines: vec![base],
                pairing: None,
            }
        };
        AblationReport {
            budget: Budget::tiny(),
            seed: 1,
            test_rooms: vec!["room-c".into()],
            model: ModelKind::Small,
            features: FeatureKind::LogmagIpd,
            command: None,
            rows: maes.iter().enumerate().map(|(i, m)| row(i, *m)).collect(),
        }
    }

    #[test]
    fn the_chart_is_atomic_deterministic_and_titled() {
        use crate::plot::testing::{dark, render, written_twice};
        let bytes = written_twice(|p| write_chart(p, &report(&[40.0, 60.0])));
        // Look at it: SNEAK_PLOT_DUMP=/tmp/ablation.png cargo test --release -p sneak-train chart
        if let Some(p) = std::env::var_os("SNEAK_PLOT_DUMP") {
            std::fs::write(p, &bytes).unwrap();
        }
        let (w, h) = (640, 480);
        let buf = render((w, h), |r| draw_chart(r, &report(&[40.0, 60.0])));
        assert!(dark(&buf, w, (w / 4, 3 * w / 4), (10, 40)) > 200, "title");
        assert!(
            dark(&buf, w, (60, w - 20), (h - 40, h - 16)) > 100,
            "row names"
        );
    }
}
