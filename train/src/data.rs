//! The Robot Kidnapper dataset layout: reader, split, background profiles, augmentation and a
//! deterministic, parallel batch loader.
//!
//! Semantics follow the original `dataset.py` / `data_utils.py` (see `docs/train.md`):
//! * `DIR/data.csv` columns `path, person, centerpoint_x, depth, emptycond, classes`; audio in
//!   `DIR/<path>/audio.wav`. `path` is `date_room_participant_{still|sneaky|normal|loud}_{static|dynamic}_take_idx`
//!   (7 fields) or `date_room_empty_{static|dynamic}_take_idx` (6 fields).
//! * Leave-rooms-out split by the `room` field (exact match; the original's substring test
//!   gives the same split on the recorded rooms). Per side: persons `[::subsample]` and empties
//!   `[::subsample_empty]` in csv order; pos_weight = n_empty / n_person computed *before*
//!   dropping `still`; persons then empties; then `still` clips dropped.
//! * Background profile per `emptycond` key: if the key contains `emptycond`, the mean feature
//!   map of the 1-s chunks (each RMS-normalised) of `EMPTY/<key>.wav`; otherwise the mean over
//!   the first `profile_seconds·4/subsample_empty` (80) lexicographically sorted clips of the
//!   same split whose path contains the key.
//! * Empty-room augmentation (training only): with probability p a random `empty_aug.csv` file,
//!   a start second uniform in [20, length − 2), clip' = n((1−w)·n(clip) + w·n(empty)) and profile'
//!   = (1−w)·room profile + w·file profile (mean of its first 20 one-second chunks). Unlike the
//!   original, the mix goes into a fresh buffer, so the cached room profile never drifts.

use crate::audio::{self, Audio, SAMPLE_RATE};
use crate::config::DataConfig;
use crate::error::{Error, Result};
use crate::features::{FeatureShape, Stft};
use crate::featurizer::Featurizer;
use crate::symmetry::Symmetry;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Samples per clip (1.0 s at 44.1 kHz).
pub const CLIP_SAMPLES: usize = 44_100;
/// Panorama width of `centerpoint_x`: 1440 px = 360°.
pub const PANO_WIDTH: f32 = 1440.0;

/// Movement class, the 4th field of a person path (or `Empty`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Movement {
    /// Standing still.
    Still,
    /// Quiet walking.
    Sneaky,
    /// Normal walking.
    Normal,
    /// Loud walking.
    Loud,
    /// Empty room.
    Empty,
}

impl Movement {
    /// The path spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Movement::Still => "still",
            Movement::Sneaky => "sneaky",
            Movement::Normal => "normal",
            Movement::Loud => "loud",
            Movement::Empty => "empty",
        }
    }
}

/// Fields parsed from a sample `path`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PathMeta {
    /// Recording date.
    pub date: String,
    /// Room (hyphenated, e.g. `cherry-320`).
    pub room: String,
    /// Participant (None for empty clips).
    pub participant: Option<String>,
    /// Movement class.
    pub movement: Movement,
    /// True for `static` robot, false for `dynamic`.
    pub robot_static: bool,
    /// Take.
    pub take: String,
    /// Time index.
    pub idx: String,
}

impl PathMeta {
    /// The evaluation bucket: `{move}_{robot}` or `empty_{robot}`.
    pub fn bucket(&self) -> String {
        format!(
            "{}_{}",
            self.movement.as_str(),
            if self.robot_static {
                "static"
            } else {
                "dynamic"
            }
        )
    }
}

/// Parses `date_room_participant_move_robot_take_idx` (7) or `date_room_empty_robot_take_idx` (6).
pub fn parse_path(path: &str) -> std::result::Result<PathMeta, String> {
    let f: Vec<&str> = path.trim_end_matches('/').split('_').collect();
    let robot = |s: &str| match s {
        "static" => Ok(true),
        "dynamic" => Ok(false),
        o => Err(format!(
            "robot field {o:?} is neither `static` nor `dynamic`"
        )),
    };
    match f.len() {
        7 => {
            let movement = match f[3] {
                "still" => Movement::Still,
                "sneaky" => Movement::Sneaky,
                "normal" => Movement::Normal,
                "loud" => Movement::Loud,
                o => {
                    return Err(format!(
                        "movement field {o:?} is not still|sneaky|normal|loud"
                    ));
                }
            };
            Ok(PathMeta {
                date: f[0].into(),
                room: f[1].into(),
                participant: Some(f[2].into()),
                movement,
                robot_static: robot(f[4])?,
                take: f[5].into(),
                idx: f[6].into(),
            })
        }
        6 => {
            if f[2] != "empty" {
                return Err(format!(
                    "6-field path must have `empty` as 3rd field, found {:?}",
                    f[2]
                ));
            }
            Ok(PathMeta {
                date: f[0].into(),
                room: f[1].into(),
                participant: None,
                movement: Movement::Empty,
                robot_static: robot(f[3])?,
                take: f[4].into(),
                idx: f[5].into(),
            })
        }
        n => Err(format!(
            "expected 7 (person) or 6 (empty) `_`-separated fields, found {n}"
        )),
    }
}

/// One labelled clip (a `data.csv` row).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clip {
    /// The `path` column (folder under the dataset root).
    pub path: String,
    /// Parsed path fields.
    pub meta: PathMeta,
    /// Person present.
    pub person: bool,
    /// Azimuth, radians in [0, 2π), counter-clockwise from robot forward (0 for empties).
    pub theta: f32,
    /// Raw `centerpoint_x`, pixels of a 1440-px panorama.
    pub centerpoint_x: f32,
    /// Raw depth, metres, −1 = unknown.
    pub depth: f32,
    /// Near/far label: 1 far (depth ≥ threshold), 0 near, −1 masked.
    pub far: f32,
    /// The `emptycond` key.
    pub emptycond: String,
    /// The `classes` column.
    pub class: f32,
}

/// Reads `DIR/data.csv`.
pub fn read_csv(data_dir: &Path, depth_threshold: f32) -> Result<Vec<Clip>> {
    let path = data_dir.join("data.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(|source| Error::Csv {
        path: path.clone(),
        source,
    })?;
    let headers = rdr
        .headers()
        .map_err(|source| Error::Csv {
            path: path.clone(),
            source,
        })?
        .clone();
    let col = |name: &str| -> Result<usize> {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| Error::Field {
                path: path.clone(),
                row: 0,
                field: name.into(),
                value: String::new(),
                why: "column missing from the header".into(),
            })
    };
    let (cp, cperson, cx, cd, ce) = (
        col("path")?,
        col("person")?,
        col("centerpoint_x")?,
        col("depth")?,
        col("emptycond")?,
    );
    let cc = col("classes").ok();
    let mut out = Vec::new();
    for (r, rec) in rdr.records().enumerate() {
        let row = r + 1;
        let rec = rec.map_err(|source| Error::Csv {
            path: path.clone(),
            source,
        })?;
        let get = |c: usize| rec.get(c).unwrap_or("").trim().to_string();
        let bad = |field: &str, value: String, why: String| Error::Field {
            path: path.clone(),
            row,
            field: field.into(),
            value,
            why,
        };
        // A label must be a finite number: `nan`, `inf` and values beyond f32 (`1e39`) parse
        // as floats but would reach the losses as NaN.
        let num = |c: usize, field: &str| -> Result<f32> {
            let v = get(c);
            match v.parse::<f32>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => Err(bad(field, v.clone(), format!("{x} is not a finite number"))),
                Err(e) => Err(bad(field, v.clone(), e.to_string())),
            }
        };
        let p = get(cp);
        let meta = parse_path(&p).map_err(|why| bad("path", p.clone(), why))?;
        let person = match num(cperson, "person")? {
            v if v == 0.0 => false,
            v if v == 1.0 => true,
            v => return Err(bad("person", v.to_string(), "must be 0 or 1".into())),
        };
        let x = if person {
            num(cx, "centerpoint_x")?
        } else {
            num(cx, "centerpoint_x").unwrap_or(1800.0)
        };
        let depth = if person {
            num(cd, "depth")?
        } else {
            num(cd, "depth").unwrap_or(-1.0)
        };
        let class = match cc {
            Some(c) if !get(c).is_empty() => num(c, "classes")?,
            _ => 0.0,
        };
        let theta = if person {
            let t = (2.0 * std::f32::consts::PI * x / PANO_WIDTH)
                .rem_euclid(2.0 * std::f32::consts::PI);
            if t.is_finite() {
                t
            } else {
                // A finite but huge x (beyond ~5e37) overflows 2πx to inf in f32, and the
                // wrapped angle to NaN: wrap in f64 instead.
                let tau = std::f64::consts::TAU;
                ((tau * f64::from(x) / f64::from(PANO_WIDTH)).rem_euclid(tau) as f32)
                    .min(std::f32::consts::TAU.next_down())
            }
        } else {
            0.0
        };
        let far = if !person || depth < 0.0 {
            -1.0
        } else if depth >= depth_threshold {
            1.0
        } else {
            0.0
        };
        out.push(Clip {
            path: p,
            meta,
            person,
            theta,
            centerpoint_x: x,
            depth,
            far,
            emptycond: get(ce),
            class,
        });
    }
    if out.is_empty() {
        return Err(Error::Empty(format!("{}: no data rows", path.display())));
    }
    Ok(out)
}

/// Rooms present, sorted.
pub fn rooms(clips: &[Clip]) -> Vec<String> {
    let mut r: Vec<String> = clips.iter().map(|c| c.meta.room.clone()).collect();
    r.sort();
    r.dedup();
    r
}

/// One side of a split after subsampling and filtering.
#[derive(Clone, Debug, Default)]
pub struct SplitSide {
    /// The clips: persons then empties.
    pub clips: Vec<Clip>,
    /// n_empty / n_person before `still` clips are dropped (the original's `cls_posw`).
    pub pos_weight: f32,
}

/// Subsamples and filters one side, in the original's order.
pub fn prepare_side(rows: Vec<Clip>, cfg: &DataConfig) -> SplitSide {
    let (persons, empties): (Vec<Clip>, Vec<Clip>) = rows
        .into_iter()
        .partition(|c| c.meta.movement != Movement::Empty);
    let persons: Vec<Clip> = persons.into_iter().step_by(cfg.subsample.max(1)).collect();
    let empties: Vec<Clip> = empties
        .into_iter()
        .step_by(cfg.subsample_empty.max(1))
        .collect();
    let pos_weight = if persons.is_empty() {
        1.0
    } else {
        empties.len() as f32 / persons.len() as f32
    };
    let mut clips = persons;
    clips.extend(empties);
    if cfg.drop_still {
        clips.retain(|c| c.meta.movement != Movement::Still);
    }
    SplitSide { clips, pos_weight }
}

/// Leave-rooms-out split: (train, test). Errors when a test room is absent.
pub fn split(rows: Vec<Clip>, cfg: &DataConfig) -> Result<(SplitSide, SplitSide)> {
    let all = rooms(&rows);
    for r in &cfg.test_rooms {
        if !all.contains(r) {
            return Err(Error::invalid(
                "test_room",
                r,
                &format!("not a room of the dataset (rooms: {})", all.join(", ")),
            ));
        }
    }
    let (test, train): (Vec<Clip>, Vec<Clip>) = rows
        .into_iter()
        .partition(|c| cfg.test_rooms.contains(&c.meta.room));
    Ok((prepare_side(train, cfg), prepare_side(test, cfg)))
}

/// Reads one clip's audio, `DIR/<path>/audio.wav`, padded or cut to [`CLIP_SAMPLES`].
pub fn read_clip(data_dir: &Path, clip_path: &str) -> Result<Audio> {
    let p = data_dir.join(clip_path).join("audio.wav");
    let a = audio::read_wav_range(&p, 0, Some(CLIP_SAMPLES))?;
    if a.sample_rate != SAMPLE_RATE {
        return Err(Error::WavShape {
            path: p,
            what: format!("sample rate {} Hz, expected {SAMPLE_RATE}", a.sample_rate),
        });
    }
    Ok(a.window(0, CLIP_SAMPLES))
}

fn mean_into(acc: &mut [f32], v: &[f32], n: usize) {
    let k = 1.0 / n as f32;
    for (a, b) in acc.iter_mut().zip(v) {
        *a += b * k;
    }
}

/// Mean feature map of consecutive 1-s chunks `[0, n_chunks)` of a recording, each RMS-normalised.
pub fn profile_of_recording(a: &Audio, n_chunks: usize, feat: &Featurizer) -> Vec<f32> {
    let n = n_chunks.max(1);
    let chunks: Vec<Vec<f32>> = (0..n)
        .into_par_iter()
        .map_init(Stft::new, |stft, i| {
            feat.compute(&a.window(i * CLIP_SAMPLES, CLIP_SAMPLES).channels, stft)
        })
        .collect();
    let mut acc = vec![0.0; chunks[0].len()];
    for c in &chunks {
        mean_into(&mut acc, c, n);
    }
    acc
}

/// The long empty recordings used for augmentation (`EMPTY/empty_aug.csv`).
pub struct AugBank {
    /// (wav path, length in whole seconds).
    pub files: Vec<(PathBuf, usize)>,
    /// Each file's profile: mean over its first 20 one-second chunks.
    pub profiles: Vec<Arc<Vec<f32>>>,
}

impl AugBank {
    /// Reads `empty_aug.csv` and computes the file profiles. `Ok(None)` when the csv is absent.
    pub fn load(empty_dir: &Path, feat: &Featurizer) -> Result<Option<AugBank>> {
        let mics = feat.mics;
        let path = empty_dir.join("empty_aug.csv");
        if !path.is_file() {
            return Ok(None);
        }
        let mut rdr = csv::Reader::from_path(&path).map_err(|source| Error::Csv {
            path: path.clone(),
            source,
        })?;
        let mut files = Vec::new();
        for (r, rec) in rdr.deserialize::<HashMap<String, String>>().enumerate() {
            let rec = rec.map_err(|source| Error::Csv {
                path: path.clone(),
                source,
            })?;
            let bad = |f: &str, v: &str, why: &str| Error::Field {
                path: path.clone(),
                row: r + 1,
                field: f.into(),
                value: v.into(),
                why: why.into(),
            };
            let p = rec
                .get("path")
                .ok_or_else(|| bad("path", "", "column missing"))?;
            let l = rec
                .get("length")
                .ok_or_else(|| bad("length", "", "column missing"))?;
            let len: f64 = l
                .trim()
                .parse()
                .map_err(|_| bad("length", l, "not a number"))?;
            if len < 23.0 {
                return Err(bad(
                    "length",
                    l,
                    "augmentation files need >= 23 s (20 s profile + a clip + 1 s)",
                ));
            }
            let wav = empty_dir.join(p.trim());
            let (ch, _, _) = audio::wav_info(&wav)?;
            if ch != mics {
                return Err(Error::WavShape {
                    path: wav,
                    what: format!("{ch} channels, the dataset has {mics}"),
                });
            }
            files.push((wav, len.floor() as usize));
        }
        if files.is_empty() {
            return Ok(None);
        }
        let profiles = files
            .iter()
            .map(|(p, _)| {
                let a = audio::read_wav_range(p, 0, Some(20 * CLIP_SAMPLES))?;
                Ok(Arc::new(profile_of_recording(&a, 20, feat)))
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Some(AugBank { files, profiles }))
    }
}

/// A split side made ready for batching: profiles computed, augmentation loaded, feature cache.
pub struct ClipSet {
    /// Dataset root.
    pub data_dir: PathBuf,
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
    cache: Mutex<(HashMap<usize, Arc<Vec<f32>>>, usize)>,
    cache_budget: usize,
}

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

/// Number of mics of a dataset: the channel count of the first clip's WAV.
pub fn dataset_mics(data_dir: &Path, clips: &[Clip]) -> Result<usize> {
    let c = clips
        .first()
        .ok_or_else(|| Error::Empty("no clips".into()))?;
    let p = data_dir.join(&c.path).join("audio.wav");
    Ok(audio::wav_info(&p)?.0)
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
        let mics = featurizer.mics;
        let shape = featurizer.shape();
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
                        Ok(featurizer.compute(&read_clip(&cfg.data_dir, p)?.channels, stft))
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
            data_dir: cfg.data_dir.clone(),
            clips,
            featurizer: featurizer.clone(),
            symmetries: if augment { symmetries } else { Vec::new() },
            tta: Vec::new(),
            shape,
            profiles,
            aug,
            aug_prob: cfg.empty_aug_prob,
            aug_w: cfg.empty_w,
            cache: Mutex::new((HashMap::new(), 0)),
            cache_budget: cfg.cache_mb * 1024 * 1024,
        })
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
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5A4D_4D45_5452_5953);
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

    /// Clip `i`'s (features, background profile), with empty-room augmentation when drawn.
    fn features(
        &self,
        i: usize,
        aug_seed: Option<u64>,
        stft: &mut Stft,
    ) -> Result<(Arc<Vec<f32>>, Arc<Vec<f32>>)> {
        let clip = &self.clips[i];
        let room_profile = self
            .profiles
            .get(&clip.emptycond)
            .cloned()
            .ok_or_else(|| Error::Empty(format!("no profile for key {:?}", clip.emptycond)))?;
        if let (Some(seed), Some(bank)) = (aug_seed, self.aug.as_ref()) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            if rng.random::<f32>() < self.aug_prob {
                let j = rng.random_range(0..bank.files.len());
                let (path, len) = &bank.files[j];
                let s = rng.random_range(20..len.saturating_sub(2).max(21));
                let mut e = audio::read_wav_range(path, s * CLIP_SAMPLES, Some(CLIP_SAMPLES))?
                    .window(0, CLIP_SAMPLES);
                let mut a = read_clip(&self.data_dir, &clip.path)?;
                audio::normalize_rms(&mut a.channels);
                audio::normalize_rms(&mut e.channels);
                let w = self.aug_w;
                for (ca, ce) in a.channels.iter_mut().zip(&e.channels) {
                    for (x, y) in ca.iter_mut().zip(ce) {
                        *x = (1.0 - w) * *x + w * y;
                    }
                }
                let spec = self.featurizer.compute(&a.channels, stft);
                let bp = &bank.profiles[j];
                let profile: Vec<f32> = room_profile
                    .iter()
                    .zip(bp.iter())
                    .map(|(r, b)| (1.0 - w) * r + w * b)
                    .collect();
                return Ok((Arc::new(spec), Arc::new(profile)));
            }
        }
        if let Some(s) = self
            .cache
            .lock()
            .map_err(|_| Error::Numeric("cache poisoned".into()))?
            .0
            .get(&i)
        {
            return Ok((s.clone(), room_profile));
        }
        let a = read_clip(&self.data_dir, &clip.path)?;
        if a.n_channels() != self.featurizer.mics {
            return Err(Error::WavShape {
                path: self.data_dir.join(&clip.path).join("audio.wav"),
                what: format!(
                    "{} channels, the dataset has {}",
                    a.n_channels(),
                    self.featurizer.mics
                ),
            });
        }
        let spec = Arc::new(self.featurizer.compute(&a.channels, stft));
        let mut g = self
            .cache
            .lock()
            .map_err(|_| Error::Numeric("cache poisoned".into()))?;
        let bytes = spec.len() * 4;
        if g.1 + bytes <= self.cache_budget {
            g.1 += bytes;
            g.0.insert(i, spec.clone());
        }
        Ok((spec, room_profile))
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

/// A batch in host memory: `[B][mic][ch][bin][frame]` features and profiles plus labels.
#[derive(Clone, Debug)]
pub struct HostBatch {
    /// Batch size.
    pub b: usize,
    /// Per-item feature shape.
    pub shape: FeatureShape,
    /// Features, `b · shape.len()` floats.
    pub spec: Vec<f32>,
    /// Profiles, same layout.
    pub profile: Vec<f32>,
    /// Angle targets, radians.
    pub theta: Vec<f32>,
    /// Presence targets (0/1).
    pub person: Vec<f32>,
    /// Near/far targets (1 far, 0 near, −1 masked).
    pub far: Vec<f32>,
    /// Clip indices into the set.
    pub index: Vec<usize>,
}

/// Assembles clips `idx` of `set` into a batch, items prepared in parallel (rayon).
pub fn make_batch(set: &ClipSet, idx: &[usize], aug_seeds: Option<&[u64]>) -> Result<HostBatch> {
    let items: Vec<Item> = idx
        .par_iter()
        .enumerate()
        .map_init(Stft::new, |stft, (k, &i)| {
            set.item(i, aug_seeds.map(|s| s[k]), stft)
        })
        .collect::<Result<Vec<_>>>()?;
    let n = set.shape.len();
    let mut spec = Vec::with_capacity(n * idx.len());
    let mut profile = Vec::with_capacity(n * idx.len());
    for it in &items {
        spec.extend_from_slice(&it.spec);
        profile.extend_from_slice(&it.profile);
    }
    let c = |i: usize| &set.clips[i];
    Ok(HostBatch {
        b: idx.len(),
        shape: set.shape,
        spec,
        profile,
        theta: items.iter().map(|it| it.theta).collect(),
        person: idx
            .iter()
            .map(|&i| if c(i).person { 1.0 } else { 0.0 })
            .collect(),
        far: idx.iter().map(|&i| c(i).far).collect(),
        index: idx.to_vec(),
    })
}

/// The order of one epoch: a ChaCha8 shuffle seeded by (seed, epoch) when `shuffle`.
pub fn epoch_order(n: usize, seed: u64, epoch: usize, shuffle: bool) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    if shuffle {
        let mut rng =
            ChaCha8Rng::seed_from_u64(seed ^ (epoch as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        for i in (1..n).rev() {
            let j = rng.random_range(0..=i);
            v.swap(i, j);
        }
    }
    v
}

/// Per-item augmentation seed: a mix of (seed, epoch, clip index).
pub fn aug_seed(seed: u64, epoch: usize, index: usize) -> u64 {
    let mut x = seed
        ^ 0xD1B5_4A32_D192_ED03u64.wrapping_mul(epoch as u64 + 1)
        ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^ (x >> 29)
}

/// A background loader: batches are prepared on another thread (items in parallel with rayon)
/// while the caller trains; two batches are kept in flight.
pub struct Loader {
    rx: Option<std::sync::mpsc::Receiver<Result<HostBatch>>>,
    handle: Option<std::thread::JoinHandle<()>>,
    /// Number of batches this loader yields.
    pub n_batches: usize,
}

impl Loader {
    /// Batches of `batch` clips in `order`; `drop_last` drops a partial tail (the original's
    /// `drop_last=True`). `augment` = Some((seed, epoch)) enables augmentation.
    pub fn new(
        set: Arc<ClipSet>,
        order: Vec<usize>,
        batch: usize,
        drop_last: bool,
        augment: Option<(u64, usize)>,
        max_batches: Option<usize>,
    ) -> Loader {
        let mut chunks: Vec<Vec<usize>> =
            order.chunks(batch.max(1)).map(<[usize]>::to_vec).collect();
        if drop_last && chunks.last().is_some_and(|c| c.len() < batch) {
            chunks.pop();
        }
        if let Some(m) = max_batches {
            chunks.truncate(m);
        }
        let n_batches = chunks.len();
        let (tx, rx) = std::sync::mpsc::sync_channel(2);
        let handle = std::thread::spawn(move || {
            for idx in chunks {
                let seeds: Option<Vec<u64>> =
                    augment.map(|(s, e)| idx.iter().map(|&i| aug_seed(s, e, i)).collect());
                let b = make_batch(&set, &idx, seeds.as_deref());
                if tx.send(b).is_err() {
                    return;
                }
            }
        });
        Loader {
            rx: Some(rx),
            handle: Some(handle),
            n_batches,
        }
    }
}

impl Iterator for Loader {
    type Item = Result<HostBatch>;
    fn next(&mut self) -> Option<Self::Item> {
        self.rx.as_ref()?.recv().ok()
    }
}

impl Drop for Loader {
    fn drop(&mut self) {
        // Dropping the receiver makes the producer's next send fail, so it exits.
        drop(self.rx.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_person_and_empty_paths() {
        let p = parse_path("20230101_cherry-320_p01_sneaky_dynamic_2_117").unwrap();
        assert_eq!(p.room, "cherry-320");
        assert_eq!(p.movement, Movement::Sneaky);
        assert!(!p.robot_static);
        assert_eq!(p.bucket(), "sneaky_dynamic");
        let e = parse_path("20230101_howey-l4_empty_static_1_5").unwrap();
        assert_eq!(e.movement, Movement::Empty);
        assert_eq!(e.bucket(), "empty_static");
        assert!(parse_path("a_b_c").is_err());
        assert!(parse_path("d_r_p_jog_static_1_2").is_err());
    }

    #[test]
    fn shuffle_is_deterministic() {
        assert_eq!(epoch_order(50, 3, 1, true), epoch_order(50, 3, 1, true));
        assert_ne!(epoch_order(50, 3, 1, true), epoch_order(50, 3, 2, true));
        assert_eq!(epoch_order(5, 3, 1, false), vec![0, 1, 2, 3, 4]);
    }
}
