//! [`ClipSet`]: one split side made ready for batching (background profiles, augmentation,
//! layout symmetries, a feature cache), and the [`Item`]s it prepares.

use super::profile::mean_into;
use super::{AugBank, CLIP_SAMPLES, Clip, ClipStore, profile_of_recording};
use crate::audio;
use crate::config::DataConfig;
use crate::error::{Error, Result};
use crate::features::{FeatureShape, Stft};
use crate::featurizer::Featurizer;
use crate::seeds;
use crate::symmetry::Symmetry;
use rand::RngExt;
use rayon::prelude::*;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex};

/// A split side made ready for batching: profiles computed, augmentation loaded, feature cache.
pub struct ClipSet {
    /// Where the clips' audio is.
    pub store: ClipStore,
    /// The clips.
    pub clips: Vec<Clip>,
    /// The features, bound to the rig.
    pub featurizer: Featurizer,
    /// Layout symmetries drawn for augmentation (empty: none; training side only).
    pub symmetries: Vec<Symmetry>,
    /// Symmetries predictions on this set are averaged over (`model.symmetrize`; empty: none).
    pub tta: Vec<Symmetry>,
    /// Per-clip feature shape.
    pub shape: FeatureShape,
    /// Background profile per `emptycond` key.
    pub profiles: HashMap<String, Arc<Vec<f32>>>,
    /// Augmentation (training side only).
    pub aug: Option<Arc<AugBank>>,
    /// Augmentation probability and weight.
    pub aug_prob: f32,
    /// Augmentation mixing weight.
    pub aug_w: f32,
    /// One fixed background per clip ([`ClipSet::with_background`]).
    background: Option<Background>,
    cache: Mutex<FeatureCache>,
    cache_budget: usize,
}

/// Empty-room recordings every clip of a set is heard against, one excerpt per clip.
struct Background {
    bank: Arc<AugBank>,
    w: f32,
    seed: u64,
}

/// One clip's feature map (or a background profile), shared.
type Features = Arc<Vec<f32>>;
/// Feature maps by clip index, and the bytes they hold.
type FeatureCache = (HashMap<usize, Features>, usize);

/// One prepared example.
#[derive(Clone, Debug)]
pub struct Item {
    /// Features `[mic][ch][bin][frame]`.
    pub spec: Arc<Vec<f32>>,
    /// Background profile, same layout.
    pub profile: Arc<Vec<f32>>,
    /// Index into the set's clips.
    pub index: usize,
    /// The angle label (rad, [0, 2π)), mapped by the symmetry the item was augmented with.
    pub theta: f32,
}
impl ClipSet {
    /// Prepares `clips` (one split side). `augment` loads `empty_aug.csv` when `cfg.empty_aug`.
    pub fn new(
        cfg: &DataConfig,
        clips: Vec<Clip>,
        featurizer: &Featurizer,
        symmetries: Vec<Symmetry>,
        augment: bool,
    ) -> Result<ClipSet> {
        let mics = featurizer.mics();
        let shape = featurizer.shape();
        let store = ClipStore::open(&cfg.data_dir)?;
        let empty_dir = cfg.empty_dir();
        let mut keys: Vec<String> = clips.iter().map(|c| c.emptycond.clone()).collect();
        keys.sort();
        keys.dedup();
        let mut sorted_paths: Vec<&str> = clips.iter().map(|c| c.path.as_str()).collect();
        sorted_paths.sort();
        let n_clips = ((cfg.profile_seconds * 4.0 / cfg.subsample_empty as f32) as usize).max(1);
        let mut profiles = HashMap::new();
        for key in keys {
            let prof = if key.contains("emptycond") {
                let p = empty_dir.join(format!("{key}.wav"));
                let a = audio::read_wav(&p)?;
                if a.n_channels() != mics {
                    return Err(Error::WavShape {
                        path: p,
                        what: format!("{} channels, the dataset has {mics}", a.n_channels()),
                    });
                }
                let n = a.len() / CLIP_SAMPLES;
                if n == 0 {
                    return Err(Error::WavShape {
                        path: p,
                        what: "shorter than 1 s".into(),
                    });
                }
                profile_of_recording(&a, n, featurizer)
            } else {
                let chosen: Vec<&str> = sorted_paths
                    .iter()
                    .filter(|p| !key.is_empty() && p.contains(key.as_str()))
                    .take(n_clips)
                    .copied()
                    .collect();
                if chosen.is_empty() {
                    return Err(Error::Empty(format!(
                        "emptycond key {key:?}: no `emptycond` in the name and no clip of this split contains it, so no background profile"
                    )));
                }
                let maps = chosen
                    .par_iter()
                    .map_init(Stft::new, |stft, p| {
                        Ok(featurizer.compute(&store.read(p)?.channels, stft))
                    })
                    .collect::<Result<Vec<_>>>()?;
                let mut acc = vec![0.0; shape.len()];
                for m in &maps {
                    mean_into(&mut acc, m, maps.len());
                }
                acc
            };
            profiles.insert(key, Arc::new(prof));
        }
        let aug = if augment && cfg.empty_aug && cfg.empty_aug_prob > 0.0 {
            let b = AugBank::load(&empty_dir, featurizer)?;
            if b.is_none() {
                eprintln!(
                    "note: {} has no empty_aug.csv; empty-room augmentation is off",
                    empty_dir.display()
                );
            }
            b.map(Arc::new)
        } else {
            None
        };
        Ok(ClipSet {
            store,
            clips,
            featurizer: featurizer.clone(),
            symmetries: if augment { symmetries } else { Vec::new() },
            tta: Vec::new(),
            shape,
            profiles,
            aug,
            aug_prob: cfg.empty_aug_prob,
            aug_w: cfg.empty_w,
            background: None,
            cache: Mutex::new((HashMap::new(), 0)),
            cache_budget: cfg.cache_mb * 1024 * 1024,
        })
    }

    /// A set of clips whose features were computed as they were rendered (streaming): every
    /// feature map stays in memory, no audio is read. `features[i]` belongs to `clips[i]`;
    /// `profiles` must hold every clip's `emptycond` key. `symmetries` as in [`ClipSet::new`]
    /// (empty for a held-out side).
    pub fn from_features(
        clips: Vec<Clip>,
        features: Vec<Arc<Vec<f32>>>,
        profiles: HashMap<String, Arc<Vec<f32>>>,
        featurizer: &Featurizer,
        symmetries: Vec<Symmetry>,
    ) -> Result<ClipSet> {
        let shape = featurizer.shape();
        if features.len() != clips.len() || features.iter().any(|f| f.len() != shape.len()) {
            return Err(Error::Internal(format!(
                "{} feature maps for {} clips (each must hold {} values)",
                features.len(),
                clips.len(),
                shape.len()
            )));
        }
        if let Some(c) = clips.iter().find(|c| !profiles.contains_key(&c.emptycond)) {
            return Err(Error::Empty(format!(
                "clip {}: no background profile for its key {:?}",
                c.path, c.emptycond
            )));
        }
        let bytes = features.iter().map(|f| f.len() * 4).sum();
        let cache = features.into_iter().enumerate().collect();
        Ok(ClipSet {
            store: ClipStore::Streamed,
            clips,
            featurizer: featurizer.clone(),
            symmetries,
            tta: Vec::new(),
            shape,
            profiles,
            aug: None,
            aug_prob: 0.0,
            aug_w: 0.0,
            background: None,
            cache: Mutex::new((cache, bytes)),
            cache_budget: bytes,
        })
    }

    /// The set with every clip mixed with one excerpt of `bank` at weight `w`, drawn once per
    /// clip from `seed` (fine-tuning's rehearsal clips heard in the target's background).
    pub fn with_background(mut self, bank: Arc<AugBank>, w: f32, seed: u64) -> Self {
        self.background = Some(Background { bank, w, seed });
        self
    }

    /// The set with predictions averaged over `tta` (see [`ClipSet::tta`]).
    pub fn with_tta(mut self, tta: Vec<Symmetry>) -> Self {
        self.tta = tta;
        self
    }

    /// Number of clips.
    pub fn len(&self) -> usize {
        self.clips.len()
    }
    /// True when there are no clips.
    pub fn is_empty(&self) -> bool {
        self.clips.is_empty()
    }

    /// n_empty / n_person of these clips.
    pub fn empty_person_ratio(&self) -> f32 {
        let p = self.clips.iter().filter(|c| c.person).count();
        if p == 0 {
            1.0
        } else {
            (self.clips.len() - p) as f32 / p as f32
        }
    }

    /// Prepares clip `i`. `aug_seed` (training) draws the augmentation decision and the
    /// empty excerpt from a ChaCha8 stream seeded by it, and the layout symmetry from a second
    /// one, so results do not depend on threads.
    pub fn item(&self, i: usize, aug_seed: Option<u64>, stft: &mut Stft) -> Result<Item> {
        let clip = &self.clips[i];
        let (spec, profile) = self.features(i, aug_seed, stft)?;
        let mut item = Item {
            spec,
            profile,
            index: i,
            theta: clip.theta,
        };
        if let (Some(seed), false) = (aug_seed, self.symmetries.is_empty()) {
            // A stream of its own: switching symmetries on leaves the empty-room draws as they were.
            let mut rng = sneak_seed::rng(seed, seeds::SYMMETRY, &[]);
            let sym = &self.symmetries[rng.random_range(0..self.symmetries.len())];
            if !sym.is_identity() {
                item.spec = Arc::new(self.featurizer.permute(&item.spec, sym));
                item.profile = Arc::new(self.featurizer.permute(&item.profile, sym));
                if clip.person {
                    let t = sym.transform.map_azimuth(f64::from(clip.theta));
                    item.theta = (t.rem_euclid(std::f64::consts::TAU) as f32)
                        .min(std::f32::consts::TAU.next_down());
                }
            }
        }
        Ok(item)
    }

    /// Clip `i`'s (features, background profile), with empty-room augmentation when drawn, or
    /// with its one fixed background ([`ClipSet::with_background`]).
    fn features(
        &self,
        i: usize,
        aug_seed: Option<u64>,
        stft: &mut Stft,
    ) -> Result<(Features, Features)> {
        let clip = &self.clips[i];
        let room_profile = self
            .profiles
            .get(&clip.emptycond)
            .cloned()
            .ok_or_else(|| Error::Empty(format!("no profile for key {:?}", clip.emptycond)))?;
        if let (Some(seed), Some(bank)) = (aug_seed, self.aug.as_ref()) {
            let mut rng = sneak_seed::rng(seed, seeds::EMPTY_MIX, &[]);
            if rng.random::<f32>() < self.aug_prob {
                let (spec, profile) =
                    self.mixed(i, bank, &mut rng, self.aug_w, &room_profile, stft)?;
                return Ok((Arc::new(spec), profile));
            }
        }
        if let Some(bg) = &self.background {
            // One excerpt per clip, drawn once from the clip's own stream: the mixed features
            // are cached like any clip's, so rehearsal costs what plain clips cost.
            let mut rng = sneak_seed::rng(bg.seed, seeds::BACKGROUND, &[i as u64]);
            let cached = self.cached(i)?;
            let (spec, profile) = match cached {
                Some(spec) => {
                    let j = rng.random_range(0..bg.bank.files.len());
                    (spec, mix(&room_profile, &bg.bank.profiles[j], bg.w))
                }
                None => {
                    let (spec, profile) =
                        self.mixed(i, &bg.bank, &mut rng, bg.w, &room_profile, stft)?;
                    (self.keep(i, spec)?, profile)
                }
            };
            return Ok((spec, profile));
        }
        if let Some(s) = self.cached(i)? {
            return Ok((s, room_profile));
        }
        let a = self.store.read(&clip.path)?;
        if a.n_channels() != self.featurizer.mics() {
            return Err(Error::WavShape {
                path: self.store.locate(&clip.path)?.0,
                what: format!(
                    "{} channels, the dataset has {}",
                    a.n_channels(),
                    self.featurizer.mics()
                ),
            });
        }
        let spec = self.keep(i, self.featurizer.compute(&a.channels, stft))?;
        Ok((spec, room_profile))
    }

    /// Clip `i` mixed with an excerpt of `bank` at weight `w` (`(1 − w)·clip + w·empty`, both
    /// at RMS 0.02, as the original's augmentation), the file and start drawn from `rng`; and
    /// its profile mixed alike.
    fn mixed(
        &self,
        i: usize,
        bank: &AugBank,
        rng: &mut rand_chacha::ChaCha8Rng,
        w: f32,
        room_profile: &[f32],
        stft: &mut Stft,
    ) -> Result<(Vec<f32>, Features)> {
        let j = rng.random_range(0..bank.files.len());
        let (path, len) = &bank.files[j];
        let s = rng.random_range(20..len.saturating_sub(2).max(21));
        let mut e = audio::read_wav_range(path, s * CLIP_SAMPLES, Some(CLIP_SAMPLES))?
            .window(0, CLIP_SAMPLES);
        let mut a = self.store.read(&self.clips[i].path)?;
        audio::normalize_rms(&mut a.channels);
        audio::normalize_rms(&mut e.channels);
        for (ca, ce) in a.channels.iter_mut().zip(&e.channels) {
            for (x, y) in ca.iter_mut().zip(ce) {
                *x = (1.0 - w) * *x + w * y;
            }
        }
        let spec = self.featurizer.compute(&a.channels, stft);
        Ok((spec, mix(room_profile, &bank.profiles[j], w)))
    }

    /// Clip `i`'s cached features, if any.
    fn cached(&self, i: usize) -> Result<Option<Features>> {
        Ok(self
            .cache
            .lock()
            .map_err(|_| Error::Poisoned("feature cache"))?
            .0
            .get(&i)
            .cloned())
    }

    /// Caches clip `i`'s features while the budget allows; returns them shared.
    fn keep(&self, i: usize, spec: Vec<f32>) -> Result<Features> {
        let spec = Arc::new(spec);
        let mut g = self
            .cache
            .lock()
            .map_err(|_| Error::Poisoned("feature cache"))?;
        let bytes = spec.len() * 4;
        if g.1 + bytes <= self.cache_budget {
            g.1 += bytes;
            g.0.insert(i, spec.clone());
        }
        Ok(spec)
    }

    /// Bucket counts, for reports.
    pub fn bucket_counts(&self) -> BTreeMap<String, usize> {
        let mut m = BTreeMap::new();
        for c in &self.clips {
            *m.entry(c.meta.bucket()).or_insert(0) += 1;
        }
        m
    }
}

/// `(1 − w)·room + w·empty`, element-wise: a background profile mixed as its clip was.
fn mix(room: &[f32], empty: &[f32], w: f32) -> Features {
    Arc::new(
        room.iter()
            .zip(empty)
            .map(|(r, b)| (1.0 - w) * r + w * b)
            .collect(),
    )
}
