//! Empty-room augmentation material: the long empty recordings of `EMPTY/empty_aug.csv` and
//! their profiles ([`AugBank`]).

use super::{CLIP_SAMPLES, profile_of_recording};
use crate::audio;
use crate::error::{Error, Result};
use crate::featurizer::Featurizer;
use sneak_format::read_empty_aug_csv;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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
        let mics = feat.mics();
        let path = empty_dir.join("empty_aug.csv");
        if !path.is_file() {
            return Ok(None);
        }
        let mut files = Vec::new();
        for (r, row) in read_empty_aug_csv(&path)?.into_iter().enumerate() {
            let (p, len) = (row.path, row.length);
            if len < 23.0 {
                return Err(sneak_format::FormatError::Field {
                    path: path.clone(),
                    row: r + 1,
                    field: "length".into(),
                    value: len.to_string(),
                    why: "augmentation files need >= 23 s (20 s profile + a clip + 1 s)".into(),
                }
                .into());
            }
            let wav = empty_dir.join(p);
            let ch = audio::wav_info(&wav)?.channels;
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
