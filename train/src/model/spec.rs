//! [`NetSpec`]: what a saved run needs to rebuild its network, its size bounds and estimate.

use super::{CircularNet, CompactNet, ModelConfig, ModelKind, Net, PaperNet, SmallNet};
use crate::error::{Error, Result};
use burn::tensor::Device;
use serde::{Deserialize, Serialize};

/// What a saved run needs to rebuild its network.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct NetSpec {
    /// Model settings.
    pub model: ModelConfig,
    /// Mic count.
    pub mics: usize,
    /// Feature channels per mic.
    pub in_channels: usize,
    /// Frequency bins (or lags) per channel; 257 for the STFT features.
    #[serde(default = "default_bins")]
    pub bins: usize,
    /// Frames (or segments) per clip; 345 for the STFT features of a 1-s clip.
    #[serde(default = "default_frames")]
    pub frames: usize,
    /// Trailing feature rows that are clip-level distance cues (`features.elevation_onsets`):
    /// `compact` routes them to its near/far head alone; other models read them as any row.
    #[serde(default)]
    pub distance_rows: usize,
}

fn default_bins() -> usize {
    crate::features::N_BINS
}

fn default_frames() -> usize {
    crate::features::n_frames(crate::audio::CLIP_SAMPLES)
}

/// Largest accepted [`NetSpec::estimated_params`]: 10⁸ (400 MB of f32 weights; `paper` has
/// 8.4 M). A larger spec, e.g. from a corrupt `net.json`, is refused before any allocation.
pub const MAX_PARAMS: f64 = 1e8;
/// Largest accepted mic count of a [`NetSpec`].
pub const MAX_MICS: usize = 64;
impl NetSpec {
    /// A short description for errors: `(Compact, 4 mics, 10 ch)`.
    pub fn brief(&self) -> String {
        format!(
            "({:?}, {} mics, {} ch)",
            self.model.kind, self.mics, self.in_channels
        )
    }

    /// The spec of `model` for the STFT features (`paper`, `logmag-ipd`) of 1-s clips:
    /// 257 bins × 345 frames per channel.
    pub fn stft(model: ModelConfig, mics: usize, in_channels: usize) -> Self {
        NetSpec {
            model,
            mics,
            in_channels,
            bins: default_bins(),
            frames: default_frames(),
            distance_rows: 0,
        }
    }

    /// The spec of `model` for feature maps of `shape`.
    pub fn for_shape(model: ModelConfig, shape: crate::features::FeatureShape) -> Self {
        NetSpec {
            model,
            mics: shape.mics,
            in_channels: shape.channels,
            bins: shape.bins,
            frames: shape.frames,
            distance_rows: 0,
        }
    }

    /// The spec of `model` for `featurizer`'s maps, with its clip-level distance rows.
    pub fn for_featurizer(model: ModelConfig, featurizer: &crate::featurizer::Featurizer) -> Self {
        NetSpec {
            distance_rows: featurizer.distance_rows(),
            ..NetSpec::for_shape(model, featurizer.shape())
        }
    }

    /// Checks the model settings, the mic and channel counts, and that the network's size
    /// ([`NetSpec::estimated_params`]) is at most [`MAX_PARAMS`]; errors name the field.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        if !(1..=MAX_MICS).contains(&self.mics) {
            return Err(Error::invalid(
                "mics",
                self.mics,
                &format!("must be in 1..={MAX_MICS}"),
            ));
        }
        if !(1..=16).contains(&self.in_channels) {
            return Err(Error::invalid(
                "in_channels",
                self.in_channels,
                "must be in 1..=16",
            ));
        }
        if self.distance_rows >= self.mics {
            return Err(Error::invalid(
                "distance_rows",
                self.distance_rows,
                &format!("must be fewer than the map's {} rows", self.mics),
            ));
        }
        let n = self.estimated_params();
        if !(n <= MAX_PARAMS) {
            return Err(Error::invalid(
                "model (estimated parameters)",
                format!("{n:.3e}"),
                &format!(
                    "exceeds MAX_PARAMS = {MAX_PARAMS:.0e} (kind {:?}, {} mics, {} channels)",
                    self.model.kind, self.mics, self.in_channels
                ),
            ));
        }
        Ok(())
    }

    /// The network's parameter count, estimated from the spec alone (weights of the convs
    /// and linear layers; within a few per cent).
    pub fn estimated_params(&self) -> f64 {
        let m = &self.model;
        let (mics, cin) = (self.mics as f64, self.in_channels as f64);
        match m.kind {
            ModelKind::Paper => {
                let nc = m.spec_feat_nc as f64;
                let fused = nc * mics;
                let r = m.aspp_width as f64;
                let l = m.dilations.len() as f64;
                let enc = 16.0 * (cin * 64.0 + 64.0 * 128.0 + 128.0 * 256.0 + 256.0 * 512.0);
                let backsub = if m.background_sub {
                    16.0 * (cin * 64.0 + 64.0) + 4800.0
                } else {
                    0.0
                };
                enc + backsub
                    + 512.0 * nc
                    + fused * fused
                    + 2.0 * fused * r
                    + 9.0 * l * fused * r
                    + r * (2.0 + l) * 256.0
                    + 9.0 * 256.0
                    + 4.0 * 240.0 * 480.0
            }
            ModelKind::Circular => {
                CircularNet::params(self.in_channels, self.bins, m.circular_width)
            }
            ModelKind::Compact => CompactNet::params(
                self.mics * self.in_channels * self.bins,
                self.in_channels * self.bins,
                (self.distance_rows, m.compact_distance_presence),
                m.compact_width,
            ),
            ModelKind::Small => {
                let mut prev = mics * cin;
                let mut n = 0.0;
                for &w in &m.small_widths {
                    n += 9.0 * prev * w as f64;
                    prev = w as f64;
                }
                let mut fq = 64usize;
                for _ in 1..m.small_widths.len() {
                    fq = fq.div_ceil(2);
                }
                n + 2.0 * prev * fq as f64 * 64.0 + 64.0 * 4.0
            }
        }
    }

    /// Builds the network on `device`.
    pub fn init(&self, device: &Device) -> Net {
        match self.model.kind {
            ModelKind::Paper => Net::Paper(PaperNet::new(
                &self.model,
                self.mics,
                self.in_channels,
                device,
            )),
            ModelKind::Small => Net::Small(SmallNet::new(
                &self.model,
                self.mics,
                self.in_channels,
                device,
            )),
            ModelKind::Circular => Net::Circular(CircularNet::new(
                self.in_channels,
                self.bins,
                self.model.circular_width,
                device,
            )),
            ModelKind::Compact => Net::Compact(CompactNet::new(
                self.mics * self.in_channels * self.bins,
                self.in_channels * self.bins,
                (self.distance_rows, self.model.compact_distance_presence),
                self.model.compact_width,
                self.model.dropout,
                device,
            )),
        }
    }
}
