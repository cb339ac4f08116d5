//! The Robot Kidnapper dataset format, written once: what sneak-gen writes and sneak-train,
//! `sneak-gen inspect` and sneak-footsteps' sample bank read.
//!
//! ```text
//! OUT/data.csv                      path, person, centerpoint_x, depth, emptycond, classes
//! OUT/<clip>/audio.wav              float32, 44.1 kHz, 44100 frames, one channel per mic
//! OUT/empty/empty_aug.csv           path, length        (the original's --empty_data_dir)
//! OUT/empty/<emptycond>.wav         >= 22 s empty-room recordings
//! OUT/meta/clips.csv                our per-clip geometry and draws
//! OUT/meta/layout.json              the mic positions in the robot frame
//! ```
//!
//! The compact form (`storage = "compact"`, [`compact`]) replaces the clip folders by one WAV
//! per recording, `OUT/recordings/NNNNN.wav`, and the clip index `OUT/recordings/index.csv`
//! (clip → recording file and first frame); every other file is as above.
//!
//! One concept per module: [`class`] (styles, robot state, movement as the dataset spells
//! them), [`name`] (clip folder names), [`label`] (panorama column ↔ azimuth), the row
//! schemas [`data_csv`], [`clips_csv`], [`empty_aug`] and [`layout`], [`wav`] (the one float
//! WAV reader and encoder), [`sample`] (the recorder's resolution), [`compact`] (the clip index), [`atomic`] (files that appear whole or not at all) and
//! [`resample`] (the one rubato wrapper). A leaf: it depends on no other workspace crate.
//! Errors ([`FormatError`]) name the file, row, column or value.

#![deny(missing_docs)]

pub mod atomic;
pub mod class;
pub mod clips_csv;
pub mod compact;
pub mod data_csv;
pub mod empty_aug;
pub mod error;
pub mod label;
pub mod layout;
pub mod limits;
pub mod name;
pub mod resample;
pub mod sample;
mod table;
pub mod wav;

pub use atomic::{
    copy_atomic, partial_name, write_atomic, write_atomic_parts, write_atomic_parts_seen,
};
pub use class::{Movement, RobotState, Style, UnknownStyle};
pub use clips_csv::{CLIPS_CSV_HEADER, ClipsRow, read_clips_csv};
pub use compact::{
    CLIP_INDEX, CLIP_INDEX_HEADER, ClipIndexRow, Storage, is_compact, read_clip_index,
    recording_wav,
};
pub use data_csv::{ClipLabel, DATA_CSV_HEADER, DataRecord, read_data_csv, write_data_row};
pub use empty_aug::{EMPTY_AUG_CSV_HEADER, EmptyAugRow, read_empty_aug_csv};
pub use error::{FormatError, Result};
pub use label::{PANORAMA_WIDTH_PX, centerpoint_x, robot_frame_azimuth};
pub use layout::{LayoutFile, LayoutMic};
pub use name::{ClipName, NameError, NameIndex, check_name_field};
pub use sample::SampleFormat;
pub use table::Float;
pub use wav::{Audio, WavInfo, read_wav, read_wav_range, wav_info, write_wav};
