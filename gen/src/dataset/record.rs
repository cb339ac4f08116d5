//! What one rendered recording hands to the writer, and what its marker file keeps.

use crate::dataset::ClipLabel;
use crate::plan::Recording;
use serde::{Deserialize, Serialize};
use sneak_footsteps::sound::{Floor, Shoe};

/// A rendered recording: the audio plus everything needed to label and describe it.
#[derive(Clone, Debug)]
pub struct Rendered {
    /// The plan entry.
    pub recording: Recording,
    /// One channel per mic, at 44.1 kHz.
    pub audio: Vec<Vec<f32>>,
    /// One entry per clip on the 4 Hz grid (empty for `EmptyCond`).
    pub clips: Vec<ClipInfo>,
    /// Geometry every 100 ms, for the DCASE-style table.
    pub track: Vec<TrackPoint>,
    /// Recording-level description (scene id, levels, footsteps, …).
    pub info: RecordingInfo,
}

/// A clip's label and the exact geometry it was derived from (at the clip's centre,
/// start + 0.5 s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipInfo {
    /// Folder name (`date_room_…_idx`).
    pub path: String,
    /// Start within the recording (s).
    pub start_s: f64,
    /// The `data.csv` row.
    pub label: ClipLabel,
    /// Exact azimuth in the robot frame (rad, counter-clockwise from forward) at the clip's
    /// centre (start + 0.5 s), if a person; every label and pose below is at that instant.
    pub theta_rad: Option<f64>,
    /// Exact horizontal distance robot → person (m), if a person.
    pub r_m: Option<f64>,
    /// Person position (m, world), if a person.
    pub person_xy_m: Option<[f64; 2]>,
    /// Robot pose `[x_m, y_m, yaw_rad]` (world).
    pub robot_pose: [f64; 3],
    /// Footsteps whose onset lies inside the clip.
    pub footsteps: usize,
}

/// Geometry at one instant, for the DCASE-style per-recording table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    /// Time (s).
    pub t_s: f64,
    /// Person position (m), if a person is in the room.
    pub person_xy_m: Option<[f64; 2]>,
    /// Robot pose `[x_m, y_m, yaw_rad]`.
    pub robot_pose: [f64; 3],
}

/// One footstep as the metadata records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepInfo {
    /// Onset (s from the recording start).
    pub onset_s: f64,
    /// Floor contact point (m, world).
    pub position_m: [f64; 3],
    /// Peak absolute value of the dry step (before the PNR gain).
    pub dry_peak: f32,
}

/// Recording-level facts kept in the marker and in `meta/recordings/`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RecordingInfo {
    /// Identifier of the room's scene (room name + scene seed).
    pub scene_id: String,
    /// Participant id, for person recordings.
    pub participant: Option<String>,
    /// Person-to-noise ratio drawn for the recording (dB), for person recordings.
    pub pnr_db: Option<f64>,
    /// Robot driving noise re room noise (dB), when the robot drives.
    pub ego_db: Option<f64>,
    /// Switched-on robot noise (fans, electronics) re room noise (dB), when synthesised.
    #[serde(default)]
    pub powered_db: Option<f64>,
    /// The room's directional noise sources heard in it: `Kind@[x,y,z]:level` (m, dB re the
    /// diffuse field).
    #[serde(default)]
    pub room_sources: Vec<String>,
    /// The room events heard in it: `Kind@onset[x,y,z]:level` (s, m, dB re the room noise over
    /// the event's duration); left out of the file when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub room_events: Vec<String>,
    /// The room's Sabine reverberation time per octave band (s; 125 Hz … 8 kHz, sim's
    /// `OCTAVE_BANDS_HZ`), with the robot at its start pose: for studies by T60.
    #[serde(default)]
    pub rt60_s: Vec<f64>,
    /// Samples that saturated at the sample format's full scale (all channels).
    #[serde(default)]
    pub clipped_samples: usize,
    /// The `emptycond` key its clips point to.
    pub emptycond: String,
    /// Which noise source was used (`synth` or a recorded file name).
    pub noise_source: String,
    /// Which self-noise source was used, if any.
    pub self_noise_source: Option<String>,
    /// The floor the person's steps sound on, for person recordings.
    pub floor: Option<Floor>,
    /// The participant's shoes, for person recordings. With the floor, the style, the dataset's
    /// seed and the recording index as walker, `sneak-gen footsteps` renders the same dry steps.
    pub shoe: Option<Shoe>,
    /// Footsteps of the recording.
    pub footsteps: Vec<StepInfo>,
}

/// The marker file `meta/recordings/NNNNN.json`: written after all of a recording's files,
/// so its presence means the recording is complete.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    /// The plan entry.
    pub recording: Recording,
    /// Its clips (labels and geometry).
    pub clips: Vec<ClipInfo>,
    /// Recording-level facts.
    pub info: RecordingInfo,
    /// Every file written for it: (path relative to OUT, sha256 hex), in write order.
    pub files: Vec<(String, String)>,
    /// Length of the `emptycond` WAV (s), for `EmptyCond` recordings.
    pub emptycond_length_s: Option<f64>,
}
