//! Which network ([`ModelKind`]) and its settings ([`ModelConfig`], the `[model]` section).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Which network.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The original network.
    #[default]
    Paper,
    /// Ours, CPU-friendly.
    Small,
    /// Ours, over `gcc-phat` features ([`compact`]).
    Compact,
    /// Ours, over `srp-phat` maps: circular convolutions along azimuth ([`circular`]).
    Circular,
}

impl ModelKind {
    /// Parses `paper` / `small` / `compact`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "paper" => Some(ModelKind::Paper),
            "small" => Some(ModelKind::Small),
            "compact" => Some(ModelKind::Compact),
            "circular" => Some(ModelKind::Circular),
            _ => None,
        }
    }
}

/// Model settings (paper values by default).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ModelConfig {
    /// `paper` or `small`.
    pub kind: ModelKind,
    /// Learned background subtraction (the original's `--background_sub --learn_backsub`).
    pub background_sub: bool,
    /// Per-mic bottleneck width of `paper` (`--spec_feat_nc`, 256).
    pub spec_feat_nc: usize,
    /// ASPP branch width of `paper` (128).
    pub aspp_width: usize,
    /// ASPP dilation rates of `paper` (2, 4, 8).
    pub dilations: Vec<usize>,
    /// Channel widths of `small`'s conv blocks.
    pub small_widths: Vec<usize>,
    /// Hidden width of `compact` (256).
    pub compact_width: usize,
    /// Channel width of `circular`'s convolutions (32).
    pub circular_width: usize,
    /// Dropout probability of `compact` (0.1).
    pub dropout: f64,
    /// Whether `compact`'s distance rows (the onset elevation profile: do the clip's onsets
    /// come from the floor?) also reach a presence head of their own, beside the near/far one;
    /// the direction never reads them (false).
    pub compact_distance_presence: bool,
    /// Predict as the average over the layout's symmetries g of g⁻¹(f(g·x)) (test-time
    /// augmentation): the prediction is then exactly equivariant under them.
    pub symmetrize: bool,
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            kind: ModelKind::Paper,
            background_sub: true,
            spec_feat_nc: 256,
            aspp_width: 128,
            dilations: vec![2, 4, 8],
            small_widths: vec![32, 48, 64, 96, 128],
            compact_width: 256,
            circular_width: 32,
            dropout: 0.1,
            compact_distance_presence: false,
            symmetrize: false,
        }
    }
}
impl ModelConfig {
    /// Checks every size: widths, dilations and rates must be positive and bounded.
    pub fn validate(&self) -> Result<()> {
        let bounded = |field: &str, v: usize, hi: usize| {
            if (1..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::invalid(field, v, &format!("must be in 1..={hi}")))
            }
        };
        bounded("model.spec_feat_nc", self.spec_feat_nc, 4096)?;
        bounded("model.aspp_width", self.aspp_width, 4096)?;
        bounded("model.dilations (count)", self.dilations.len(), 16)?;
        for (i, &d) in self.dilations.iter().enumerate() {
            bounded(&format!("model.dilations[{i}]"), d, 64)?;
        }
        bounded("model.small_widths (count)", self.small_widths.len(), 16)?;
        for (i, &w) in self.small_widths.iter().enumerate() {
            bounded(&format!("model.small_widths[{i}]"), w, 4096)?;
        }
        bounded("model.compact_width", self.compact_width, 4096)?;
        bounded("model.circular_width", self.circular_width, 1024)?;
        if self.compact_width < 2 {
            return Err(Error::invalid(
                "model.compact_width",
                self.compact_width,
                "must be >= 2",
            ));
        }
        if !(0.0..1.0).contains(&self.dropout) {
            return Err(Error::invalid(
                "model.dropout",
                self.dropout,
                "must be in [0, 1)",
            ));
        }
        Ok(())
    }
}
