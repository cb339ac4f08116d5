//! Recorded multichannel noise: empty-room recordings or the robot driving in an empty room.

use crate::error::{GenError, Result};
use rand::{Rng, RngExt};
use sneak_format::read_wav;
use sneak_format::resample::resample;
use std::path::{Path, PathBuf};

/// A folder of recorded multichannel WAVs, resampled to the generator's rate.
#[derive(Clone, Debug)]
pub struct NoiseBank {
    /// The folder it was read from.
    pub dir: PathBuf,
    /// File names (sorted), parallel to `recordings`.
    pub names: Vec<String>,
    /// One entry per file: channels at the target rate.
    pub recordings: Vec<Vec<Vec<f32>>>,
}

impl NoiseBank {
    /// Reads every `*.wav` in `dir` (sorted by name, so the draw order is portable), checks
    /// each has `n_mics` channels and resamples it to `fs_hz`.
    ///
    /// Errors: the folder is unreadable or holds no WAVs, a file is corrupt, a channel count
    /// differs from the layout — each naming the file.
    pub fn load(dir: &Path, n_mics: usize, fs_hz: u32) -> Result<Self> {
        let entries = std::fs::read_dir(dir).map_err(|e| GenError::io(dir, e))?;
        let mut paths: Vec<PathBuf> = Vec::new();
        for entry in entries {
            let p = entry.map_err(|e| GenError::io(dir, e))?.path();
            if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("wav")) {
                paths.push(p);
            }
        }
        paths.sort();
        if paths.is_empty() {
            return Err(GenError::EmptyFolder {
                path: dir.to_path_buf(),
            });
        }
        let mut names = Vec::new();
        let mut recordings = Vec::new();
        for p in paths {
            let audio = read_wav(&p)?;
            if audio.channels.len() != n_mics {
                return Err(GenError::ChannelCount {
                    path: p,
                    found: audio.channels.len(),
                    expected: n_mics,
                });
            }
            if audio.len() < fs_hz as usize / 10 {
                return Err(GenError::BadWav {
                    path: p,
                    reason: format!("only {} frames; at least 0.1 s is needed", audio.len()),
                });
            }
            recordings.push(resample(&audio.channels, audio.sample_rate, fs_hz, &p)?);
            names.push(
                p.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            );
        }
        Ok(NoiseBank {
            dir: dir.to_path_buf(),
            names,
            recordings,
        })
    }

    /// Picks a recording for a room (an index into `names`).
    pub fn pick<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        rng.random_range(0..self.recordings.len())
    }

    /// `frames` samples per channel from recording `index` starting at a random offset,
    /// looping over the file when it is shorter than asked. Also returns the start offset.
    pub fn segment<R: Rng + ?Sized>(
        &self,
        index: usize,
        frames: usize,
        rng: &mut R,
    ) -> (Vec<Vec<f32>>, usize) {
        let rec = &self.recordings[index];
        let len = rec[0].len();
        let start = if len > frames {
            rng.random_range(0..len - frames)
        } else {
            0
        };
        let chans = rec
            .iter()
            .map(|ch| (0..frames).map(|i| ch[(start + i) % len]).collect())
            .collect();
        (chans, start)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sneak_format::{wav::wav_bytes_f32, write_atomic};

    #[test]
    fn errors_name_the_folder_or_file() {
        let dir = tempfile::tempdir().unwrap();
        let err = NoiseBank::load(dir.path(), 4, 44_100)
            .unwrap_err()
            .to_string();
        assert!(err.contains("no .wav files"), "{err}");
        let stereo = vec![vec![0.1f32; 44_100]; 2];
        write_atomic(
            &dir.path().join("hall.wav"),
            &wav_bytes_f32(&stereo, 48_000).unwrap(),
        )
        .unwrap();
        let err = NoiseBank::load(dir.path(), 4, 44_100)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("hall.wav") && err.contains("2 channels"),
            "{err}"
        );
        let bank = NoiseBank::load(dir.path(), 2, 44_100).unwrap();
        let n = bank.recordings[0][0].len();
        assert!(
            (40_516..=40_518).contains(&n),
            "{n} frames after 48 -> 44.1 kHz"
        );
    }
}
