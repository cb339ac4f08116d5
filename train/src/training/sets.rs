//! What a training run reads: a training and a test [`ClipSet`], with the features bound to
//! the rig and the layout's symmetries — split from the dataset folder, or streamed from the
//! generator (`[generate]`, [`crate::stream`]).

use crate::config::ExperimentConfig;
use crate::data::{self, ClipSet};
use crate::error::{Error, Result};
use crate::featurizer::Featurizer;
use std::path::Path;
use std::sync::Arc;

/// The two sides of a run's data, ready for batching.
pub(super) struct Sets {
    /// Every training room (and, for a dataset folder, held-out room), sorted.
    pub all_rooms: Vec<String>,
    /// The held-out rooms (names as the test side's clips spell them).
    pub test_rooms: Vec<String>,
    /// Mics of the dataset.
    pub mics: usize,
    /// The features, bound to the rig.
    pub featurizer: Featurizer,
    /// Presence pos_weight: the config's, else the training side's n_empty / n_person.
    pub pos_weight: f32,
    /// The first epoch's training side (augmented).
    pub train: Arc<ClipSet>,
    /// The held-out side (None when no room is held out), with its test-time symmetries.
    pub test: Option<Arc<ClipSet>>,
    /// The calibration rooms' side (`data.calibration_rooms`), with the test side's symmetries.
    pub calibration: Option<Arc<ClipSet>>,
    /// Fine-tuning's rehearsal clips (the pretraining data's training side, augmented), when
    /// `finetune.rehearsal` > 0 and that data was found.
    pub rehearsal: Option<Arc<ClipSet>>,
    /// The stream the later epochs' sides come from, when streaming.
    #[cfg(feature = "generate")]
    pub stream: Option<crate::stream::Stream>,
}

impl Sets {
    /// The training side of epoch `epoch` (after the first): the same side, or — for a fresh
    /// stream — the next epoch's rooms.
    pub fn side_for(&mut self, epoch: usize, first: usize) -> Result<Arc<ClipSet>> {
        #[cfg(feature = "generate")]
        if epoch > first
            && let Some(s) = &mut self.stream
        {
            return Ok(s.next_side()?.0);
        }
        let _ = (epoch, first);
        Ok(self.train.clone())
    }

    /// A progress line about the data source (streams only).
    pub fn status_line(&self) -> Option<String> {
        #[cfg(feature = "generate")]
        if let Some(s) = &self.stream {
            return Some(s.status_line());
        }
        None
    }
}

/// Reads and splits the config's dataset, or starts its stream (epochs `first_epoch..`);
/// writes `out/layout.json` when the features use a layout, so that the run keeps the rig it
/// was trained for.
pub(super) fn prepare(
    cfg: &ExperimentConfig,
    out: &Path,
    first_epoch: usize,
    progress: bool,
) -> Result<Sets> {
    if cfg.generate.is_some() {
        if let Some(r) = cfg.data.calibration_rooms.first() {
            return Err(Error::invalid(
                "calibration_room",
                r,
                "needs a dataset folder (--data); a streamed run has no rooms to hold out yet",
            ));
        }
        if cfg.data.drop_silent {
            return Err(Error::invalid(
                "data.drop_silent",
                "true",
                "needs a dataset folder (--data); streamed clips are not filtered by their steps",
            ));
        }
        return prepare_stream(cfg, out, first_epoch, progress);
    }
    let rows = data::read_csv(&cfg.data.data_dir, cfg.data.depth_threshold)?;
    let all_rooms = data::rooms(&rows);
    let calibration_side = data::calibration_side(&rows, &cfg.data);
    let (mut train_side, test_side) = data::split(rows, &cfg.data)?;
    if cfg.data.drop_silent {
        data::drop_silent(&mut train_side, &cfg.data.data_dir)?;
    }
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
    let held_out = |side: data::SplitSide| -> Result<Option<Arc<ClipSet>>> {
        if side.clips.is_empty() {
            return Ok(None);
        }
        let tta = crate::featurizer::tta(&cfg.model, &featurizer, layout.as_ref());
        Ok(Some(Arc::new(
            ClipSet::new(&cfg.data, side.clips, &featurizer, Vec::new(), false)?.with_tta(tta),
        )))
    };
    let test = held_out(test_side)?;
    let calibration = held_out(calibration_side)?;
    let rehearsal = rehearsal_side(cfg, &featurizer, &train.symmetries, mics)?;
    Ok(Sets {
        all_rooms,
        test_rooms: cfg.data.test_rooms.clone(),
        mics,
        featurizer,
        pos_weight,
        train,
        test,
        calibration,
        rehearsal,
        #[cfg(feature = "generate")]
        stream: None,
    })
}

#[cfg(feature = "generate")]
fn prepare_stream(
    cfg: &ExperimentConfig,
    out: &Path,
    first_epoch: usize,
    progress: bool,
) -> Result<Sets> {
    let mut s = crate::stream::start(cfg, first_epoch, progress)?;
    s.layout.save_json(&out.join("layout.json"))?;
    let (train, pw) = s.stream.next_side()?;
    if train.is_empty() {
        return Err(Error::Empty(
            "the streamed rooms gave no training clips".into(),
        ));
    }
    let (test, test_rooms) = match s.test {
        Some((set, rooms)) => (Some(Arc::new(set)), rooms),
        None => (None, Vec::new()),
    };
    Ok(Sets {
        all_rooms: s.train_rooms,
        test_rooms,
        mics: s.mics,
        featurizer: s.featurizer,
        pos_weight: cfg.loss.cls_pos_weight.unwrap_or(pw),
        train,
        test,
        calibration: None,
        rehearsal: None,
        stream: Some(s.stream),
    })
}

#[cfg(not(feature = "generate"))]
fn prepare_stream(_: &ExperimentConfig, _: &Path, _: usize, _: bool) -> Result<Sets> {
    Err(Error::invalid(
        "generate",
        "set",
        "this sneak-train was built without the `generate` feature (it links the generator, \
         sneak-gen); rebuild with `--features generate`, e.g. \
         `cargo install --path train --features generate`",
    ))
}

/// The rehearsal side of a fine-tuning run: the training rooms of the pretraining data
/// (`finetune.rehearsal_data`, else the init run's `data.data_dir` less its held-out rooms),
/// with this run's features and symmetries. `None` when rehearsal is off, or — with a note —
/// when the init run's data is not there (a streamed or moved pretraining set).
fn rehearsal_side(
    cfg: &ExperimentConfig,
    featurizer: &Featurizer,
    symmetries: &[crate::symmetry::Symmetry],
    mics: usize,
) -> Result<Option<Arc<ClipSet>>> {
    let f = &cfg.finetune;
    let Some(init) = &f.init else {
        return Ok(None);
    };
    if f.rehearsal <= 0.0 {
        return Ok(None);
    }
    let src = ExperimentConfig::load(&init.join("config.json"))?;
    let mut dcfg = cfg.data.clone();
    let given = f.rehearsal_data.is_some();
    dcfg.data_dir = f
        .rehearsal_data
        .clone()
        .unwrap_or(src.data.data_dir.clone());
    dcfg.empty_dir = if given {
        None
    } else {
        src.data.empty_dir.clone()
    };
    dcfg.test_rooms = if given {
        Vec::new()
    } else {
        src.data.test_rooms.clone()
    };
    // The pretraining data's own sampling (every clip of the recipe, not the target's).
    dcfg.subsample = src.data.subsample;
    dcfg.drop_still = src.data.drop_still;
    if !dcfg.data_dir.join("data.csv").is_file() {
        if given {
            return Err(Error::invalid(
                "finetune.rehearsal_data",
                dcfg.data_dir.display(),
                "has no data.csv",
            ));
        }
        eprintln!(
            "note: rehearsal is off: the init run's training data ({}) is not there; pass \
             --rehearsal-data DIR (e.g. the same sneak-gen preset, regenerated) or --rehearsal 0",
            dcfg.data_dir.display()
        );
        return Ok(None);
    }
    let rows = data::read_csv(&dcfg.data_dir, dcfg.depth_threshold)?;
    let (side, _) = data::split(rows, &dcfg)?;
    let src_mics = data::dataset_mics(&dcfg.data_dir, &side.clips)?;
    if src_mics != mics {
        return Err(Error::invalid(
            "finetune.rehearsal_data",
            dcfg.data_dir.display(),
            &format!("has {src_mics}-channel recordings, the fine-tuning data {mics}"),
        ));
    }
    dcfg.empty_aug = false;
    let mut set = ClipSet::new(&dcfg, side.clips, featurizer, symmetries.to_vec(), true)?;
    if f.rehearsal_noise_w > 0.0 {
        // The target's background: its empty-room recordings, as listed for augmentation.
        let empty = cfg.data.empty_dir();
        match data::AugBank::load(&empty, featurizer)? {
            Some(bank) => {
                set = set.with_background(Arc::new(bank), f.rehearsal_noise_w, cfg.optim.seed)
            }
            None => eprintln!(
                "note: rehearsal clips keep their own background: {} has no empty_aug.csv",
                empty.display()
            ),
        }
    }
    Ok(Some(Arc::new(set)))
}
