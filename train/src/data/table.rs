//! `DIR/data.csv`: one labelled [`Clip`] per row ([`read_csv`]), and the rooms it holds.

use crate::error::{Error, Result};
use sneak_format::label::azimuth_rad_f32;
use sneak_format::{ClipName, DataRecord, read_data_csv};
use std::path::Path;

/// One labelled clip (a `data.csv` row).
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// The `path` column (folder under the dataset root).
    pub path: String,
    /// The path parsed (date, room, participant and movement, robot state, take, index).
    pub meta: ClipName,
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

/// Reads `DIR/data.csv` through `sneak-format`'s reader (labels in `f32`; errors name the
/// row, column and value) and derives θ and the near/far label.
pub fn read_csv(data_dir: &Path, depth_threshold: f32) -> Result<Vec<Clip>> {
    let path = data_dir.join("data.csv");
    let rows = read_data_csv::<f32>(&path)?;
    if rows.is_empty() {
        return Err(Error::Empty(format!("{}: no data rows", path.display())));
    }
    Ok(rows
        .into_iter()
        .map(|r| Clip::from_record(r, depth_threshold))
        .collect())
}

impl Clip {
    /// The clip of one `data.csv` row: θ from `centerpoint_x`, the near/far label from
    /// `depth` at `depth_threshold` (m).
    pub fn from_record(r: DataRecord<f32>, depth_threshold: f32) -> Clip {
        let (person, depth) = (r.person, r.depth);
        let far = if !person || depth < 0.0 {
            -1.0
        } else if depth >= depth_threshold {
            1.0
        } else {
            0.0
        };
        Clip {
            theta: if person {
                azimuth_rad_f32(r.centerpoint_x)
            } else {
                0.0
            },
            path: r.path,
            meta: r.name,
            person,
            centerpoint_x: r.centerpoint_x,
            depth,
            far,
            emptycond: r.emptycond,
            class: r.classes,
        }
    }
}

/// Rooms present, sorted.
pub fn rooms(clips: &[Clip]) -> Vec<String> {
    let mut r: Vec<String> = clips.iter().map(|c| c.meta.room.clone()).collect();
    r.sort();
    r.dedup();
    r
}
