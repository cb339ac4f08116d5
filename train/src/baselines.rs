//! The paper's Table I baselines on the same splits: uniform random, constant front and
//! GCC-PHAT with the oracle mic pair, plus SRP-PHAT over all mics (ours), as report tables.
//!
//! The per-clip estimators (the oracle pair, constant front, GCC-PHAT, SRP-PHAT; their maths)
//! are `sneak-doa`'s [`sneak_doa::estimate`], re-exported here; this module runs them over a
//! dataset's test split. Mic positions come from the dataset's layout file (see `layout.rs`).
//! Baselines output no near/far, and only `uniform` outputs (random) presence.

use crate::config::DataConfig;
use crate::data::{self, Clip};
use crate::error::{Error, Result};
use crate::eval::{EvalReport, Prediction};
use crate::layout::Layout;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::f64::consts::PI;

pub use sneak_doa::estimate::{
    PairCandidate, constant_front, gcc_phat, oracle_candidates, oracle_pick, srp_phat,
};
/// Whole-clip GCC-PHAT of every pair of a clip ([`sneak_doa::phat::ClipGcc`]), computed once per
/// clip for the GCC-PHAT and SRP-PHAT baselines.
pub use sneak_doa::phat::ClipGcc as Phat;

/// Runs all four baselines on the test split of `cfg` (its `test_rooms`). `layout` overrides the
/// dataset's layout file. Returns one report per baseline, in Table I order.
pub fn run(cfg: &DataConfig, seed: u64) -> Result<Vec<EvalReport>> {
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold)?;
    let (_, test) = data::split(rows, cfg)?;
    if test.clips.is_empty() {
        return Err(Error::invalid(
            "test_room",
            cfg.test_rooms.join(","),
            "the test split is empty",
        ));
    }
    let (layout, lpath) = Layout::find(&cfg.data_dir, cfg.layout.as_deref())?.ok_or_else(|| {
        Error::Empty(format!(
            "no mic layout: pass --layout FILE or add {}/meta/layout.json (format: docs/train.md)",
            cfg.data_dir.display()
        ))
    })?;
    let mics = data::dataset_mics(&cfg.data_dir, &test.clips)?;
    if layout.mics.len() != mics {
        return Err(Error::Config {
            path: lpath,
            msg: format!("{} mics, the WAVs have {mics} channels", layout.mics.len()),
        });
    }
    run_on(cfg, &test.clips, &layout, seed)
}

/// Runs the baselines on given clips with a given layout.
pub fn run_on(
    cfg: &DataConfig,
    clips: &[Clip],
    layout: &Layout,
    seed: u64,
) -> Result<Vec<EvalReport>> {
    let cands = oracle_candidates(layout);
    let store = data::ClipStore::open(&cfg.data_dir)?;
    let per: Vec<[Prediction; 4]> = clips
        .par_iter()
        .enumerate()
        .map(|(i, c)| {
            let a = store.read(&c.path)?;
            let phat = Phat::new(&a.channels);
            let mut rng = sneak_seed::rng(seed, crate::seeds::CHANCE, &[i as u64]);
            let coin = |r: &mut ChaCha8Rng| if r.random::<bool>() { 1.0 } else { -1.0 };
            let uni = Prediction {
                theta: rng.random::<f64>() * 2.0 * PI,
                far_logit: Some(coin(&mut rng)),
                presence_logit: Some(coin(&mut rng)),
            };
            let pick = oracle_pick(&cands, c.theta as f64);
            let none = |theta: f64| Prediction {
                theta,
                far_logit: None,
                presence_logit: None,
            };
            Ok([
                uni,
                none(constant_front(pick)),
                none(gcc_phat(&phat, layout, pick)),
                none(srp_phat(&phat, layout)),
            ])
        })
        .collect::<Result<Vec<_>>>()?;
    let names = [
        "Uniform 360°",
        "Constant front (oracle pair)",
        "GCC-PHAT (oracle pair)",
        "SRP-PHAT (all mics)",
    ];
    Ok((0..4)
        .map(|k| {
            let preds: Vec<Prediction> = per.iter().map(|p| p[k]).collect();
            EvalReport::from_predictions(names[k], &cfg.test_rooms, clips, &preds)
        })
        .collect())
}
