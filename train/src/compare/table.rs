//! The [`Comparison`]'s outputs: its title, the Markdown table and the written files.

use super::Comparison;
use crate::error::{Error, Result};
use crate::plot::{self, COMPARE_SIZE, SeriesKind};
use std::path::{Path, PathBuf};

impl Comparison {
    /// The figure's title: what was held out and how many clips.
    pub fn title(&self) -> String {
        let s = &self.series[0].report;
        let runs = self
            .series
            .iter()
            .filter(|s| s.kind == SeriesKind::Run)
            .count();
        let base = self.series.len() - runs;
        let what = match base {
            0 => format!("{runs} run{}", plural(runs)),
            _ => format!(
                "{runs} run{} and {base} baseline{}",
                plural(runs),
                plural(base)
            ),
        };
        if self.notes.is_empty() {
            format!(
                "{what} on held-out {}: {} clips, {} with a person",
                s.test_rooms.join(", "),
                s.overall.n,
                s.overall.n_person
            )
        } else {
            format!("{what} (held-out rooms or clips differ: see the table)")
        }
    }

    /// The Markdown table: MAE per bucket as in the figure, clips, best epoch; then the notes.
    pub fn to_markdown(&self) -> String {
        let buckets = plot::chart_buckets(&self.series);
        let mut s = format!(
            "### {}\n\nHeld-out angular MAE (°) per bucket; a uniform guess scores 90°.\n\n",
            self.title()
        );
        s += "| series | kind | test rooms |";
        for b in &buckets {
            s += &format!(" {} |", b.replace('_', " "));
        }
        s += " clips (with a person) | best epoch (MAE °) |\n|---|---|---|";
        s += &"---|".repeat(buckets.len() + 2);
        s += "\n";
        for x in &self.series {
            let kind = if x.kind == SeriesKind::Run {
                "run"
            } else {
                "baseline"
            };
            s += &format!(
                "| {} | {kind} | {} |",
                x.name,
                x.report.test_rooms.join(", ")
            );
            for b in &buckets {
                s += &format!(" {} |", x.mae(b).map_or("–".into(), |v| format!("{v:.1}")));
            }
            let best =
                plot::best(&x.curve).map_or("–".into(), |(e, v)| format!("{e:.0} ({v:.1})"));
            let o = &x.report.overall;
            s += &format!(" {} ({}) | {best} |\n", o.n, o.n_person);
        }
        for n in &self.notes {
            s += &format!("\n**Note.** {n}\n");
        }
        s
    }

    /// Writes the PNG at `png` (which must end in `.png`) and the table beside it (`.md`);
    /// both appear only complete. Returns the table's path.
    pub fn write(&self, png: &Path) -> Result<PathBuf> {
        if png.extension().is_none_or(|e| e != "png") {
            return Err(Error::invalid(
                "out",
                png.display(),
                "must end in .png (the table goes beside it as .md)",
            ));
        }
        let title = self.title();
        sneak_plot::write_png(png, COMPARE_SIZE, |root| {
            plot::draw_compare(root, &title, &self.series)
        })?;
        let md = png.with_extension("md");
        let tmp = png.with_extension("md.partial");
        std::fs::write(&tmp, self.to_markdown()).map_err(Error::io(&tmp))?;
        std::fs::rename(&tmp, &md).map_err(Error::io(&md))?;
        Ok(md)
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
