//! The compact form's clip index, `OUT/recordings/index.csv`: `path,wav,start_frame` — each
//! clip of `data.csv` as a window of [`crate::wav`]'s 1-s clip length into one recording file.
//!
//! The Robot Kidnapper layout stores every second of audio about three times (1-s clips every
//! 0.25 s of 2.5-s takes) and in float32; the compact form stores each recording once, in the
//! dataset's [`crate::SampleFormat`]. A clip read through the index is the same samples as
//! its `audio.wav` in the clip-folder form of the same config.

use crate::error::Result;
use crate::table::{Table, field_err, text};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// How a dataset's audio is stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Storage {
    /// The Robot Kidnapper layout: one folder per 1-s clip with its float32 `audio.wav` (what
    /// the original code reads).
    #[default]
    Clips,
    /// One WAV per recording in the dataset's sample format plus the clip index (sneak-train
    /// reads it like the clip folders).
    Compact,
}

/// Folder of the recordings and the index, relative to the dataset root.
pub const RECORDINGS_DIR: &str = "recordings";
/// The index, relative to the dataset root.
pub const CLIP_INDEX: &str = "recordings/index.csv";
/// The header line of the index (with its newline).
pub const CLIP_INDEX_HEADER: &str = "path,wav,start_frame\n";

/// One clip of the compact form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClipIndexRow {
    /// The clip's `data.csv` path.
    pub path: String,
    /// Its recording, relative to the dataset root (`recordings/NNNNN.wav`).
    pub wav: String,
    /// First frame of the clip in that file.
    pub start_frame: usize,
}

impl ClipIndexRow {
    /// Appends the row's line.
    pub fn write_line(&self, out: &mut String) {
        let _ = writeln!(out, "{},{},{}", self.path, self.wav, self.start_frame);
    }
}

/// The recording file of plan entry `index`, relative to the dataset root.
pub fn recording_wav(index: usize) -> String {
    format!("{RECORDINGS_DIR}/{index:05}.wav")
}

/// True when `root` holds a compact-form dataset (it has the clip index).
pub fn is_compact(root: &Path) -> bool {
    root.join(CLIP_INDEX).is_file()
}

/// Reads a clip index. Errors name the file, row, column and value.
pub fn read_clip_index(path: &Path) -> Result<Vec<ClipIndexRow>> {
    let mut t = Table::open(path)?;
    let (cp, cw, cs) = (
        t.column("path")?,
        t.column("wav")?,
        t.column("start_frame")?,
    );
    let file = t.path.clone();
    let mut out = Vec::new();
    for r in t.rows() {
        let (row, rec) = r?;
        let (p, w, s) = (text(&rec, cp), text(&rec, cw), text(&rec, cs));
        if p.is_empty() {
            return Err(field_err(&file, row, "path", p, "is empty".into()));
        }
        if w.is_empty() || w.contains("..") || w.starts_with('/') {
            return Err(field_err(
                &file,
                row,
                "wav",
                w,
                "must be a file under the dataset root".into(),
            ));
        }
        let start_frame = s
            .parse::<usize>()
            .map_err(|_| field_err(&file, row, "start_frame", s, "is not a frame number".into()))?;
        out.push(ClipIndexRow {
            path: p.to_string(),
            wav: w.to_string(),
            start_frame,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_round_trips_and_names_bad_values() {
        let dir = tempfile::tempdir().unwrap();
        let rows = vec![
            ClipIndexRow {
                path: "20240101_synth-00_p0_loud_static_0_0000".into(),
                wav: recording_wav(3),
                start_frame: 0,
            },
            ClipIndexRow {
                path: "20240101_synth-00_p0_loud_static_0_0001".into(),
                wav: recording_wav(3),
                start_frame: 11_025,
            },
        ];
        let mut text = String::from(CLIP_INDEX_HEADER);
        rows.iter().for_each(|r| r.write_line(&mut text));
        std::fs::create_dir_all(dir.path().join(RECORDINGS_DIR)).unwrap();
        let p = dir.path().join(CLIP_INDEX);
        std::fs::write(&p, &text).unwrap();
        assert!(is_compact(dir.path()));
        assert_eq!(read_clip_index(&p).unwrap(), rows);
        std::fs::write(&p, "path,wav,start_frame\na,recordings/00000.wav,-4\n").unwrap();
        let e = read_clip_index(&p).unwrap_err().to_string();
        assert!(e.contains("start_frame") && e.contains("-4"), "{e}");
        std::fs::write(&p, "path,wav,start_frame\na,../x.wav,0\n").unwrap();
        let e = read_clip_index(&p).unwrap_err().to_string();
        assert!(e.contains("wav") && e.contains("../x.wav"), "{e}");
    }
}
