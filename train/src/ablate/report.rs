//! What an ablation writes: [`AblationReport`] (`ablation.json`) and its Markdown
//! ([`to_markdown`], `ablation.md`).

use super::{Budget, PairCheck, Variant};
use crate::eval::{self, EvalReport};
use crate::features::FeatureKind;
use crate::model::ModelKind;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// One row of the table.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct AblationRow {
    /// The row's variant.
    pub variant: Variant,
    /// Mics of the layout.
    pub mics: usize,
    /// The dataset folder.
    pub dataset: PathBuf,
    /// The run folder.
    pub run: PathBuf,
    /// Training clips.
    pub train_clips: usize,
    /// Test clips.
    pub test_clips: usize,
    /// Trainable parameters.
    pub params: usize,
    /// Optimiser steps.
    pub steps: usize,
    /// Wall seconds of training + evaluation (0 when a finished run was reused).
    pub train_s: f64,
    /// The model on the held-out room(s).
    pub model: EvalReport,
    /// The baselines on the same clips (empty when off). With fewer than 2 mics only the
    /// uniform baseline is kept: the others need a mic pair.
    pub baselines: Vec<EvalReport>,
    /// `meta/clips.csv` compared with the first row's dataset.
    pub pairing: Option<PairCheck>,
}

/// The whole ablation: `ablation.json`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct AblationReport {
    /// The budget every row got.
    pub budget: Budget,
    /// Generator seed.
    pub seed: u64,
    /// Held-out rooms.
    pub test_rooms: Vec<String>,
    /// Model kind.
    pub model: ModelKind,
    /// Feature set.
    pub features: FeatureKind,
    /// The command line that produced it (set by the CLI).
    pub command: Option<String>,
    /// Rows, in order.
    pub rows: Vec<AblationRow>,
}

/// The baselines' column names, in [`crate::baselines::run`]'s order.
pub const BASELINES: [&str; 4] = [
    "Uniform 360°",
    "Constant front (oracle pair)",
    "GCC-PHAT (oracle pair)",
    "SRP-PHAT (all mics)",
];

pub(super) fn baseline_mae(row: &AblationRow, name: &str) -> Option<f64> {
    row.baselines
        .iter()
        .find(|r| r.name == name)
        .and_then(|r| r.overall.mae_deg)
}

/// The summary table (one line per row: per-bucket MAE, near/far and presence accuracy, and the
/// baselines' overall MAE), then each row's per-bucket table with its baselines.
pub fn to_markdown(r: &AblationReport) -> String {
    let f = |v: Option<f64>, k: f64| v.map_or("–".to_string(), |x| format!("{:.1}", x * k));
    let mut s = format!(
        "Budget: {}. Model `{:?}`, features `{:?}`, generator seed {}, held-out room(s) {}.\n\n",
        r.budget.describe(),
        r.model,
        r.features,
        r.seed,
        r.test_rooms.join(", ")
    );
    if let Some(c) = &r.command {
        s += &format!("```sh\n{c}\n```\n\n");
    }
    s += "MAE in degrees (person clips of the held-out room), accuracies in %. Baseline columns: overall MAE of the classical baselines on the same clips (– = needs ≥ 2 mics).\n\n";
    s += "| row | layout | mics | back-sub | empty aug | Quiet Sta. | Quiet Dyn. | Normal Sta. | Normal Dyn. | Loud Sta. | Loud Dyn. | **MAE °** | near/far % | presence % | Uniform | Const. front | GCC-PHAT | SRP-PHAT | train / test clips | paired |\n";
    s += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    let cols = crate::eval::TABLE_BUCKETS;
    for row in &r.rows {
        let m = &row.model;
        s += &format!(
            "| {} | {} | {} | {} | {} |",
            row.variant.name,
            row.variant.layout,
            row.mics,
            if row.variant.background_sub {
                "on"
            } else {
                "off"
            },
            if row.variant.empty_aug { "on" } else { "off" }
        );
        for c in cols {
            s += &format!(" {} |", f(m.buckets.get(c).and_then(|b| b.mae_deg), 1.0));
        }
        s += &format!(
            " **{}** | {} | {} |",
            f(m.overall.mae_deg, 1.0),
            f(m.overall.near_far_acc, 100.0),
            f(m.overall.presence_acc, 100.0)
        );
        for b in BASELINES {
            s += &format!(" {} |", f(baseline_mae(row, b), 1.0));
        }
        let paired = match &row.pairing {
            None => "reference".to_string(),
            Some(p) if p.paired() => format!("yes ({} clips)", p.clips),
            Some(p) => format!("no: {}", p.differing_columns.join(" ")),
        };
        s += &format!(" {} / {} | {} |\n", row.train_clips, row.test_clips, paired);
    }
    s += "\n## Per row\n\n";
    for row in &r.rows {
        let mut reps = vec![row.model.clone()];
        reps.extend(row.baselines.iter().cloned());
        s += &format!(
            "### {}\n\n{}\n",
            row.variant.name,
            eval::table_markdown(&reps)
        );
    }
    s
}
