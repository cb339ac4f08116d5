//! The Robot Kidnapper dataset layout: names, labels, and the tables beside the clips.
//!
//! ```text
//! OUT/data.csv                      path, person, centerpoint_x, depth, emptycond, classes
//! OUT/<clip>/audio.wav              float32, 44.1 kHz, 44100 frames, one channel per mic
//! OUT/empty/empty_aug.csv           path, length        (the original's --empty_data_dir)
//! OUT/empty/<emptycond>.wav         >= 22 s empty-room recordings
//! OUT/meta/…                        our richer metadata (clips.csv, per-recording JSON and DCASE CSV)
//! OUT/manifest.json                 config, seed, version, counts, content hashes — written last
//! ```

//!
//! The format itself — names, labels, row schemas, WAV encoding, atomic writes — is the
//! `sneak-format` crate (`crates/format/`); this module writes recordings through it.

pub mod finish;
pub mod record;
pub mod writer;

pub use sneak_format::{
    ClipLabel, ClipName, PANORAMA_WIDTH_PX, RobotState, centerpoint_x, robot_frame_azimuth,
};
