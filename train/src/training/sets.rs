//! What a training run reads: the dataset split into a training and a test [`ClipSet`], with
//! the features bound to the rig and the layout's symmetries.

use crate::config::ExperimentConfig;
use crate::data::{self, ClipSet};
use crate::error::{Error, Result};
use crate::featurizer::Featurizer;
use std::path::Path;
use std::sync::Arc;

/// The two sides of a run's data, ready for batching.
pub(super) struct Sets {
    /// Every room of `data.csv`, sorted.
    pub all_rooms: Vec<String>,
    /// Mics of the dataset.
    pub mics: usize,
    /// The features, bound to the rig.
    pub featurizer: Featurizer,
    /// Presence pos_weight: the config's, else the training side's n_empty / n_person.
    pub pos_weight: f32,
    /// The training side (augmented).
    pub train: Arc<ClipSet>,
    /// The held-out side (None when no room is held out), with its test-time symmetries.
    pub test: Option<Arc<ClipSet>>,
}

/// Reads and splits the config's dataset; writes `out/layout.json` when the features use a
/// layout, so that the run keeps the rig it was trained for.
pub(super) fn prepare(cfg: &ExperimentConfig, out: &Path) -> Result<Sets> {
    let rows = data::read_csv(&cfg.data.data_dir, cfg.data.depth_threshold)?;
    let all_rooms = data::rooms(&rows);
    let (train_side, test_side) = data::split(rows, &cfg.data)?;
    if train_side.clips.is_empty() {
        return Err(Error::Empty(
            "the training split is empty (every room is held out?)".into(),
        ));
    }
    let mics = data::dataset_mics(&cfg.data.data_dir, &train_side.clips)?;
    let (featurizer, symmetries, layout) =
        crate::featurizer::for_data(&cfg.features, &cfg.data, mics, None)?;
    if let Some(l) = &layout {
        // The run keeps the rig it was trained for: eval on another dataset needs nothing else.
        l.save_json(&out.join("layout.json"))?;
    }
    let pos_weight = cfg.loss.cls_pos_weight.unwrap_or(train_side.pos_weight);
    let train = Arc::new(ClipSet::new(
        &cfg.data,
        train_side.clips,
        &featurizer,
        symmetries,
        true,
    )?);
    let test = if test_side.clips.is_empty() {
        None
    } else {
        let tta = crate::featurizer::tta(&cfg.model, &featurizer, layout.as_ref());
        Some(Arc::new(
            ClipSet::new(&cfg.data, test_side.clips, &featurizer, Vec::new(), false)?.with_tta(tta),
        ))
    };
    Ok(Sets {
        all_rooms,
        mics,
        featurizer,
        pos_weight,
        train,
        test,
    })
}
