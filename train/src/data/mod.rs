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
//!
//! The format (clip names, the `data.csv` and `empty_aug.csv` schemas, WAV) is
//! `sneak-format`'s, read through it. One file per job: [`read_csv`] the table, [`split`], [`read_clip`]
//! audio, [`profile_of_recording`] background profiles, [`AugBank`] augmentation material,
//! [`ClipSet`] prepared sides, [`make_batch`] batches, [`epoch_order`]/[`aug_seed`] the seed
//! scheme, [`Loader`] the background loader.

mod augment;
mod batch;
mod clipset;
mod loader;
mod order;
mod profile;
mod split;
mod table;
mod wav;

pub use augment::AugBank;
pub use batch::{HostBatch, make_batch};
pub use clipset::{ClipSet, Item};
pub use loader::Loader;
pub use order::{aug_seed, epoch_order};
pub use profile::{profile_of_recording, profile_of_recording_serial};
pub use sneak_format::{ClipName, Movement};
pub use split::{SplitSide, calibration_side, drop_silent, prepare_side, split};
pub use table::{Clip, read_csv, rooms};
pub use wav::{ClipStore, dataset_mics, read_clip};

pub use crate::audio::CLIP_SAMPLES;
