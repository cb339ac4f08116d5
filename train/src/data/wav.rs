//! A clip's audio on disk, `DIR/<path>/audio.wav`: reading it ([`read_clip`]) and the dataset's
//! mic count ([`dataset_mics`]).

use super::{CLIP_SAMPLES, Clip};
use crate::audio::{self, Audio, SAMPLE_RATE};
use crate::error::{Error, Result};
use std::path::Path;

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

/// Number of mics of a dataset: the channel count of the first clip's WAV.
pub fn dataset_mics(data_dir: &Path, clips: &[Clip]) -> Result<usize> {
    let c = clips
        .first()
        .ok_or_else(|| Error::Empty("no clips".into()))?;
    let p = data_dir.join(&c.path).join("audio.wav");
    Ok(audio::wav_info(&p)?.channels)
}
