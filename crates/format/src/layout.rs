//! `OUT/meta/layout.json`: the mic positions in the robot frame, in WAV channel order.
//!
//! ```json
//! { "name": "stretch-4", "frame": "robot: x forward, …",
//!   "mics": [ { "position": [0.1, 0.1, 1.0], "pattern": "omni", "p": 1.0,
//!               "look_azimuth_deg": 0.0, "look_elevation_deg": 0.0 }, … ] }
//! ```
//!
//! Positions in metres, robot frame: x forward, y left, z up; azimuths counter-clockwise from
//! forward (deg). Only `mics[].position` is required; other fields are optional when read and
//! unknown ones ignored (hand-written layouts). `position_m` is read as `position`, so the
//! generator's layout files (`scenes/layouts/*.toml`) serve as they are.

use crate::error::{FormatError, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `frame` string sneak-gen writes.
pub const ROBOT_FRAME: &str =
    "robot: x forward, y left, z up (m); azimuth counter-clockwise from forward (deg)";

/// One mic of a layout file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutMic {
    /// Position [x, y, z], metres, robot frame (`position_m` in sneak-scenes' layout files).
    #[serde(alias = "position_m")]
    pub position: [f64; 3],
    /// Pattern name (`omni`, `cardioid`, …), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pattern: Option<String>,
    /// Omni weight p of the pattern `p + (1 − p) cos θ` (1 omni, 0.5 cardioid), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub p: Option<f64>,
    /// Look azimuth (deg, counter-clockwise from forward), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub look_azimuth_deg: Option<f64>,
    /// Look elevation (deg above the horizontal), if known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub look_elevation_deg: Option<f64>,
}

/// A layout file: `meta/layout.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutFile {
    /// Layout name (a preset's name), if any.
    #[serde(default)]
    pub name: Option<String>,
    /// The coordinate frame in words ([`ROBOT_FRAME`]), if given.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<String>,
    /// Mics in channel order.
    pub mics: Vec<LayoutMic>,
}

impl LayoutFile {
    /// Parses layout JSON; `path` names the source in errors. A layout without mics is refused.
    pub fn from_json(text: &str, path: &Path) -> Result<LayoutFile> {
        let l = serde_json::from_str(text).map_err(|e| FormatError::Json {
            path: path.to_path_buf(),
            msg: e.to_string(),
        })?;
        with_mics(l, path)
    }

    /// Reads a layout JSON file.
    pub fn read(path: &Path) -> Result<LayoutFile> {
        let text = std::fs::read_to_string(path).map_err(|e| FormatError::io(path, e))?;
        LayoutFile::from_json(&text, path)
    }

    /// The file's text as sneak-gen writes it (pretty JSON, fields in declaration order).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a layout of strings and floats serializes")
    }

    /// Reads a layout file: TOML when the extension is `.toml` (same keys), JSON otherwise.
    pub fn load(path: &Path) -> Result<LayoutFile> {
        if path.extension().is_none_or(|e| e != "toml") {
            return LayoutFile::read(path);
        }
        let text = std::fs::read_to_string(path).map_err(|e| FormatError::io(path, e))?;
        let l = toml::from_str(&text).map_err(|e| FormatError::Json {
            path: path.to_path_buf(),
            msg: format!("(TOML) {e}"),
        })?;
        with_mics(l, path)
    }

    /// Finds a dataset's layout: `explicit`, else the first of `meta/layout.json`,
    /// `layout.json`, `layout.toml` under `data_dir`; `Ok(None)` when there is none.
    pub fn find(data_dir: &Path, explicit: Option<&Path>) -> Result<Option<(LayoutFile, PathBuf)>> {
        if let Some(p) = explicit {
            return Ok(Some((LayoutFile::load(p)?, p.to_path_buf())));
        }
        for rel in ["meta/layout.json", "layout.json", "layout.toml"] {
            let p = data_dir.join(rel);
            if p.is_file() {
                return Ok(Some((LayoutFile::load(&p)?, p)));
            }
        }
        Ok(None)
    }

    /// Writes the layout as JSON ([`LayoutFile::to_json`]), atomically.
    pub fn save_json(&self, path: &Path) -> Result<()> {
        crate::atomic::write_atomic(path, self.to_json().as_bytes())
    }

    /// Four omni mics on a square of half-side `h` m at height `z` m (front-left, front-right,
    /// back-left, back-right): the shape of a Stretch-mounted 4-mic array, for tests and
    /// fixtures.
    pub fn square4(h: f64, z: f64) -> LayoutFile {
        let p = [[h, h, z], [h, -h, z], [-h, h, z], [-h, -h, z]];
        LayoutFile {
            name: Some(format!("square4-{h}")),
            frame: None,
            mics: p.iter().map(|&position| LayoutMic::at(position)).collect(),
        }
    }
}

/// `l`, unless it has no mics (an error naming `path`).
fn with_mics(l: LayoutFile, path: &Path) -> Result<LayoutFile> {
    if l.mics.is_empty() {
        return Err(FormatError::Json {
            path: path.to_path_buf(),
            msg: "`mics` is empty".into(),
        });
    }
    Ok(l)
}

impl LayoutMic {
    /// A mic at `position` (m, robot frame) with nothing else known.
    pub fn at(position: [f64; 3]) -> LayoutMic {
        LayoutMic {
            position,
            pattern: None,
            p: None,
            look_azimuth_deg: None,
            look_elevation_deg: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_json_round_trips_and_minimal_files_read() {
        let l = LayoutFile {
            name: Some("stretch-4".into()),
            frame: Some(ROBOT_FRAME.into()),
            mics: vec![LayoutMic {
                position: [0.1, -0.2, 1.0],
                pattern: Some("cardioid".into()),
                p: Some(0.5),
                look_azimuth_deg: Some(-45.0),
                look_elevation_deg: Some(0.0),
            }],
        };
        let p = Path::new("meta/layout.json");
        assert_eq!(LayoutFile::from_json(&l.to_json(), p).unwrap(), l);
        let m = LayoutFile::from_json(r#"{"mics":[{"position":[1,2,3]}],"x":1}"#, p).unwrap();
        assert_eq!((m.name.as_deref(), m.mics[0].p), (None, None));
        let e = LayoutFile::from_json(r#"{"mics":[]}"#, p)
            .unwrap_err()
            .to_string();
        assert!(e.contains("meta/layout.json") && e.contains("empty"), "{e}");
    }

    #[test]
    fn the_generators_layout_toml_reads_as_a_layout_file() {
        // The shape of scenes/layouts/stretch4.toml: `position_m`, a name and a description.
        let text = "name = \"stretch4\"\ndescription = \"4 cardioids\"\n\
                    [[mics]]\nposition_m = [0.12, 0.12, 0.95]\npattern = \"cardioid\"\n\
                    look_azimuth_deg = 45.0\n";
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("stretch4.toml");
        std::fs::write(&p, text).unwrap();
        let l = LayoutFile::load(&p).unwrap();
        assert_eq!(l.mics[0].position, [0.12, 0.12, 0.95]);
        assert_eq!(l.mics[0].look_azimuth_deg, Some(45.0));
        assert_eq!(l.name.as_deref(), Some("stretch4"));
    }
}
