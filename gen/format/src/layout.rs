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
//! unknown ones ignored (hand-written layouts).

use crate::error::{FormatError, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `frame` string sneak-gen writes.
pub const ROBOT_FRAME: &str =
    "robot: x forward, y left, z up (m); azimuth counter-clockwise from forward (deg)";

/// One mic of a layout file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayoutMic {
    /// Position [x, y, z], metres, robot frame.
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
        let l: LayoutFile = serde_json::from_str(text).map_err(|e| FormatError::Json {
            path: path.to_path_buf(),
            msg: e.to_string(),
        })?;
        if l.mics.is_empty() {
            return Err(FormatError::Json {
                path: path.to_path_buf(),
                msg: "`mics` is empty".into(),
            });
        }
        Ok(l)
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
}
