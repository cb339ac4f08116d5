//! `OUT/meta/clips.csv`: our richer per-clip metadata (sneak-gen datasets only), one row per
//! `data.csv` row in the same order, with the exact geometry the labels were derived from.

use crate::error::{FormatError, Result};
use crate::table::opt;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// The header line of `meta/clips.csv` (with its newline).
pub const CLIPS_CSV_HEADER: &str = "path,recording,start_s,theta_rad,r_m,person_x_m,person_y_m,robot_x_m,robot_y_m,robot_yaw_rad,footsteps,pnr_db,ego_db,scene_id,participant\n";

/// One row of `meta/clips.csv`. Every pose is at the clip's centre (start + 0.5 s); empty
/// fields are values that do not apply (no person, the robot does not drive).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipsRow {
    /// Folder name (`date_room_…_idx`), as in `data.csv`.
    pub path: String,
    /// Index of the recording in the plan (`meta/recordings/NNNNN.json`).
    pub recording: usize,
    /// Start within the recording (s).
    pub start_s: f64,
    /// Exact azimuth in the robot frame (rad, counter-clockwise from forward), if a person.
    pub theta_rad: Option<f64>,
    /// Exact horizontal distance robot → person (m), if a person.
    pub r_m: Option<f64>,
    /// Person position x (m, world), if a person.
    pub person_x_m: Option<f64>,
    /// Person position y (m, world), if a person.
    pub person_y_m: Option<f64>,
    /// Robot position x (m, world).
    pub robot_x_m: f64,
    /// Robot position y (m, world).
    pub robot_y_m: f64,
    /// Robot heading (rad, world, counter-clockwise from +x).
    pub robot_yaw_rad: f64,
    /// Footsteps whose onset lies inside the clip.
    pub footsteps: usize,
    /// Person-to-noise ratio drawn for the recording (dB), for person recordings.
    pub pnr_db: Option<f64>,
    /// Robot driving noise re room noise (dB), when the robot drives.
    pub ego_db: Option<f64>,
    /// Identifier of the room's scene (room name + scene seed).
    pub scene_id: String,
    /// Participant id, for person recordings.
    pub participant: Option<String>,
}

impl ClipsRow {
    /// Appends the row's line (floats in shortest round-trip form, absent values empty).
    pub fn write_line(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.path,
            self.recording,
            self.start_s,
            opt(self.theta_rad),
            opt(self.r_m),
            opt(self.person_x_m),
            opt(self.person_y_m),
            self.robot_x_m,
            self.robot_y_m,
            self.robot_yaw_rad,
            self.footsteps,
            opt(self.pnr_db),
            opt(self.ego_db),
            self.scene_id,
            self.participant.as_deref().unwrap_or_default(),
        );
    }
}

/// Reads a `meta/clips.csv` file; errors name the file (and csv's message the row and field).
pub fn read_clips_csv(path: &Path) -> Result<Vec<ClipsRow>> {
    let csv_err = |source| FormatError::Csv {
        path: path.to_path_buf(),
        source,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(csv_err)?;
    rdr.deserialize().map(|r| r.map_err(csv_err)).collect()
}
