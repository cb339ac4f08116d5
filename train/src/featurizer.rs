//! What the loader computes from a clip: a [`FeatureKind`] bound to what it needs to know about
//! the rig (the mic count; for `gcc-phat` and `srp-phat` the pairs and lag range from the
//! layout), and the action of a layout symmetry on the result.
//!
//! The feature map always has the shape `[M, C, F, T]` of [`FeatureShape`], which the networks
//! read as `[mic][channel][bin][frame]`. For `gcc-phat` the axes mean `[pair][1][lag][segment]`
//! ([`crate::gcc::GccSegments`]), for `srp-phat` `[1][elevation][azimuth][segment]`
//! ([`crate::srp::SrpMap`]): the networks that read them ([`crate::model::ModelKind::Compact`],
//! [`crate::model::ModelKind::Circular`]) know.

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
use sneak_doa::elevation::ElevationProfile;

/// Speed of sound assumed for the lag range (m/s; `sneak-sim`'s, the one every crate assumes);
/// the margin of [`crate::gcc::LAG_MARGIN`] covers ±3 % of it at the stretch4 rig's size.
pub use sneak_doa::SPEED_OF_SOUND_M_S;

/// A feature kind ready to compute: one variant per kind of map, each holding exactly what it
/// needs.
#[derive(Clone, Debug, PartialEq)]
pub enum Featurizer {
    /// `paper` or `logmag-ipd`: per-mic spectrogram maps ([`features::compute`]).
    Spectrogram {
        /// `FeatureKind::Paper` or `FeatureKind::LogmagIpd`.
        kind: FeatureKind,
        /// Mics of the recordings.
        mics: usize,
    },
    /// `gcc-phat`: the pooled GCC-PHAT of every mic pair, with per-mic levels when asked.
    Gcc(GccSegments),
    /// `srp-phat`: the pooled GCC-PHAT (no levels) steered to a direction grid.
    Srp(SrpMap),
}

/// Fails unless `layout` has one mic per recorded channel.
fn check_layout_mics(layout: &Layout, mics: usize) -> Result<()> {
    if layout.mics.len() != mics {
        return Err(Error::invalid(
            "data.layout",
            layout.mics.len(),
            &format!("mics in the layout, but the recordings have {mics} channels"),
        ));
    }
    Ok(())
}

/// A copy of `channels` scaled to the original's RMS ([`crate::audio::normalize_rms`]).
fn normalized(channels: &[Vec<f32>]) -> Vec<Vec<f32>> {
    let mut c = channels.to_vec();
    crate::audio::normalize_rms(&mut c);
    c
}

impl Featurizer {
    /// Binds `cfg.kind` to a rig of `mics` mics. `gcc-phat` and `srp-phat` need the layout
    /// (their pairs and lag range) and at least two mics; the error says where the layout is
    /// looked for.
    pub fn new(cfg: &FeatureConfig, mics: usize, layout: Option<&Layout>) -> Result<Self> {
        let kind = cfg.kind;
        if !matches!(kind, FeatureKind::GccPhat | FeatureKind::SrpPhat) {
            return Ok(Featurizer::Spectrogram { kind, mics });
        }
        let l = layout.ok_or_else(|| {
            Error::invalid(
                "features.kind",
                kind.name(),
                "needs the mic layout: none found (data.layout, DIR/meta/layout.json, \
                 DIR/layout.json or DIR/layout.toml)",
            )
        })?;
        check_layout_mics(l, mics)?;
        if mics < 2 {
            return Err(Error::invalid(
                "features.kind",
                kind.name(),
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
        geometry.min_bin = (cfg.gcc_min_hz / fs * crate::features::N_FFT as f64).ceil() as usize;
        if !(0.0..=100.0).contains(&cfg.gcc_transient_margin) {
            return Err(Error::invalid(
                "features.gcc_transient_margin",
                cfg.gcc_transient_margin,
                "must be in [0, 100] (× the bin's median power; 0 = off)",
            ));
        }
        geometry.transient_margin = cfg.gcc_transient_margin as f32;
        if kind == FeatureKind::SrpPhat {
            if !(8..=720).contains(&cfg.azimuths) || !cfg.azimuths.is_multiple_of(8) {
                return Err(Error::invalid(
                    "features.azimuths",
                    cfg.azimuths,
                    "must be a multiple of 8 in 8..=720",
                ));
            }
            let gcc = GccSegments {
                geometry,
                segments: cfg.segments,
                levels: None,
                elevation: None,
            };
            return Ok(Featurizer::Srp(SrpMap::new(
                gcc,
                l,
                cfg.azimuths,
                SPEED_OF_SOUND_M_S,
            )));
        }
        if cfg.level_spectrum && cfg.mic_level_bands == 0 {
            return Err(Error::invalid(
                "features.level_spectrum",
                "true",
                "needs features.mic_level_bands > 0 (it is a mean of the level bands)",
            ));
        }
        if cfg.level_prominence && cfg.mic_level_bands == 0 {
            return Err(Error::invalid(
                "features.level_prominence",
                "true",
                "needs features.mic_level_bands > 0 (it is a mean of the level bands)",
            ));
        }
        let levels = (cfg.mic_level_bands > 0).then(|| MicLevels {
            spectrum: cfg.level_spectrum,
            prominence: cfg.level_prominence,
            ..MicLevels::new(
                mics,
                cfg.mic_level_bands.min(geometry.lags()),
                geometry.min_bin,
                fs,
            )
        });
        if cfg.elevation_onsets && !cfg.elevation_profile {
            return Err(Error::invalid(
                "features.elevation_onsets",
                "true",
                "needs features.elevation_profile = true (it says how that profile is pooled)",
            ));
        }
        let elevation = cfg.elevation_profile.then(|| {
            let mut e =
                ElevationProfile::new(l, &geometry.pairs, geometry.max_lag, fs, SPEED_OF_SOUND_M_S);
            e.onsets = cfg.elevation_onsets;
            e
        });
        Ok(Featurizer::Gcc(GccSegments {
            geometry,
            segments: cfg.segments,
            levels,
            elevation,
        }))
    }

    /// The feature set.
    pub fn kind(&self) -> FeatureKind {
        match self {
            Featurizer::Spectrogram { kind, .. } => *kind,
            Featurizer::Gcc(_) => FeatureKind::GccPhat,
            Featurizer::Srp(_) => FeatureKind::SrpPhat,
        }
    }

    /// Mics of the recordings.
    pub fn mics(&self) -> usize {
        match self {
            Featurizer::Spectrogram { mics, .. } => *mics,
            Featurizer::Gcc(g) => g.geometry.mics,
            Featurizer::Srp(m) => m.gcc.geometry.mics,
        }
    }

    /// The shape of one 1-s clip's map.
    pub fn shape(&self) -> FeatureShape {
        match self {
            Featurizer::Spectrogram { kind, mics } => FeatureShape::new(*mics, *kind, CLIP_SAMPLES),
            Featurizer::Gcc(g) => FeatureShape {
                mics: g.rows(),
                channels: 1,
                bins: g.geometry.lags(),
                frames: g.segments,
            },
            Featurizer::Srp(m) => FeatureShape {
                mics: 1,
                channels: crate::srp::ELEVATIONS_DEG.len(),
                bins: m.azimuths,
                frames: m.gcc.segments,
            },
        }
    }

    /// Trailing rows of the map that are clip-level distance cues: the onset elevation
    /// profile's (`features.elevation_onsets`), else none.
    pub fn distance_rows(&self) -> usize {
        match self {
            Featurizer::Gcc(g) => g.elevation.as_ref().map_or(0, |e| usize::from(e.onsets)),
            _ => 0,
        }
    }

    /// Features of a clip's channels (copied and RMS-normalised first, as the original does).
    pub fn compute(&self, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
        match self {
            Featurizer::Spectrogram { kind, .. } => features::features_of(*kind, channels, stft),
            Featurizer::Gcc(g) => g.compute(&normalized(channels), stft),
            Featurizer::Srp(m) => m.compute(&normalized(channels), stft),
        }
    }

    /// Whether [`Featurizer::permute`] is defined: per-mic maps move with their mic, GCC-PHAT
    /// pairs are re-paired and SRP-PHAT maps turn; the ring of `logmag-ipd` phase differences
    /// is not preserved.
    pub fn supports_symmetry(&self) -> bool {
        self.kind() != FeatureKind::LogmagIpd
    }

    /// The symmetries of `all` this featurizer can apply (an `srp-phat` grid keeps only those
    /// that map its azimuth bins onto bins).
    pub fn usable(&self, all: Vec<Symmetry>) -> Vec<Symmetry> {
        match self {
            Featurizer::Srp(m) => all
                .into_iter()
                .filter(|s| crate::srp::on_grid(s, m.azimuths))
                .collect(),
            _ => all,
        }
    }

    /// The features of the clip whose channels were permuted by `sym` (input channel i is
    /// output channel `perm[i]`), from those of the clip. Identity for unsupported kinds.
    pub fn permute(&self, feat: &[f32], sym: &Symmetry) -> Vec<f32> {
        match self {
            Featurizer::Srp(m) => m.permute(feat, sym),
            Featurizer::Gcc(g) => g.permute(feat, sym),
            Featurizer::Spectrogram { mics, .. } => {
                if !self.supports_symmetry() || sym.perm.len() != *mics {
                    return feat.to_vec();
                }
                let block = feat.len() / (*mics).max(1);
                let mut out = vec![0.0; feat.len()];
                for (i, &p) in sym.perm.iter().enumerate() {
                    out[p * block..(p + 1) * block]
                        .copy_from_slice(&feat[i * block..(i + 1) * block]);
                }
                out
            }
        }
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
        check_layout_mics(l, mics)?;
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
        Some(l) if model.symmetrize && feat.supports_symmetry() && l.mics.len() == feat.mics() => {
            feat.usable(find_symmetries(l))
        }
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    }

    /// Every symmetry of `l` commutes with the featurizer on the clip `x` (features `base`):
    /// features of the permuted clip = the permuted features, to 1e-3.
    fn assert_symmetries_keep(f: &Featurizer, l: &Layout, x: &[Vec<f32>], base: &[f32]) {
        let mut stft = Stft::new();
        for sym in find_symmetries(l) {
            let direct = f.compute(&sym.permute(x), &mut stft);
            let moved = f.permute(base, &sym);
            let err = max_abs_diff(&direct, &moved);
            assert!(err < 1e-3, "{sym:?}: {err}");
        }
    }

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
    fn srp_errors_name_srp_and_its_map_holds_no_levels() {
        let e = Featurizer::new(&cfg(FeatureKind::SrpPhat), 4, None).unwrap_err();
        assert!(e.to_string().contains("srp-phat"), "{e}");
        let l = Layout::square4(0.12, 1.0);
        let c = FeatureConfig {
            mic_level_bands: 12,
            ..cfg(FeatureKind::SrpPhat)
        };
        match Featurizer::new(&c, 4, Some(&l)).unwrap() {
            Featurizer::Srp(m) => assert!(m.gcc.levels.is_none()),
            f => panic!("{f:?}"),
        }
        let f = Featurizer::new(&cfg(FeatureKind::Paper), 4, None).unwrap();
        assert_eq!((f.kind(), f.mics()), (FeatureKind::Paper, 4));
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
        assert_symmetries_keep(&f, &l, &x, &base);
    }

    /// A stretch4-like square rig, `c`'s featurizer on it with its map's shape checked as
    /// pairs + mics + 2 rows, and the error of `c` without level bands (`level_spectrum` kept).
    fn gcc_with_two_rows_more(c: &FeatureConfig) -> (Layout, Featurizer, String) {
        let l = Layout::square4(0.12, 0.95);
        let f = Featurizer::new(c, 4, Some(&l)).unwrap();
        let s = f.shape();
        assert_eq!((s.mics, s.bins, s.frames), (6 + 4 + 1 + 1, 93, 8));
        let no_levels = FeatureConfig {
            mic_level_bands: 0,
            ..c.clone()
        };
        let e = Featurizer::new(&no_levels, 4, Some(&l))
            .unwrap_err()
            .to_string();
        (l, f, e)
    }

    /// The levels' spectral shape and the elevation profile are one more row each (the shape's
    /// 12 bands and the profile's 33 elevations in their first lags), and a symmetry of the
    /// layout leaves both unchanged (a mean over mics, a maximum over every azimuth).
    #[test]
    fn gcc_with_a_level_spectrum_and_an_elevation_profile_has_two_more_rows_that_symmetries_keep() {
        let (l, f, e) = gcc_with_two_rows_more(&FeatureConfig {
            mic_level_bands: 12,
            level_spectrum: true,
            elevation_profile: true,
            ..cfg(FeatureKind::GccPhat)
        });
        let s = f.shape();
        assert!(e.contains("features.level_spectrum"), "{e}");
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..CLIP_SAMPLES)
                    .map(|n| {
                        let burst = if (20_000..21_000).contains(&(n + 3 * m)) {
                            1.0
                        } else {
                            0.1
                        };
                        burst * ((((n + 3 * m) * 7919 % 997) as f32 / 997.0) - 0.5)
                    })
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let base = f.compute(&x, &mut stft);
        let row = s.bins * s.frames;
        let shape = &base[10 * row..11 * row];
        assert!(shape[..12 * s.frames].iter().any(|v| v.abs() > 0.01));
        assert!(shape[12 * s.frames..].iter().all(|v| *v == 0.0));
        let profile = &base[11 * row..];
        let n_el = sneak_doa::elevation::PROFILE_ELEVATIONS_DEG.len();
        assert!(
            profile[..n_el * s.frames]
                .iter()
                .all(|v| v.is_finite() && v.abs() <= 1.0 + 1e-4)
        );
        assert!(profile[..n_el * s.frames].iter().any(|v| *v > 0.1));
        assert!(profile[n_el * s.frames..].iter().all(|v| *v == 0.0));
        assert_symmetries_keep(&f, &l, &x, &base);
    }

    /// The transients' prominence is one more row after the spectrum's, positive where the
    /// clip's burst is, kept by the layout's symmetries; without level bands it is refused.
    #[test]
    fn gcc_with_a_level_prominence_has_one_more_row_that_symmetries_keep() {
        let c = FeatureConfig {
            mic_level_bands: 12,
            level_spectrum: true,
            level_prominence: true,
            ..cfg(FeatureKind::GccPhat)
        };
        let (l, f, _) = gcc_with_two_rows_more(&c);
        let s = f.shape();
        let (_, _, e) = gcc_with_two_rows_more(&FeatureConfig {
            level_spectrum: false,
            elevation_profile: true,
            ..c
        });
        assert!(e.contains("features.level_prominence"), "{e}");
        // A burst in the clip's second eighth over steady white noise (xorshift, per mic).
        let x: Vec<Vec<f32>> = (0..4u64)
            .map(|m| {
                let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ (m + 1);
                (0..CLIP_SAMPLES)
                    .map(|n| {
                        state ^= state << 13;
                        state ^= state >> 7;
                        state ^= state << 17;
                        let u = (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5;
                        u * if (6_000..7_000).contains(&n) {
                            10.0
                        } else {
                            1.0
                        }
                    })
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let base = f.compute(&x, &mut stft);
        let row = s.bins * s.frames;
        let prominence = &base[11 * row..];
        let at = |b: usize, seg: usize| prominence[b * s.frames + seg];
        // Over steady noise a band of few bins rises over 4× its median now and then (a few
        // tenths of a bel); the burst rises 2 bels.
        for b in 0..12 {
            assert!(at(b, 1) > 1.5, "band {b}: {prominence:?}");
            assert!(
                (0..8).filter(|&g| g != 1).all(|g| at(b, g) < 0.5),
                "band {b}"
            );
        }
        assert!(prominence[12 * s.frames..].iter().all(|v| *v == 0.0));
        assert_symmetries_keep(&f, &l, &x, &base);
    }

    /// The onset profile is one profile per clip: the same standardised values in every
    /// segment, bounded, kept by the layout's symmetries; asking for it without the profile is
    /// an error that names the key.
    #[test]
    fn the_onset_elevation_profile_is_one_standardised_profile_per_clip() {
        let l = Layout::square4(0.12, 0.95);
        let c = FeatureConfig {
            elevation_profile: true,
            elevation_onsets: true,
            ..cfg(FeatureKind::GccPhat)
        };
        let f = Featurizer::new(&c, 4, Some(&l)).unwrap();
        let s = f.shape();
        assert_eq!((s.mics, s.bins, s.frames), (6 + 1, 93, 8));
        let off = FeatureConfig {
            elevation_profile: false,
            ..c.clone()
        };
        let e = Featurizer::new(&off, 4, Some(&l)).unwrap_err().to_string();
        assert!(e.contains("features.elevation_onsets"), "{e}");
        let x: Vec<Vec<f32>> = (0..4)
            .map(|m| {
                (0..CLIP_SAMPLES)
                    .map(|n| {
                        let k = n + 3 * m;
                        let burst = if (20_000..21_000).contains(&k) {
                            1.0
                        } else {
                            0.02
                        };
                        burst * (((k * 7919 % 997) as f32 / 997.0) - 0.5)
                    })
                    .collect()
            })
            .collect();
        let mut stft = Stft::new();
        let base = f.compute(&x, &mut stft);
        let row = s.bins * s.frames;
        let profile = &base[6 * row..];
        let n_el = sneak_doa::elevation::PROFILE_ELEVATIONS_DEG.len();
        let clamp = sneak_doa::elevation::PROFILE_CLAMP;
        for e in 0..n_el {
            let v = &profile[e * s.frames..(e + 1) * s.frames];
            assert!(v.iter().all(|&x| x == v[0] && x.abs() <= clamp), "{v:?}");
        }
        // Standardised: the burst's peak stands out by more than one standard deviation.
        let first: Vec<f32> = (0..n_el).map(|e| profile[e * s.frames]).collect();
        let peak = first.iter().copied().fold(f32::MIN, f32::max);
        assert!(peak > 1.0, "{first:?}");
        assert_symmetries_keep(&f, &l, &x, &base);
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
