//! Experiment configuration: TOML (or JSON) with the paper's values as defaults.
//!
//! Every field has a default, so an empty TOML file is the paper's configuration
//! (`run_train.sh` of the original: lr 1e-4, weight decay 1e-3, batch 40, 75 epochs,
//! subsample 2 / 1, `--nostill`, empty augmentation p 0.5 w 0.2, loss weights 1e-3 / 0.5 / 1.5).
//! The sections are `[data]`, `[features]`, `[model]`, `[loss]`, `[optim]`; see `docs/train.md`.

use crate::error::{Error, Result};
use crate::features::FeatureKind;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where the data is and how it is split, subsampled and augmented.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DataConfig {
    /// The dataset root holding `data.csv` (the original's `--data_dir`).
    pub data_dir: PathBuf,
    /// The empty-room folder holding `empty_aug.csv` and `<emptycond>.wav`
    /// (the original's `--empty_data_dir`). Default: `<data_dir>/empty`.
    pub empty_dir: Option<PathBuf>,
    /// Held-out room names (the `room` field of `path`); one or several. Empty = no test split.
    pub test_rooms: Vec<String>,
    /// Rooms held out from training (and from the test split) whose clips set the near/far
    /// decision after training: the head's bias moves so that logit 0 is the threshold a
    /// logistic fit on them gives (`crate::calibrate`). Empty = the training's own threshold.
    pub calibration_rooms: Vec<String>,
    /// Keep every n-th person row, in `data.csv` order (original `--subsample`, 2).
    pub subsample: usize,
    /// Keep every n-th empty row (original `--subsample_empty`, 1).
    pub subsample_empty: usize,
    /// Drop `still` clips (original `--nostill`, on in the script).
    pub drop_still: bool,
    /// Drop the training side's person clips in which no footstep falls (`footsteps = 0` in
    /// sneak-gen's `meta/clips.csv`): a walker between steps is "present" to the labels and
    /// silent to the mics, so for an acoustic detector such a clip says "silence means someone",
    /// the reason `drop_still` drops standing people. Held-out and calibration clips are kept.
    pub drop_silent: bool,
    /// Empty-room augmentation on the training split (original `--empty_aug`).
    pub empty_aug: bool,
    /// Probability that a training clip is augmented (0.5).
    pub empty_aug_prob: f32,
    /// Mixing weight w of the empty recording (0.2): clip' = n((1-w) n(clip) + w n(empty)).
    pub empty_w: f32,
    /// Near/far threshold on `depth`, metres (1.7): label 1 when depth >= threshold.
    pub depth_threshold: f32,
    /// Seconds of empty clips used for a room's background profile when the `emptycond`
    /// key names clips rather than a recording (20 s, i.e. 80 clips at 4 Hz).
    pub profile_seconds: f32,
    /// Memory budget for cached (non-augmented) feature maps, MiB.
    pub cache_mb: usize,
    /// Optional mic layout file (JSON or TOML, see `layout.rs`); default: looked up in the dataset.
    pub layout: Option<PathBuf>,
    /// Layout-symmetry augmentation on the training split: each clip's channels permuted by a
    /// symmetry of the layout drawn uniformly, its angle mapped with it (`sneak-doa`'s `symmetry.rs`).
    pub symmetry_aug: bool,
}

impl Default for DataConfig {
    fn default() -> Self {
        DataConfig {
            data_dir: PathBuf::from("data"),
            empty_dir: None,
            test_rooms: Vec::new(),
            calibration_rooms: Vec::new(),
            subsample: 2,
            subsample_empty: 1,
            drop_still: true,
            drop_silent: false,
            empty_aug: true,
            empty_aug_prob: 0.5,
            empty_w: 0.2,
            depth_threshold: 1.7,
            profile_seconds: 20.0,
            cache_mb: 1024,
            layout: None,
            symmetry_aug: false,
        }
    }
}

impl DataConfig {
    /// The empty-room folder: `empty_dir` or `<data_dir>/empty`.
    pub fn empty_dir(&self) -> PathBuf {
        self.empty_dir
            .clone()
            .unwrap_or_else(|| self.data_dir.join("empty"))
    }
}

/// Input features.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FeatureConfig {
    /// `paper` (dB of |Re| + Im, per mic), `logmag-ipd` (ours, see `features.rs`) or
    /// `gcc-phat` (energy-weighted GCC-PHAT per mic pair, see `sneak-doa`'s `gcc.rs`; needs the layout).
    pub kind: FeatureKind,
    /// Time segments per clip of `gcc-phat` (8).
    pub segments: usize,
    /// Lowest frequency in the `gcc-phat` cross-spectra (Hz, 300): below it room noise rules.
    pub gcc_min_hz: f64,
    /// `gcc-phat` / `srp-phat`: κ > 0 weights each bin of each frame by the share of its power
    /// above κ × its median over the clip before correlating (`sneak-doa`'s
    /// `gcc::transient_shares`); 0 (default): plain GCC-PHAT.
    pub gcc_transient_margin: f64,
    /// Azimuth bins of `srp-phat` over 360° (72: 5°; a multiple of 8).
    pub azimuths: usize,
    /// `gcc-phat` only: log-spaced bands of per-mic transient levels appended after the pairs
    /// (`sneak-doa`'s `levels.rs`: the level cue of directional mics; 0 = none).
    pub mic_level_bands: usize,
    /// `gcc-phat` with `mic_level_bands` > 0: one more row, the transients' spectral shape (the
    /// mean over mics of the level bands, minus its mean over bands: how bright the steps are).
    pub level_spectrum: bool,
    /// `gcc-phat` with `mic_level_bands` > 0: one more row, the transients' prominence (the
    /// mean over mics of how many bels the band's transients rise above the clip's own steady
    /// floor: an energy detector's cue for presence, free of the clip's level).
    pub level_prominence: bool,
    /// `gcc-phat` only: append the pooled correlations' best response per elevation, 0° to
    /// −80° (`sneak-doa`'s `elevation.rs`: how far below the mics a floor sound is, a distance
    /// cue from the rig's geometry).
    pub elevation_profile: bool,
    /// With `elevation_profile`: one profile per clip from its steps' onsets (each frame
    /// weighted by how much its level rises, each bin by its transient share: the direct sound,
    /// not the fans or the reflections; `sneak-doa`'s `onset.rs`), standardised over
    /// elevations, in every segment.
    pub elevation_onsets: bool,
}

impl Default for FeatureConfig {
    fn default() -> Self {
        FeatureConfig {
            kind: FeatureKind::Paper,
            segments: 8,
            gcc_min_hz: 300.0,
            gcc_transient_margin: 0.0,
            azimuths: 72,
            mic_level_bands: 0,
            level_spectrum: false,
            level_prominence: false,
            elevation_profile: false,
            elevation_onsets: false,
        }
    }
}

/// Loss weights (the original's `--reg_w`, `--depth_w`, `--cls_w`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct LossConfig {
    /// Weight of the wrap-around L1 angle loss, in pixels of a 1440-px panorama (1e-3).
    pub reg_w: f32,
    /// Weight of the near/far BCE (0.5).
    pub depth_w: f32,
    /// Weight of the presence BCE (1.5).
    pub cls_w: f32,
    /// Presence pos_weight; `None` = n_empty / n_person of the training split (the original's
    /// effective behaviour: its `--cls_posw` flag is overwritten).
    pub cls_pos_weight: Option<f32>,
    /// How the angle is supervised: `pixels` (the original: L1 of atan2's wrap-around error, in
    /// pixels, weight `reg_w`) or `vector` (squared error of (sin, cos) against the unit vector
    /// of the true angle, weight `reg_w`; smooth, its gradient never vanishes).
    pub angle: AngleLoss,
}

/// The angle loss of [`LossConfig::angle`].
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum AngleLoss {
    /// L1 of the wrap-around error of atan2(sin, cos), pixels (the original).
    #[default]
    Pixels,
    /// (sin − sin θ)² + (cos − cos θ)².
    Vector,
}

impl Default for LossConfig {
    fn default() -> Self {
        LossConfig {
            reg_w: 1e-3,
            depth_w: 0.5,
            cls_w: 1.5,
            cls_pos_weight: None,
            angle: AngleLoss::Pixels,
        }
    }
}

/// The learning rate over a run.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LrSchedule {
    /// `optim.lr` throughout (the original code).
    #[default]
    Constant,
    /// Cosine annealing from `optim.lr` to 0 over all steps of the run (Loshchilov & Hutter,
    /// SGDR, ICLR 2017, without restarts): the last epochs take small steps, so the final
    /// weights are not one noisy step's.
    Cosine,
}

impl LrSchedule {
    /// The rate at `progress` ∈ [0, 1] of the run (epochs done, fractional) for peak `lr`.
    pub fn rate(self, lr: f64, progress: f64) -> f64 {
        match self {
            LrSchedule::Constant => lr,
            LrSchedule::Cosine => {
                0.5 * lr * (1.0 + (std::f64::consts::PI * progress.clamp(0.0, 1.0)).cos())
            }
        }
    }
}

/// Optimisation settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct OptimConfig {
    /// Adam learning rate (1e-4); the peak rate under a schedule.
    pub lr: f64,
    /// How the learning rate moves over the run: `constant` (the original) or `cosine`.
    pub lr_schedule: LrSchedule,
    /// Coupled L2 weight decay, as torch Adam's `weight_decay` (1e-3).
    pub weight_decay: f32,
    /// Training batch size (40). The last partial batch is dropped, as in the original.
    pub batch_size: usize,
    /// Test batch size (16).
    pub test_batch_size: usize,
    /// Epochs (75).
    pub epochs: usize,
    /// Stop each epoch after this many steps (for quick runs and tests).
    pub max_steps_per_epoch: Option<usize>,
    /// Clip gradients to this global L2 norm (None = no clipping, as the original). The
    /// atan2 angle loss has unbounded gradients when (sin, cos) nears (0, 0); short, high-lr
    /// runs (tests, the quick start) benefit from clipping.
    pub grad_clip: Option<f32>,
    /// Evaluate on the test split after every epoch (the original does).
    pub eval_every_epoch: bool,
    /// Master seed: model init, shuffling and augmentation.
    pub seed: u64,
}

impl Default for OptimConfig {
    fn default() -> Self {
        OptimConfig {
            lr: 1e-4,
            lr_schedule: LrSchedule::Constant,
            weight_decay: 1e-3,
            batch_size: 40,
            test_batch_size: 16,
            epochs: 75,
            max_steps_per_epoch: None,
            grad_clip: None,
            eval_every_epoch: true,
            seed: 0,
        }
    }
}

/// Fine-tuning options (used by `finetune`; ignored without `init`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FinetuneConfig {
    /// The run folder whose final weights initialise the model.
    pub init: Option<PathBuf>,
    /// Freeze the shared per-mic encoder (and the back-sub CNN).
    pub freeze_encoder: bool,
    /// Rehearsal: the share of fine-tuning batches drawn from the pretraining data, in
    /// [0, 1) — so the network keeps what it learnt from many rooms while it adapts to few
    /// (0.5: every second batch). Each epoch is one pass over the target's clips plus these.
    pub rehearsal: f64,
    /// The dataset rehearsal batches come from: by default the init run's own training data
    /// (its `data.data_dir` without its held-out rooms). None found: rehearsal is off, with a note.
    pub rehearsal_data: Option<PathBuf>,
    /// Rehearsal clips heard in the target's background: each is mixed with an excerpt of the
    /// fine-tuning data's empty-room recordings (`empty_aug.csv`) at this weight, as the
    /// original's empty-room augmentation mixes (`(1 − w)·clip + w·empty`, both at RMS 0.02;
    /// profiles alike). 0: the pretraining clips as they are.
    pub rehearsal_noise_w: f32,
    /// Rehearsal batches train the direction only (their near/far and presence terms are
    /// dropped), so that the target's own clips alone set what is heard of distance and of an
    /// empty room. Off by default: no gain measured (docs/sim2real.md).
    pub rehearsal_angle_only: bool,
    /// Keep the init weights when fine-tuning ends with a higher loss on the target's
    /// training clips than it started with (fine-tuning never ends worse than its init there).
    pub keep_better: bool,
    /// WiSE-FT: the final weights are `(1 − α)·init + α·fine-tuned` (Wortsman et al., CVPR
    /// 2022; [`crate::model::interpolate`]), applied before the keep-better check. 1: the
    /// fine-tuned weights as they are, the default: after the study's 60-epoch pretraining an
    /// average (0.75, 0.5) gained no direction at any budget and cost 1–3 points of near/far
    /// (docs/sim2real.md; after a 20-epoch one 0.75 had gained 0.2–0.6°).
    pub wise_alpha: f64,
}

impl Default for FinetuneConfig {
    fn default() -> Self {
        FinetuneConfig {
            init: None,
            freeze_encoder: false,
            rehearsal: 0.5,
            rehearsal_data: None,
            rehearsal_noise_w: 0.0,
            rehearsal_angle_only: false,
            keep_better: true,
            wise_alpha: 1.0,
        }
    }
}

/// A whole experiment: the run's `config.json` holds one of these.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ExperimentConfig {
    /// Data.
    pub data: DataConfig,
    /// Features.
    pub features: FeatureConfig,
    /// Model.
    pub model: crate::model::ModelConfig,
    /// Losses.
    pub loss: LossConfig,
    /// Optimiser and schedule.
    pub optim: OptimConfig,
    /// Fine-tuning.
    pub finetune: FinetuneConfig,
    /// Streamed training data (`sneak-train pretrain --generate`), instead of `data.data_dir`.
    pub generate: Option<crate::stream::config::GenerateConfig>,
    /// The run folder (checkpoints, curves, reports).
    pub out: PathBuf,
    /// Show a progress bar (only drawn on a terminal).
    pub progress: bool,
}

impl ExperimentConfig {
    /// Reads a TOML (or, by extension `.json`, JSON) experiment config.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(Error::io(path))?;
        if path.extension().is_some_and(|e| e == "json") {
            serde_json::from_str(&text).map_err(|e| Error::Config {
                path: path.into(),
                msg: e.to_string(),
            })
        } else {
            toml::from_str(&text).map_err(|e| Error::Config {
                path: path.into(),
                msg: e.to_string(),
            })
        }
    }

    /// Writes the config as pretty JSON.
    pub fn save_json(&self, path: &Path) -> Result<()> {
        crate::json::write_json(path, self)
    }

    /// Checks ranges; errors name the setting.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        if let Some(g) = &self.generate {
            g.validate()?;
        }
        let d = &self.data;
        if d.subsample == 0 {
            return Err(Error::invalid(
                "data.subsample",
                d.subsample,
                "must be >= 1",
            ));
        }
        if d.subsample_empty == 0 {
            return Err(Error::invalid(
                "data.subsample_empty",
                d.subsample_empty,
                "must be >= 1",
            ));
        }
        if !(0.0..=1.0).contains(&d.empty_aug_prob) {
            return Err(Error::invalid(
                "data.empty_aug_prob",
                d.empty_aug_prob,
                "must be in [0, 1]",
            ));
        }
        if !(0.0..=1.0).contains(&d.empty_w) {
            return Err(Error::invalid(
                "data.empty_w",
                d.empty_w,
                "must be in [0, 1]",
            ));
        }
        let o = &self.optim;
        if o.batch_size == 0 {
            return Err(Error::invalid(
                "optim.batch_size",
                o.batch_size,
                "must be >= 1",
            ));
        }
        if o.test_batch_size == 0 {
            return Err(Error::invalid(
                "optim.test_batch_size",
                o.test_batch_size,
                "must be >= 1",
            ));
        }
        let r = self.finetune.rehearsal;
        if !(0.0..1.0).contains(&r) {
            return Err(Error::invalid(
                "finetune.rehearsal",
                r,
                "must be in [0, 1) (the share of batches from the pretraining data)",
            ));
        }
        let a = self.finetune.wise_alpha;
        if !(0.0..=1.0).contains(&a) {
            return Err(Error::invalid(
                "finetune.wise_alpha",
                a,
                "must be in [0, 1] (the fine-tuned weights' share; 1: no averaging)",
            ));
        }
        let w = self.finetune.rehearsal_noise_w;
        if !(0.0..=1.0).contains(&w) {
            return Err(Error::invalid(
                "finetune.rehearsal_noise_w",
                w,
                "must be in [0, 1]",
            ));
        }
        if !(o.lr > 0.0 && o.lr.is_finite()) {
            return Err(Error::invalid(
                "optim.lr",
                o.lr,
                "must be a positive number",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelKind;

    #[test]
    fn cosine_schedule_runs_from_the_peak_to_zero() {
        let c = LrSchedule::Cosine;
        assert_eq!(c.rate(1e-3, 0.0), 1e-3);
        assert!((c.rate(1e-3, 0.5) - 5e-4).abs() < 1e-12);
        assert!(c.rate(1e-3, 1.0).abs() < 1e-15);
        assert!(c.rate(1e-3, 0.3) > c.rate(1e-3, 0.7));
        assert_eq!(LrSchedule::Constant.rate(1e-3, 0.9), 1e-3);
        let o: OptimConfig = toml::from_str("lr_schedule = \"cosine\"").unwrap();
        assert_eq!(o.lr_schedule, LrSchedule::Cosine);
        assert!(toml::from_str::<OptimConfig>("lr_schedule = \"step\"").is_err());
    }

    #[test]
    fn empty_toml_is_the_paper_config() {
        let c: ExperimentConfig = toml::from_str("").unwrap();
        assert_eq!(c.optim.lr, 1e-4);
        assert_eq!(c.optim.batch_size, 40);
        assert_eq!(c.optim.epochs, 75);
        assert_eq!(c.data.subsample, 2);
        assert_eq!(c.loss.cls_w, 1.5);
        assert_eq!(c.model.kind, ModelKind::Paper);
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let e = toml::from_str::<ExperimentConfig>("[optim]\nlearning_rate = 1\n");
        assert!(e.is_err());
    }
}
