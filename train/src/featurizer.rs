//! What the loader computes from a clip: a [`FeatureKind`] bound to what it needs to know about
//! the rig (the mic count; for `gcc-phat` the pairs and lag range from the layout), and the
//! action of a layout symmetry on the result.
//!
//! The feature map always has the shape `[M, C, F, T]` of [`FeatureShape`], which the networks
//! read as `[mic][channel][bin][frame]`. For `gcc-phat` the axes mean `[pair][1][lag][segment]`
//! ([`crate::gcc::GccSegments`]): the networks that read it ([`crate::model::ModelKind::Compact`])
//! know.

use crate::audio::CLIP_SAMPLES;
use crate::config::{DataConfig, FeatureConfig};
use crate::error::{Error, Result};
use crate::features::{self, FeatureKind, FeatureShape, Stft};
use crate::gcc::{GccSegments, PairGeometry};
use crate::layout::Layout;
use crate::levels::MicLevels;
use crate::model::ModelConfig;
use crate::srp::SrpMap;
use crate::symmetry::{Symmetry, find_symmetries};

/// Speed of sound assumed for the lag range (m/s); the margin of [`crate::gcc::LAG_MARGIN`]
/// covers ±3 % of it at the stretch4 rig's size.
pub const SPEED_OF_SOUND_M_S: f64 = 343.0;

/// A feature kind ready to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct Featurizer {
    /// The feature set.
    pub kind: FeatureKind,
    /// Mics of the recordings.
    pub mics: usize,
    /// The GCC-PHAT geometry (`gcc-phat` only).
    pub gcc: Option<GccSegments>,
    /// The steered map (`srp-phat` only).
    pub srp: Option<SrpMap>,
}

impl Featurizer {
    /// Binds `cfg.kind` to a rig of `mics` mics. `gcc-phat` needs the layout (its pairs and lag
    /// range) and at least two mics; the error says where the layout is looked for.
    pub fn new(cfg: &FeatureConfig, mics: usize, layout: Option<&Layout>) -> Result<Self> {
        let gcc = match cfg.kind {
            FeatureKind::GccPhat | FeatureKind::SrpPhat => {
                let l = layout.ok_or_else(|| {
                    Error::invalid(
                        "features.kind",
                        "gcc-phat",
                        "needs the mic layout: none found (data.layout, DIR/meta/layout.json, \
                         DIR/layout.json or DIR/layout.toml)",
                    )
                })?;
                if l.mics.len() != mics {
                    return Err(Error::invalid(
                        "data.layout",
                        l.mics.len(),
                        &format!("mics in the layout, but the recordings have {mics} channels"),
                    ));
                }
                if mics < 2 {
                    return Err(Error::invalid(
                        "features.kind",
                        "gcc-phat",
                        "needs at least 2 mics (it is a function of mic pairs)",
                    ));
                }
                if !(1..=64).contains(&cfg.segments) {
                    return Err(Error::invalid(
                        "features.segments",
                        cfg.segments,
                        "must be in 1..=64",
                    ));
                }
                let fs = f64::from(crate::audio::SAMPLE_RATE);
                if !(0.0..fs / 2.0).contains(&cfg.gcc_min_hz) {
                    return Err(Error::invalid(
                        "features.gcc_min_hz",
                        cfg.gcc_min_hz,
                        "must be in [0, fs/2) Hz",
                    ));
                }
                let mut geometry = PairGeometry::from_layout(l, fs, SPEED_OF_SOUND_M_S);
                geometry.min_bin =
                    (cfg.gcc_min_hz / fs * crate::features::N_FFT as f64).ceil() as usize;
                let levels = match (cfg.mic_level_bands, cfg.kind) {
                    (0, _) | (_, FeatureKind::SrpPhat) => None,
                    (b, _) => Some(MicLevels::new(
                        mics,
                        b.min(geometry.lags()),
                        geometry.min_bin,
                        fs,
                    )),
                };
                Some(GccSegments {
                    geometry,
                    segments: cfg.segments,
                    levels,
                })
            }
            _ => None,
        };
        let srp = match (cfg.kind, &gcc, layout) {
            (FeatureKind::SrpPhat, Some(g), Some(l)) => {
                if !(8..=720).contains(&cfg.azimuths) || !cfg.azimuths.is_multiple_of(8) {
                    return Err(Error::invalid(
                        "features.azimuths",
                        cfg.azimuths,
                        "must be a multiple of 8 in 8..=720",
                    ));
                }
                Some(SrpMap::new(g.clone(), l, cfg.azimuths, SPEED_OF_SOUND_M_S))
            }
            _ => None,
        };
        let gcc = if srp.is_some() { None } else { gcc };
        Ok(Featurizer {
            kind: cfg.kind,
            mics,
            gcc,
            srp,
        })
    }

    /// The shape of one 1-s clip's map.
    pub fn shape(&self) -> FeatureShape {
        if let Some(m) = &self.srp {
            return FeatureShape {
                mics: 1,
                channels: crate::srp::ELEVATIONS_DEG.len(),
                bins: m.azimuths,
                frames: m.gcc.segments,
            };
        }
        match &self.gcc {
            Some(g) => FeatureShape {
                mics: g.rows(),
                channels: 1,
                bins: g.geometry.lags(),
                frames: g.segments,
            },
            None => FeatureShape::new(self.mics, self.kind, CLIP_SAMPLES),
        }
    }

    /// Features of a clip's channels (copied and RMS-normalised first, as the original does).
    pub fn compute(&self, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
        if let Some(m) = &self.srp {
            let mut c = channels.to_vec();
            crate::audio::normalize_rms(&mut c);
            return m.compute(&c, stft);
        }
        match &self.gcc {
            Some(g) => {
                let mut c = channels.to_vec();
                crate::audio::normalize_rms(&mut c);
                g.compute(&c, stft)
            }
            None => features::features_of(self.kind, channels, stft),
        }
    }

    /// Whether [`Featurizer::permute`] is defined: per-mic maps move with their mic and GCC-PHAT
    /// pairs are re-paired; the ring of `logmag-ipd` phase differences is not preserved.
    pub fn supports_symmetry(&self) -> bool {
        !matches!(self.kind, FeatureKind::LogmagIpd)
    }

    /// The symmetries of `all` this featurizer can apply (an `srp-phat` grid keeps only those
    /// that map its azimuth bins onto bins).
    pub fn usable(&self, all: Vec<Symmetry>) -> Vec<Symmetry> {
        match &self.srp {
            Some(m) => all
                .into_iter()
                .filter(|s| crate::srp::on_grid(s, m.azimuths))
                .collect(),
            None => all,
        }
    }

    /// The features of the clip whose channels were permuted by `sym` (input channel i is
    /// output channel `perm[i]`), from those of the clip. Identity for unsupported kinds.
    pub fn permute(&self, feat: &[f32], sym: &Symmetry) -> Vec<f32> {
        if let Some(m) = &self.srp {
            return m.permute(feat, sym);
        }
        if let Some(g) = &self.gcc {
            return g.permute(feat, sym);
        }
        if !self.supports_symmetry() || sym.perm.len() != self.mics {
            return feat.to_vec();
        }
        let block = feat.len() / self.mics.max(1);
        let mut out = vec![0.0; feat.len()];
        for (i, &p) in sym.perm.iter().enumerate() {
            out[p * block..(p + 1) * block].copy_from_slice(&feat[i * block..(i + 1) * block]);
        }
        out
    }
}

/// The featurizer and the augmentation symmetries for a dataset: the layout is read (from
/// `data.layout` or the dataset, [`Layout::find`]) only when the features or
/// `data.symmetry_aug` need it. `layout` overrides the lookup (a run folder's own layout).
pub fn for_data(
    features: &FeatureConfig,
    data: &DataConfig,
    mics: usize,
    layout: Option<Layout>,
) -> Result<(Featurizer, Vec<Symmetry>, Option<Layout>)> {
    let needs =
        matches!(features.kind, FeatureKind::GccPhat | FeatureKind::SrpPhat) || data.symmetry_aug;
    let layout = match layout {
        Some(l) => Some(l),
        None if needs => Layout::find(&data.data_dir, data.layout.as_deref())?.map(|(l, _)| l),
        None => None,
    };
    let f = Featurizer::new(features, mics, layout.as_ref())?;
    let syms = if data.symmetry_aug {
        let l = layout.as_ref().ok_or_else(|| {
            Error::invalid(
                "data.symmetry_aug",
                true,
                &format!(
                    "needs the mic layout: none in {} (meta/layout.json, layout.json, layout.toml) \
                     and no data.layout",
                    data.data_dir.display()
                ),
            )
        })?;
        if !f.supports_symmetry() {
            return Err(Error::invalid(
                "data.symmetry_aug",
                true,
                "is not defined for logmag-ipd features (their ring of phase differences does \
                 not map onto itself); use paper or gcc-phat",
            ));
        }
        if l.mics.len() != mics {
            return Err(Error::invalid(
                "data.layout",
                l.mics.len(),
                &format!("mics in the layout, but the recordings have {mics} channels"),
            ));
        }
        f.usable(find_symmetries(l))
    } else {
        Vec::new()
    };
    Ok((f, syms, layout))
}

/// The symmetries a set's predictions are averaged over under `model.symmetrize`: the
/// layout's, when the features can be permuted; none otherwise.
pub fn tta(model: &ModelConfig, feat: &Featurizer, layout: Option<&Layout>) -> Vec<Symmetry> {
    match layout {
        Some(l) if model.symmetrize && feat.supports_symmetry() && l.mics.len() == feat.mics => {
            feat.usable(find_symmetries(l))
        }
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_signals::*;

    fn cfg(kind: FeatureKind) -> FeatureConfig {
        FeatureConfig {
            kind,
            ..FeatureConfig::default()
        }
    }

    #[test]
    fn gcc_needs_a_layout_and_two_mics() {
        let e = Featurizer::new(&cfg(FeatureKind::GccPhat), 4, None).unwrap_err();
        assert!(e.to_string().contains("layout"), "{e}");
        let one = Layout {
            name: None,
            frame: None,
            mics: vec![Layout::square4(0.1, 1.0).mics[0].clone()],
        };
        let e = Featurizer::new(&cfg(FeatureKind::GccPhat), 1, Some(&one)).unwrap_err();
        assert!(e.to_string().contains("2 mics"), "{e}");
        let l = Layout::square4(0.1, 1.0);
        let e = Featurizer::new(&cfg(FeatureKind::GccPhat), 2, Some(&l)).unwrap_err();
        assert!(e.to_string().contains("4"), "{e}");
    }

    #[test]
    fn gcc_shape_is_pairs_lags_segments() {
        let l = Layout::square4(0.12, 1.0);
        let f = Featurizer::new(&cfg(FeatureKind::GccPhat), 4, Some(&l)).unwrap();
        let s = f.shape();
        assert_eq!((s.mics, s.channels, s.bins, s.frames), (6, 1, 93, 8));
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..CLIP_SAMPLES)
                    .map(|n| (((n * 7919 + m * 31) % 997) as f32 / 997.0) - 0.5)
                    .collect()
            })
            .collect();
        let v = f.compute(&x, &mut Stft::new());
        assert_eq!(v.len(), s.len());
        assert!(v.iter().all(|x| x.is_finite() && x.abs() <= 1.0 + 1e-4));
    }

    #[test]
    fn gcc_with_levels_has_a_row_per_mic_and_permutes_exactly() {
        let l = Layout::square4(0.12, 1.0);
        let c = FeatureConfig {
            mic_level_bands: 12,
            ..cfg(FeatureKind::GccPhat)
        };
        let f = Featurizer::new(&c, 4, Some(&l)).unwrap();
        let s = f.shape();
        assert_eq!((s.mics, s.bins, s.frames), (6 + 4, 93, 8));
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..CLIP_SAMPLES)
                    .map(|n| {
                        let burst = if (20_000..21_000).contains(&n) {
                            1.0 + m as f32
                        } else {
                            0.1
                        };
                        burst * ((((n * 7919 + m * 31) % 997) as f32 / 997.0) - 0.5)
                    })
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let base = f.compute(&x, &mut stft);
        assert_eq!(base.len(), s.len());
        // The level rows carry something (mic 3 is the loudest in the burst).
        let row = s.bins * s.frames;
        assert!(base[9 * row..].iter().any(|v| *v > 0.1));
        for sym in find_symmetries(&l) {
            let direct = f.compute(&sym.permute(&x), &mut stft);
            let moved = f.permute(&base, &sym);
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-3, "{sym:?}: {err}");
        }
    }

    #[test]
    fn paper_maps_move_with_their_mic() {
        let l = Layout::square4(0.12, 1.0);
        let f = Featurizer::new(&cfg(FeatureKind::Paper), 4, Some(&l)).unwrap();
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..4410)
                    .map(|n| ((n * (m + 3)) % 101) as f32 / 101.0 - 0.5)
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let base = f.compute(&x, &mut stft);
        for sym in find_symmetries(&l) {
            let direct = f.compute(&sym.permute(&x), &mut stft);
            let moved = f.permute(&base, &sym);
            // Equal up to the rounding of the (channel-order) RMS sum.
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-3, "{sym:?}: {err}");
        }
    }
}
