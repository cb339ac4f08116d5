//! `sneak-train compare`: several runs and the classical baselines on one held-out split, as
//! one PNG ([`crate::plot::draw_compare`]) and a Markdown table beside it.
//!
//! A run contributes `RUN/eval.json` (its held-out report, written at the end of training) and
//! `RUN/metrics.csv` (held-out MAE per epoch). The baselines (constant front and GCC-PHAT with
//! the oracle pair, SRP-PHAT; see [`crate::baselines`]) are scored on a dataset with the first
//! run's data settings (subsampling, depth threshold), so they see the same clips as the runs
//! when it is the runs' dataset; the table says when the clip counts differ.

use crate::config::{DataConfig, ExperimentConfig};
use crate::error::{Error, Result};
use crate::eval::EvalReport;
use crate::plot::{self, CompareSeries, SeriesKind};
use std::path::{Path, PathBuf};

mod table;
#[cfg(test)]
mod tests;

/// What to compare.
#[derive(Clone, Debug, Default)]
pub struct CompareOptions {
    /// Run folders (each with `eval.json`; `metrics.csv` for the curve).
    pub runs: Vec<PathBuf>,
    /// Dataset on which to score the baselines (none: runs only).
    pub baselines: Option<PathBuf>,
    /// The baselines' held-out rooms (default: the rooms all runs were evaluated on).
    pub test_rooms: Vec<String>,
    /// Mic layout for the baselines (default: the dataset's `meta/layout.json`).
    pub layout: Option<PathBuf>,
}

/// The compared series and what the reader must know about them.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// Runs first, in the order given, then the baselines.
    pub series: Vec<CompareSeries>,
    /// Caveats: differing held-out rooms or clip counts.
    pub notes: Vec<String>,
}

fn missing(path: PathBuf, hint: &str) -> Error {
    Error::MissingFile {
        path,
        hint: hint.into(),
    }
}

/// Reads one run folder as a series named `name`.
pub fn load_run(dir: &Path, name: &str) -> Result<CompareSeries> {
    let eval = dir.join("eval.json");
    if !eval.is_file() {
        return Err(missing(
            eval,
            "the run has no held-out report (train it with --test-room, or write one with \
             `sneak-train eval --run RUN --data DIR --test-room R --json RUN/eval.json`)",
        ));
    }
    let text = std::fs::read_to_string(&eval).map_err(Error::io(&eval))?;
    let report: EvalReport = serde_json::from_str(&text).map_err(|e| Error::Config {
        path: eval.clone(),
        msg: format!("not an eval report: {e}"),
    })?;
    let metrics = dir.join("metrics.csv");
    let curve = if metrics.is_file() {
        plot::mae_curve(&plot::read_csv(&metrics)?)
    } else {
        Vec::new()
    };
    Ok(CompareSeries {
        name: name.into(),
        kind: SeriesKind::Run,
        report,
        curve,
    })
}

/// Legend names: each run's folder name, or the path as given where two folders share a name.
pub fn run_names(runs: &[PathBuf]) -> Vec<String> {
    let base = |p: &PathBuf| {
        p.file_name()
            .map_or(p.display().to_string(), |s| s.to_string_lossy().into())
    };
    runs.iter()
        .map(|p| {
            let clash = runs.iter().filter(|q| base(q) == base(p)).count() > 1;
            if clash {
                p.display().to_string()
            } else {
                base(p)
            }
        })
        .collect()
}

/// Loads the runs and scores the baselines.
pub fn compare(o: &CompareOptions) -> Result<Comparison> {
    let first = o
        .runs
        .first()
        .ok_or_else(|| Error::invalid("RUN", "", "give at least one run folder"))?;
    let names = run_names(&o.runs);
    let mut series = o
        .runs
        .iter()
        .zip(&names)
        .map(|(dir, name)| load_run(dir, name))
        .collect::<Result<Vec<_>>>()?;
    let mut notes = Vec::new();
    let rooms_of = |s: &CompareSeries| s.report.test_rooms.join(", ");
    let same_rooms = series
        .iter()
        .all(|s| s.report.test_rooms == series[0].report.test_rooms);
    if !same_rooms {
        let each: Vec<String> = series
            .iter()
            .map(|s| format!("{}: {}", s.name, rooms_of(s)))
            .collect();
        notes.push(format!(
            "The runs were held out on different rooms ({}).",
            each.join("; ")
        ));
    }
    if let Some(data) = &o.baselines {
        let test_rooms = if !o.test_rooms.is_empty() {
            o.test_rooms.clone()
        } else if same_rooms {
            series[0].report.test_rooms.clone()
        } else {
            return Err(Error::invalid(
                "test-room",
                "",
                "the runs were evaluated on different rooms: name the baselines' rooms with --test-room",
            ));
        };
        let run_cfg = first.join("config.json");
        if !run_cfg.is_file() {
            return Err(missing(
                run_cfg,
                "the baselines take the first run's data settings from it",
            ));
        }
        let cfg = DataConfig {
            data_dir: data.clone(),
            empty_dir: None,
            test_rooms,
            layout: o.layout.clone(),
            ..ExperimentConfig::load(&run_cfg)?.data
        };
        // `run` returns Table I's order; the uniform guess is the chance line, not a series.
        for report in crate::baselines::run(&cfg, 0)?.into_iter().skip(1) {
            series.push(CompareSeries {
                name: report.name.clone(),
                kind: SeriesKind::Baseline,
                report,
                curve: Vec::new(),
            });
        }
    }
    let clips: Vec<usize> = series.iter().map(|s| s.report.overall.n).collect();
    if clips.iter().any(|&n| n != clips[0]) {
        let each: Vec<String> = series
            .iter()
            .map(|s| format!("{}: {}", s.name, s.report.overall.n))
            .collect();
        notes.push(format!(
            "Not the same held-out clips: the clip counts differ ({}).",
            each.join("; ")
        ));
    }
    Ok(Comparison { series, notes })
}
