//! Mic geometry, read for the GCC-PHAT / SRP-PHAT baselines.
//!
//! File format (JSON, or TOML with the same fields), positions in metres in the robot frame
//! (x forward, y left, z up; azimuth θ counter-clockwise from +x), mics in WAV channel order:
//!
//! ```json
//! { "name": "stretch-4", "mics": [ { "position": [0.1, 0.1, 1.0] }, { "position": [0.1, -0.1, 1.0] } ] }
//! ```
//!
//! `name`, and per mic `p` (omni weight of `p + (1 − p) cos θ`), `look_azimuth_deg` and
//! `look_elevation_deg` (as sneak-gen writes them; used to find the layout's symmetries,
//! [`crate::symmetry`]) are optional; other fields are ignored. Looked up, in order: the
//! `--layout FILE` flag (`data.layout`), `DIR/meta/layout.json`, `DIR/layout.json`,
//! `DIR/layout.toml`. The file schema is `sneak-format`'s [`LayoutFile`] (what sneak-gen
//! writes); [`Layout`] keeps the fields the trainer uses.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use sneak_format::FormatError;
use sneak_format::layout::LayoutFile;
use std::path::{Path, PathBuf};

/// One mic.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Mic {
    /// Position [x, y, z], metres, robot frame.
    pub position: [f64; 3],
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

/// A mic array.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Layout {
    /// Optional name.
    #[serde(default)]
    pub name: Option<String>,
    /// Mics in channel order.
    pub mics: Vec<Mic>,
}

impl From<LayoutFile> for Layout {
    /// The fields the trainer uses (the pattern name and frame string are dropped).
    fn from(l: LayoutFile) -> Self {
        Layout {
            name: l.name,
            mics: l
                .mics
                .into_iter()
                .map(|m| Mic {
                    position: m.position,
                    p: m.p,
                    look_azimuth_deg: m.look_azimuth_deg,
                    look_elevation_deg: m.look_elevation_deg,
                })
                .collect(),
        }
    }
}

impl Layout {
    /// Reads a layout file (JSON unless the extension is `.toml`) through `sneak-format`'s
    /// schema ([`LayoutFile`]).
    pub fn load(path: &Path) -> Result<Layout> {
        let text = std::fs::read_to_string(path).map_err(Error::io(path))?;
        let config_err = |msg: String| Error::Config {
            path: path.into(),
            msg,
        };
        let l: LayoutFile = if path.extension().is_some_and(|e| e == "toml") {
            toml::from_str(&text).map_err(|e| config_err(e.to_string()))?
        } else {
            LayoutFile::from_json(&text, path).map_err(|e| match e {
                FormatError::Json { msg, .. } => config_err(msg),
                e => Error::Format(e),
            })?
        };
        if l.mics.is_empty() {
            return Err(config_err("`mics` is empty".into()));
        }
        Ok(Layout::from(l))
    }

    /// Finds the layout of a dataset: `explicit`, else the first of `meta/layout.json`,
    /// `layout.json`, `layout.toml` under `data_dir`. `Ok(None)` when there is none.
    pub fn find(data_dir: &Path, explicit: Option<&Path>) -> Result<Option<(Layout, PathBuf)>> {
        if let Some(p) = explicit {
            return Ok(Some((Layout::load(p)?, p.to_path_buf())));
        }
        for rel in ["meta/layout.json", "layout.json", "layout.toml"] {
            let p = data_dir.join(rel);
            if p.is_file() {
                return Ok(Some((Layout::load(&p)?, p)));
            }
        }
        Ok(None)
    }

    /// Writes the layout as JSON.
    pub fn save_json(&self, path: &Path) -> Result<()> {
        let s = serde_json::to_string_pretty(self).map_err(|e| Error::Numeric(e.to_string()))?;
        std::fs::write(path, s).map_err(Error::io(path))
    }

    /// A square of 4 mics with half-side `h` metres at height `z` (front-left, front-right,
    /// back-left, back-right), the shape of a Stretch-mounted 4-mic array.
    pub fn square4(h: f64, z: f64) -> Layout {
        let p = [[h, h, z], [h, -h, z], [-h, h, z], [-h, -h, z]];
        Layout {
            name: Some(format!("square4-{h}")),
            mics: p
                .iter()
                .map(|&position| Mic {
                    position,
                    p: None,
                    look_azimuth_deg: None,
                    look_elevation_deg: None,
                })
                .collect(),
        }
    }
}
