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

mod budget;
mod chart;
mod config;
mod dataset;
mod pairing;
mod report;
mod variants;

pub use budget::Budget;
pub use chart::write_chart;
pub use config::AblateConfig;
pub use dataset::generate_dataset;
pub use pairing::{PairCheck, check_paired};
pub use report::{AblationReport, AblationRow, BASELINES, to_markdown};
pub use variants::{Factor, Variant, layout_label, variants};

use crate::config::{DataConfig, ExperimentConfig};
use crate::error::{Error, Result};
use crate::eval::EvalReport;
use crate::training::{self, TrainOptions};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One layout's dataset, shared by every row on that layout.
#[derive(Clone)]
struct Dataset {
    /// Its folder.
    dir: PathBuf,
    /// Mics of the layout.
    mics: usize,
    /// `meta/clips.csv` compared with the first dataset's (None for the first).
    pairing: Option<PairCheck>,
    /// The baselines on its held-out clips, computed once, by the first row that asks.
    baselines: Option<Vec<EvalReport>>,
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

/// Errors when two rows of `vs` would get the same name (a layout given twice).
fn check_unique_names(cfg: &AblateConfig, vs: &[Variant]) -> Result<()> {
    let mut names: Vec<&str> = vs.iter().map(|v| v.name.as_str()).collect();
    names.sort();
    if names.windows(2).any(|w| w[0] == w[1]) {
        return Err(Error::invalid(
            "--layouts",
            cfg.layouts.join(","),
            "two rows get the same name; give each layout once",
        ));
    }
    Ok(())
}

/// The dataset of `v`'s layout under `out/data/<label>`: generated (or reused when already
/// there), its mic count, and its pairing with the first dataset (`first_dir`, set by the
/// first call).
fn prepare_dataset(
    cfg: &AblateConfig,
    v: &Variant,
    label: &str,
    first_dir: &mut Option<PathBuf>,
) -> Result<Dataset> {
    let dir = cfg.out.join("data").join(label);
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
    let pairing = match &*first_dir {
        Some(f) => Some(check_paired(f, &dir)?),
        None => {
            *first_dir = Some(dir.clone());
            None
        }
    };
    Ok(Dataset {
        dir,
        mics,
        pairing,
        baselines: None,
    })
}

/// Trains row `v` with config `c`, or reuses its finished run when the config is unchanged
/// (a stale run folder is removed first); the summary and the training time (0 if reused).
fn train_row(
    cfg: &AblateConfig,
    c: &ExperimentConfig,
    v: &Variant,
) -> Result<(training::RunSummary, f64)> {
    let t = Instant::now();
    let current = run_is_current(c);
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
        c,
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
    Ok((s, train_s))
}

/// Runs the ablation (see the module doc) and writes `ablation.{json,md,png}` under `cfg.out`.
pub fn run(cfg: &AblateConfig) -> Result<AblationReport> {
    cfg.budget.validate()?;
    if cfg.layouts.is_empty() {
        return Err(Error::invalid("--layouts", "", "give at least one layout"));
    }
    let vs = variants(&cfg.layouts, &cfg.factors);
    check_unique_names(cfg, &vs)?;
    std::fs::create_dir_all(&cfg.out).map_err(Error::io(&cfg.out))?;
    let mut datasets: BTreeMap<String, Dataset> = BTreeMap::new();
    let mut first_dir: Option<PathBuf> = None;
    let mut rows = Vec::new();
    for v in &vs {
        let label = layout_label(&v.layout);
        if !datasets.contains_key(&label) {
            let dataset = prepare_dataset(cfg, v, &label, &mut first_dir)?;
            datasets.insert(label.clone(), dataset);
        }
        let Dataset {
            dir, mics, pairing, ..
        } = datasets[&label].clone();
        let c = cfg.train_config(v, &dir);
        // The row reports what it trained with.
        let v = &Variant {
            empty_aug: c.data.empty_aug,
            background_sub: c.model.background_sub,
            ..v.clone()
        };
        let (s, train_s) = train_row(cfg, &c, v)?;
        let mut model = s
            .test
            .clone()
            .ok_or_else(|| Error::Empty(format!("row {}: the held-out split is empty", v.name)))?;
        model.name = v.name.clone();
        let baselines = if cfg.baselines {
            let entry = datasets.get_mut(&label).expect("inserted above");
            if entry.baselines.is_none() {
                entry.baselines = Some(baselines_for(&c, mics)?);
            }
            entry.baselines.clone().unwrap_or_default()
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
    crate::json::write_json(&j, report)?;
    let m = out.join("ablation.md");
    std::fs::write(&m, to_markdown(report)).map_err(Error::io(&m))?;
    write_chart(&out.join("ablation.png"), report)
}
