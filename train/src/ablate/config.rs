//! [`AblateConfig`]: everything [`super::run`] needs, and the generator and trainer configs it
//! derives per row.

use super::{Budget, Factor, Variant};
use crate::config::ExperimentConfig;
use crate::features::FeatureKind;
use crate::model::ModelKind;
use sneak_gen::config::GenConfig;
use std::path::{Path, PathBuf};

/// Everything [`super::run`] needs.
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
        let g = GenConfig {
            max_take_s: 10.0,
            empty_fraction: 0.25,
            emptycond_s: 23.0,
            participants_per_room: 1,
            ..Default::default()
        };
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
        // A factor turns a component off; it never turns on what the trainer config left off
        // (the transfer recipe trains without empty-room augmentation).
        c.data.empty_aug = self.train.data.empty_aug && v.empty_aug;
        c.model.background_sub = self.train.model.background_sub && v.background_sub;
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
