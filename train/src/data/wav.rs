//! Where a dataset's clip audio lives ([`ClipStore`]): the Robot Kidnapper layout's
//! `DIR/<path>/audio.wav`, the compact form's windows into `DIR/recordings/NNNNN.wav`, or
//! nowhere (streamed clips keep their features only); and the dataset's mic count.

use super::{CLIP_SAMPLES, Clip};
use crate::audio::{self, Audio, SAMPLE_RATE};
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Where clip audio is read from.
#[derive(Clone, Debug)]
pub enum ClipStore {
    /// One folder per clip, `root/<path>/audio.wav` (the Robot Kidnapper layout).
    Folders(PathBuf),
    /// The compact form: clip → (recording file, first frame), from `root/recordings/index.csv`.
    Compact(Arc<HashMap<String, (PathBuf, usize)>>),
    /// Streamed clips: their features were computed as they were rendered; no audio is kept.
    Streamed,
}

impl ClipStore {
    /// The store of the dataset at `root`: compact when it has `recordings/index.csv`.
    pub fn open(root: &Path) -> Result<ClipStore> {
        if !sneak_format::is_compact(root) {
            return Ok(ClipStore::Folders(root.to_path_buf()));
        }
        let rows = sneak_format::read_clip_index(&root.join(sneak_format::CLIP_INDEX))?;
        let index = rows
            .into_iter()
            .map(|r| (r.path, (root.join(r.wav), r.start_frame)))
            .collect();
        Ok(ClipStore::Compact(Arc::new(index)))
    }

    /// The file clip `clip_path`'s audio is in, and its first frame there.
    pub fn locate(&self, clip_path: &str) -> Result<(PathBuf, usize)> {
        match self {
            ClipStore::Folders(root) => Ok((root.join(clip_path).join("audio.wav"), 0)),
            ClipStore::Compact(index) => index.get(clip_path).cloned().ok_or_else(|| {
                Error::Empty(format!(
                    "clip {clip_path:?} of data.csv is not in {}",
                    sneak_format::CLIP_INDEX
                ))
            }),
            ClipStore::Streamed => Err(Error::Empty(format!(
                "clip {clip_path:?} was streamed: only its features were kept (data.empty_aug, \
                 which remixes clip audio, is not available when streaming)"
            ))),
        }
    }

    /// Reads one clip's audio, padded or cut to [`CLIP_SAMPLES`].
    pub fn read(&self, clip_path: &str) -> Result<Audio> {
        let (p, start) = self.locate(clip_path)?;
        let a = audio::read_wav_range(&p, start, Some(CLIP_SAMPLES))?;
        if a.sample_rate != SAMPLE_RATE {
            return Err(Error::WavShape {
                path: p,
                what: format!("sample rate {} Hz, expected {SAMPLE_RATE}", a.sample_rate),
            });
        }
        Ok(a.window(0, CLIP_SAMPLES))
    }

    /// Number of mics: the channel count of the first clip's file.
    pub fn mics(&self, clips: &[Clip]) -> Result<usize> {
        let c = clips
            .first()
            .ok_or_else(|| Error::Empty("no clips".into()))?;
        Ok(audio::wav_info(&self.locate(&c.path)?.0)?.channels)
    }
}

/// Reads one clip's audio from the dataset at `data_dir` (either form). Opens the store on
/// every call (for the compact form: reads its index); to read many clips, hold a
/// [`ClipStore`].
pub fn read_clip(data_dir: &Path, clip_path: &str) -> Result<Audio> {
    ClipStore::open(data_dir)?.read(clip_path)
}

/// Number of mics of the dataset at `data_dir` (either form).
pub fn dataset_mics(data_dir: &Path, clips: &[Clip]) -> Result<usize> {
    ClipStore::open(data_dir)?.mics(clips)
}
