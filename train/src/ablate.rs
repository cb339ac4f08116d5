//! Mic-layout ablations on paired synthetic datasets (`sneak-train ablate`, issue 6).
//!
//! For every mic layout asked for (a `sneak-scenes` preset name such as `stretch4`, `front2`,
//! `mono`, `tetra4`, or a path to a layout TOML, so an array can be tried before it is built),
//! [`run`] generates a dataset with `sneak-gen` from **one** generator config whose only
//! difference is `scene.layout`. Every draw of the generator derives from the seed per room and
//! recording, not from the layout, so the datasets are *paired*: same rooms, walks, footsteps and
//! noise; [`check_paired`] verifies it from `meta/clips.csv` (per-clip geometry and draws). Each
//! row then trains the same model with the same [`Budget`] ([`crate::training::train`]), is
//! evaluated on the held-out synthetic room(s), and the dataset gets the classical baselines
//! ([`crate::baselines::run`]). Extra rows switch off the learned background subtraction or the
//! empty-room augmentation ([`Factor`]), the paper's other two ablations.
//!
//! Output under `out`: `data/<layout>/` (the datasets, reused by a rerun with the same config),
//! `runs/<row>/` (run folders, reused when their config is unchanged), `ablation.json`
//! ([`AblationReport`]), `ablation.md` ([`to_markdown`]) and `ablation.png` ([`write_chart`]).
//!
//! ```no_run
//! use sneak_train::ablate::{self, AblateConfig, Budget, Factor};
//! let mut cfg = AblateConfig::new("runs/ablate".into(), &["stretch4", "front2", "mono"], Budget::tiny());
//! cfg.factors = vec![Factor::NoBackSub, Factor::NoAug];
//! let report = ablate::run(&cfg).unwrap();
//! println!("{}", ablate::to_markdown(&report));
//! ```

use crate::config::{DataConfig, ExperimentConfig};
use crate::error::{Error, Result};
use crate::eval::{self, EvalReport};
use crate::features::FeatureKind;
use crate::model::ModelKind;
use crate::plot;
use crate::training::{self, TrainOptions};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use sneak_gen::config::GenConfig;
use sneak_gen::generate::{GenerateOptions, generate};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How much data and training each row gets: the same for every row.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Budget {
    /// Rooms generated (the last `test_rooms` of them are held out; default the last one).
    pub rooms: usize,
    /// Minutes of person recordings per room (empties come on top, `empty_fraction`).
    pub minutes: f64,
    /// Training epochs.
    pub epochs: usize,
    /// Optimiser steps per epoch at most (None = the whole training split).
    pub steps: Option<usize>,
    /// Training batch size.
    pub batch: usize,
    /// Adam learning rate.
    pub lr: f64,
}

impl Budget {
    /// A few minutes on 2 CPU cores: 3 rooms × 0.4 min, 3 epochs, batch 8.
    pub fn tiny() -> Budget {
        Budget {
            rooms: 3,
            minutes: 0.4,
            epochs: 3,
            steps: None,
            batch: 8,
            lr: 1e-3,
        }
    }
    /// Tens of minutes on 2 cores: 4 rooms × 1 min, 8 epochs.
    pub fn small() -> Budget {
        Budget {
            rooms: 4,
            minutes: 1.0,
            epochs: 8,
            steps: None,
            batch: 8,
            lr: 1e-3,
        }
    }
    /// Hours on a CPU, minutes on a GPU: 8 rooms × 4 min, 20 epochs, batch 16.
    pub fn medium() -> Budget {
        Budget {
            rooms: 8,
            minutes: 4.0,
            epochs: 20,
            steps: None,
            batch: 16,
            lr: 1e-3,
        }
    }

    /// Parses `PRESET[,key=value…]` or `key=value[,…]` (over `tiny`). Presets: `tiny`, `small`,
    /// `medium`; keys: `rooms`, `minutes`, `epochs`, `steps` (per epoch; `all` = no limit),
    /// `batch`, `lr`. Example: `small,epochs=4,steps=20`.
    pub fn parse(s: &str) -> Result<Budget> {
        let mut b = Budget::tiny();
        for (i, part) in s
            .split(',')
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .enumerate()
        {
            let Some((k, v)) = part.split_once('=') else {
                b = match part {
                    "tiny" if i == 0 => Budget::tiny(),
                    "small" if i == 0 => Budget::small(),
                    "medium" if i == 0 => Budget::medium(),
                    _ => {
                        return Err(Error::invalid(
                            "--budget",
                            part,
                            "use a preset (tiny, small, medium) first, then key=value (rooms, minutes, epochs, steps, batch, lr)",
                        ));
                    }
                };
                continue;
            };
            let (k, v) = (k.trim(), v.trim());
            let bad = |why: &str| Error::invalid(&format!("--budget {k}"), v, why);
            match k {
                "rooms" => b.rooms = v.parse().map_err(|_| bad("must be an integer >= 2"))?,
                "minutes" => {
                    b.minutes = v.parse().map_err(|_| bad("must be a number of minutes"))?
                }
                "epochs" => b.epochs = v.parse().map_err(|_| bad("must be an integer >= 1"))?,
                "steps" => {
                    b.steps = if v == "all" {
                        None
                    } else {
                        Some(v.parse().map_err(|_| bad("must be an integer or `all`"))?)
                    }
                }
                "batch" => b.batch = v.parse().map_err(|_| bad("must be an integer >= 1"))?,
                "lr" => b.lr = v.parse().map_err(|_| bad("must be a number"))?,
                _ => {
                    return Err(Error::invalid(
                        "--budget",
                        k,
                        "unknown key: use rooms, minutes, epochs, steps, batch, lr",
                    ));
                }
            }
        }
        b.validate()?;
        Ok(b)
    }

    /// Checks the ranges.
    pub fn validate(&self) -> Result<()> {
        if self.rooms < 2 {
            return Err(Error::invalid(
                "budget.rooms",
                self.rooms,
                "needs at least 2 rooms (train + held out)",
            ));
        }
        if !(self.minutes.is_finite() && self.minutes > 0.0) {
            return Err(Error::invalid(
                "budget.minutes",
                self.minutes,
                "must be positive",
            ));
        }
        if self.epochs == 0 || self.batch == 0 || self.steps == Some(0) {
            return Err(Error::invalid(
                "budget",
                format!(
                    "epochs {} batch {} steps {:?}",
                    self.epochs, self.batch, self.steps
                ),
                "must be >= 1",
            ));
        }
        Ok(())
    }

    /// One line for tables: `3 rooms × 0.4 min, 3 epochs × all steps, batch 8, lr 0.001`.
    pub fn describe(&self) -> String {
        format!(
            "{} rooms × {} min of person recordings, {} epochs × {} steps, batch {}, lr {}",
            self.rooms,
            self.minutes,
            self.epochs,
            self.steps.map_or("all".to_string(), |s| format!("≤ {s}")),
            self.batch,
            self.lr
        )
    }
}

/// An extra row on the first layout that switches one of the paper's components off.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Factor {
    /// Without the learned background subtraction (`model.background_sub = false`).
    NoBackSub,
    /// Without empty-room augmentation (`data.empty_aug = false`).
    NoAug,
}

impl Factor {
    /// Parses `backsub` / `no-backsub` or `aug` / `no-aug`.
    pub fn parse(s: &str) -> Option<Factor> {
        match s.trim() {
            "backsub" | "no-backsub" | "background-sub" => Some(Factor::NoBackSub),
            "aug" | "no-aug" | "empty-aug" => Some(Factor::NoAug),
            _ => None,
        }
    }
    /// The row-name suffix.
    pub fn suffix(self) -> &'static str {
        match self {
            Factor::NoBackSub => "no-backsub",
            Factor::NoAug => "no-aug",
        }
    }
}

/// One row: a layout and the two switches.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Variant {
    /// Row name (also the run folder's name).
    pub name: String,
    /// Layout preset name or layout file path.
    pub layout: String,
    /// Learned background subtraction.
    pub background_sub: bool,
    /// Empty-room augmentation.
    pub empty_aug: bool,
}

/// A short file-system-safe name of a layout: the preset name, or a layout file's stem.
pub fn layout_label(layout: &str) -> String {
    let p = Path::new(layout);
    let base = if p.is_file() || layout.ends_with(".toml") {
        p.file_stem()
            .map_or(layout.to_string(), |s| s.to_string_lossy().to_string())
    } else {
        layout.to_string()
    };
    base.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

/// The rows of a run: one per layout (both switches on), then one per factor on the first layout.
pub fn variants(layouts: &[String], factors: &[Factor]) -> Vec<Variant> {
    let mut v: Vec<Variant> = layouts
        .iter()
        .map(|l| Variant {
            name: layout_label(l),
            layout: l.clone(),
            background_sub: true,
            empty_aug: true,
        })
        .collect();
    if let Some(first) = layouts.first() {
        for f in factors {
            v.push(Variant {
                name: format!("{}-{}", layout_label(first), f.suffix()),
                layout: first.clone(),
                background_sub: *f != Factor::NoBackSub,
                empty_aug: *f != Factor::NoAug,
            });
        }
    }
    v
}

/// Everything [`run`] needs.
#[derive(Clone, Debug)]
pub struct AblateConfig {
    /// Output folder.
    pub out: PathBuf,
    /// Layouts (preset names or layout TOML paths), one row each.
    pub layouts: Vec<String>,
    /// Extra rows on the first layout.
    pub factors: Vec<Factor>,
    /// Data and training budget (overrides `generator.rooms`, `generator.minutes` and the schedule of `train`).
    pub budget: Budget,
    /// The generator config shared by every dataset (its `scene.layout` is replaced per row).
    pub generator: GenConfig,
    /// The trainer config shared by every row (data dir, test rooms, out and schedule are set per row).
    pub train: ExperimentConfig,
    /// Held-out rooms; empty = the last generated room.
    pub test_rooms: Vec<String>,
    /// Run the classical baselines on each dataset.
    pub baselines: bool,
    /// No per-epoch lines.
    pub quiet: bool,
}

impl AblateConfig {
    /// A config with ablate's defaults: the generator's defaults with a small dataset shape
    /// (1 participant per room, 10-s takes, 25 % empties, 23-s background recordings) and the
    /// `small` model on `logmag-ipd` features, lr from the budget, gradient clipping 1, every
    /// person clip (subsample 1), evaluation only at the end.
    pub fn new(out: PathBuf, layouts: &[&str], budget: Budget) -> AblateConfig {
        let mut g = GenConfig::default();
        g.max_take_s = 10.0;
        g.empty_fraction = 0.25;
        g.emptycond_s = 23.0;
        g.participants_per_room = 1;
        let mut train = ExperimentConfig::default();
        train.model.kind = ModelKind::Small;
        train.features.kind = FeatureKind::LogmagIpd;
        train.optim.grad_clip = Some(1.0);
        train.data.subsample = 1;
        AblateConfig {
            out,
            layouts: layouts.iter().map(|s| s.to_string()).collect(),
            factors: Vec::new(),
            budget,
            generator: g,
            train,
            test_rooms: Vec::new(),
            baselines: true,
            quiet: true,
        }
    }

    /// The generator config of one layout: `generator` with the budget's rooms/minutes and this layout.
    pub fn gen_config(&self, layout: &str) -> GenConfig {
        let mut g = self.generator.clone();
        g.rooms = self.budget.rooms;
        g.minutes = self.budget.minutes;
        g.scene.layout = layout.to_string();
        g
    }

    /// The held-out rooms: `test_rooms`, else the last generated room.
    pub fn held_out(&self) -> Vec<String> {
        if self.test_rooms.is_empty() {
            vec![self.generator.room_name(self.budget.rooms - 1)]
        } else {
            self.test_rooms.clone()
        }
    }

    /// The trainer config of one row.
    pub fn train_config(&self, v: &Variant, data_dir: &Path) -> ExperimentConfig {
        let mut c = self.train.clone();
        c.data.data_dir = data_dir.to_path_buf();
        c.data.empty_dir = None;
        c.data.layout = None;
        c.data.test_rooms = self.held_out();
        c.data.empty_aug = v.empty_aug;
        c.model.background_sub = v.background_sub;
        c.optim.epochs = self.budget.epochs;
        c.optim.batch_size = self.budget.batch;
        c.optim.max_steps_per_epoch = self.budget.steps;
        c.optim.lr = self.budget.lr;
        c.optim.eval_every_epoch = false;
        c.out = self.out.join("runs").join(&v.name);
        c.progress = false;
        c
    }
}

/// The result of comparing two datasets' `meta/clips.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PairCheck {
    /// Clips compared.
    pub clips: usize,
    /// Columns that differ somewhere (empty = paired).
    pub differing_columns: Vec<String>,
}

impl PairCheck {
    /// Same clips with the same geometry and draws.
    pub fn paired(&self) -> bool {
        self.differing_columns.is_empty()
    }
}

/// Compares `a/meta/clips.csv` with `b/meta/clips.csv` column by column: clip paths, the person's
/// and robot's positions, azimuth, range, footstep count, person-to-noise and self-noise draws,
/// scene and participant. Errors when the files cannot be read or have different rows.
pub fn check_paired(a: &Path, b: &Path) -> Result<PairCheck> {
    let read = |d: &Path| -> Result<(Vec<String>, Vec<Vec<String>>)> {
        let p = d.join("meta").join("clips.csv");
        let mut r = csv::Reader::from_path(&p).map_err(|source| Error::Csv {
            path: p.clone(),
            source,
        })?;
        let h = r
            .headers()
            .map_err(|source| Error::Csv {
                path: p.clone(),
                source,
            })?
            .iter()
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            rows.push(
                rec.map_err(|source| Error::Csv {
                    path: p.clone(),
                    source,
                })?
                .iter()
                .map(String::from)
                .collect(),
            );
        }
        Ok((h, rows))
    };
    let (ha, ra) = read(a)?;
    let (hb, rb) = read(b)?;
    if ha != hb || ra.len() != rb.len() {
        return Err(Error::Empty(format!(
            "{} and {} are not paired: {} vs {} clips (or different columns)",
            a.display(),
            b.display(),
            ra.len(),
            rb.len()
        )));
    }
    let mut diff = Vec::new();
    for (j, col) in ha.iter().enumerate() {
        if ra.iter().zip(&rb).any(|(x, y)| x.get(j) != y.get(j)) {
            diff.push(col.clone());
        }
    }
    Ok(PairCheck {
        clips: ra.len(),
        differing_columns: diff,
    })
}

/// Generates (or reuses) the dataset of `cfg` in `dir`. A folder holding a finished dataset of
/// the same config is reused; one of another config is replaced (it lives under ablate's `out`).
/// Returns whether anything was rendered (false = reused).
pub fn generate_dataset(cfg: &GenConfig, dir: &Path, progress: bool) -> Result<bool> {
    let text = toml::to_string_pretty(cfg)
        .map_err(|e| Error::invalid("generator config", "", &e.to_string()))?;
    let stored = std::fs::read_to_string(dir.join("meta").join("config.toml")).ok();
    if stored.as_deref() == Some(text.as_str()) && dir.join("manifest.json").is_file() {
        return Ok(false);
    }
    if dir.exists() && stored.as_deref() != Some(text.as_str()) {
        std::fs::remove_dir_all(dir).map_err(Error::io(dir))?;
    }
    let opts = GenerateOptions {
        out: dir.to_path_buf(),
        shard: 0,
        num_shards: 1,
        resume: true,
        progress,
    };
    generate(cfg, &opts)
        .map_err(|e| Error::invalid("sneak-gen generate", dir.display(), &e.to_string()))?;
    Ok(true)
}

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

fn baselines_for(cfg: &ExperimentConfig, mics: usize) -> Result<Vec<EvalReport>> {
    let d = DataConfig {
        data_dir: cfg.data.data_dir.clone(),
        test_rooms: cfg.data.test_rooms.clone(),
        subsample: cfg.data.subsample,
        ..Default::default()
    };
    let mut rs = crate::baselines::run(&d, cfg.optim.seed)?;
    if mics < 2 {
        rs.retain(|r| r.name.starts_with("Uniform"));
    }
    Ok(rs)
}

fn run_is_current(c: &ExperimentConfig) -> bool {
    let Ok(old) = ExperimentConfig::load(&c.out.join("config.json")) else {
        return false;
    };
    old == *c && c.out.join("summary.json").is_file() && c.out.join("model.bpk").is_file()
}

/// Runs the ablation (see the module doc) and writes `ablation.{json,md,png}` under `cfg.out`.
pub fn run(cfg: &AblateConfig) -> Result<AblationReport> {
    cfg.budget.validate()?;
    if cfg.layouts.is_empty() {
        return Err(Error::invalid("--layouts", "", "give at least one layout"));
    }
    let vs = variants(&cfg.layouts, &cfg.factors);
    let mut names: Vec<&str> = vs.iter().map(|v| v.name.as_str()).collect();
    names.sort();
    if names.windows(2).any(|w| w[0] == w[1]) {
        return Err(Error::invalid(
            "--layouts",
            cfg.layouts.join(","),
            "two rows get the same name; give each layout once",
        ));
    }
    std::fs::create_dir_all(&cfg.out).map_err(Error::io(&cfg.out))?;
    let mut datasets: BTreeMap<
        String,
        (PathBuf, usize, Option<PairCheck>, Option<Vec<EvalReport>>),
    > = BTreeMap::new();
    let mut first_dir: Option<PathBuf> = None;
    let mut rows = Vec::new();
    for v in &vs {
        let label = layout_label(&v.layout);
        if !datasets.contains_key(&label) {
            let dir = cfg.out.join("data").join(&label);
            let t = Instant::now();
            let generated = generate_dataset(&cfg.gen_config(&v.layout), &dir, !cfg.quiet)?;
            if !cfg.quiet {
                match generated {
                    true => eprintln!(
                        "ablate: generated {} ({}) in {:.1} s",
                        dir.display(),
                        v.layout,
                        t.elapsed().as_secs_f64()
                    ),
                    false => eprintln!("ablate: reusing {} ({})", dir.display(), v.layout),
                }
            }
            let rows_csv = crate::data::read_csv(&dir, cfg.train.data.depth_threshold)?;
            let mics = crate::data::dataset_mics(&dir, &rows_csv[..rows_csv.len().min(1)])?;
            let pairing = match &first_dir {
                Some(f) => Some(check_paired(f, &dir)?),
                None => {
                    first_dir = Some(dir.clone());
                    None
                }
            };
            datasets.insert(label.clone(), (dir, mics, pairing, None));
        }
        let (dir, mics, pairing, _) = datasets[&label].clone();
        let c = cfg.train_config(v, &dir);
        let t = Instant::now();
        let current = run_is_current(&c);
        if !current && c.out.exists() {
            std::fs::remove_dir_all(&c.out).map_err(Error::io(&c.out))?;
        }
        if !cfg.quiet {
            eprintln!(
                "ablate: {} {} (back-sub {}, empty aug {})",
                if current { "reusing" } else { "training" },
                v.name,
                v.background_sub,
                v.empty_aug
            );
        }
        let s = training::train(
            &c,
            &TrainOptions {
                resume: current,
                quiet: cfg.quiet,
                ..Default::default()
            },
        )?;
        let train_s = if current {
            0.0
        } else {
            t.elapsed().as_secs_f64()
        };
        let mut model = s
            .test
            .clone()
            .ok_or_else(|| Error::Empty(format!("row {}: the held-out split is empty", v.name)))?;
        model.name = v.name.clone();
        let baselines = if cfg.baselines {
            let entry = datasets.get_mut(&label).expect("inserted above");
            if entry.3.is_none() {
                entry.3 = Some(baselines_for(&c, mics)?);
            }
            entry.3.clone().unwrap_or_default()
        } else {
            Vec::new()
        };
        rows.push(AblationRow {
            variant: v.clone(),
            mics,
            dataset: dir,
            run: c.out.clone(),
            train_clips: s.train_clips,
            test_clips: s.test_clips,
            params: s.params,
            steps: s.steps,
            train_s,
            model,
            baselines,
            pairing,
        });
    }
    let report = AblationReport {
        budget: cfg.budget.clone(),
        seed: cfg.generator.seed,
        test_rooms: cfg.held_out(),
        model: cfg.train.model.kind,
        features: cfg.train.features.kind,
        command: None,
        rows,
    };
    write_outputs(&cfg.out, &report)?;
    Ok(report)
}

/// Writes `ablation.json`, `ablation.md` and `ablation.png` into `out`.
pub fn write_outputs(out: &Path, report: &AblationReport) -> Result<()> {
    let j = out.join("ablation.json");
    let s = serde_json::to_string_pretty(report).map_err(|e| Error::Numeric(e.to_string()))?;
    std::fs::write(&j, s).map_err(Error::io(&j))?;
    let m = out.join("ablation.md");
    std::fs::write(&m, to_markdown(report)).map_err(Error::io(&m))?;
    write_chart(&out.join("ablation.png"), report)
}

/// The baselines' column names, in [`crate::baselines::run`]'s order.
pub const BASELINES: [&str; 4] = [
    "Uniform 360°",
    "Constant front (oracle pair)",
    "GCC-PHAT (oracle pair)",
    "SRP-PHAT (all mics)",
];

fn baseline_mae(row: &AblationRow, name: &str) -> Option<f64> {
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
    let cols = [
        "sneaky_static",
        "sneaky_dynamic",
        "normal_static",
        "normal_dynamic",
        "loud_static",
        "loud_dynamic",
    ];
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

    #[test]
    fn budget_parses_presets_and_keys() {
        assert_eq!(Budget::parse("tiny").unwrap(), Budget::tiny());
        let b = Budget::parse("small,epochs=2,steps=5").unwrap();
        assert_eq!((b.rooms, b.epochs, b.steps), (4, 2, Some(5)));
        let b = Budget::parse("minutes=0.2,rooms=2").unwrap();
        assert_eq!((b.rooms, b.minutes, b.epochs), (2, 0.2, 3));
        assert!(Budget::parse("rooms=1").is_err());
        assert!(Budget::parse("epocs=1").is_err());
        assert!(Budget::parse("epochs=2,small").is_err());
    }

    #[test]
    fn variants_add_factor_rows_on_the_first_layout() {
        let v = variants(
            &["stretch4".into(), "front2".into()],
            &[Factor::NoBackSub, Factor::NoAug],
        );
        let names: Vec<&str> = v.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "stretch4",
                "front2",
                "stretch4-no-backsub",
                "stretch4-no-aug"
            ]
        );
        assert!(!v[2].background_sub && v[2].empty_aug);
        assert!(v[3].background_sub && !v[3].empty_aug);
        assert_eq!(layout_label("my arrays/ring 6.toml"), "ring-6");
    }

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
