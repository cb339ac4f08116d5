//! The list of recordings a dataset consists of, and which shard renders which.
//!
//! A plan is a pure function of the config: recording `i` is the same whatever shard,
//! thread or resume renders it, and the final tables list recordings in plan order.

use crate::config::GenConfig;
use crate::dataset::RobotState;
use serde::{Deserialize, Serialize};
use sneak_footsteps::Style;

/// Duration of one clip (s).
pub const CLIP_S: f64 = 1.0;
/// Spacing of clip starts (s): the dataset's 4 Hz grid.
pub const CLIP_HOP_S: f64 = 0.25;

/// What is recorded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum RecordingKind {
    /// A person walks in `style` while the robot is `robot`; cut into labelled clips.
    Person {
        /// Walking style.
        style: Style,
        /// Robot standing or driving.
        robot: RobotState,
    },
    /// Nobody in the room; cut into clips (negatives).
    Empty {
        /// Robot standing or driving.
        robot: RobotState,
    },
    /// Nobody in the room; kept whole as `empty/<key>.wav` for background profiles.
    EmptyCond {
        /// Robot standing or driving.
        robot: RobotState,
    },
}

impl RecordingKind {
    /// The robot state of the recording.
    pub fn robot(&self) -> RobotState {
        match *self {
            RecordingKind::Person { robot, .. }
            | RecordingKind::Empty { robot }
            | RecordingKind::EmptyCond { robot } => robot,
        }
    }
}

/// One recording of the plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Recording {
    /// Position in the plan (also its seed path and the name of its marker file).
    pub index: usize,
    /// Room index.
    pub room: usize,
    /// Room name as written in clip paths (hyphens only).
    pub room_name: String,
    /// What is recorded.
    pub kind: RecordingKind,
    /// Take number within (room, participant, style, robot) or (room, empty, robot).
    pub take: u32,
    /// Participant index within the room (person recordings only).
    pub participant: Option<usize>,
    /// Length (s).
    pub length_s: f64,
}

impl Recording {
    /// Number of 1-s clips on the 4 Hz grid (0 for `EmptyCond`).
    pub fn clip_count(&self) -> usize {
        match self.kind {
            RecordingKind::EmptyCond { .. } => 0,
            _ => clip_count(self.length_s),
        }
    }

    /// The marker file name under `meta/recordings/`.
    pub fn marker_name(&self) -> String {
        format!("{:05}.json", self.index)
    }
}

/// Clips of `CLIP_S` starting every `CLIP_HOP_S` that fit in `length_s`.
pub fn clip_count(length_s: f64) -> usize {
    if length_s < CLIP_S {
        return 0;
    }
    ((length_s - CLIP_S) / CLIP_HOP_S + 1e-9).floor() as usize + 1
}

/// The background-profile key of a room and robot state (`date_room_robot_emptycond`).
pub fn emptycond_key(date: &str, room_name: &str, robot: RobotState) -> String {
    format!("{date}_{room_name}_{robot}_emptycond")
}

/// Splits `total_s` into `n` takes of at most `max_s` each (equal lengths).
fn takes(total_s: f64, max_s: f64) -> Vec<f64> {
    if total_s <= 0.0 {
        return Vec::new();
    }
    let n = (total_s / max_s).ceil().max(1.0) as usize;
    vec![total_s / n as f64; n]
}

/// The (style, robot state) combinations recorded, in plan order.
pub fn combos(cfg: &GenConfig) -> Vec<(Style, RobotState)> {
    cfg.styles
        .iter()
        .flat_map(|&s| cfg.robot_states.iter().map(move |&r| (s, r)))
        .collect()
}

/// Takes per (room, style, robot state) combination.
pub fn takes_per_combo(cfg: &GenConfig) -> usize {
    let n = combos(cfg).len();
    if n == 0 {
        return 0;
    }
    takes(cfg.minutes * 60.0 / n as f64, cfg.max_take_s).len()
}

/// Builds the plan of a validated config.
pub fn plan(cfg: &GenConfig) -> Vec<Recording> {
    let mut out = Vec::new();
    let combos = combos(cfg);
    let person_s = cfg.minutes * 60.0;
    for room in 0..cfg.rooms {
        let room_name = cfg.room_name(room);
        let mut push = |kind: RecordingKind, take: u32, participant, length_s| {
            out.push(Recording {
                index: 0,
                room,
                room_name: room_name.clone(),
                kind,
                take,
                participant,
                length_s,
            })
        };
        if !combos.is_empty() {
            let per_combo = person_s / combos.len() as f64;
            for (c, &(style, robot)) in combos.iter().enumerate() {
                for (t, len) in takes(per_combo, cfg.max_take_s).into_iter().enumerate() {
                    let participant = (c + t) % cfg.participants_per_room;
                    push(
                        RecordingKind::Person { style, robot },
                        t as u32,
                        Some(participant),
                        len,
                    );
                }
            }
        }
        let empty_per_state = person_s * cfg.empty_fraction / cfg.robot_states.len() as f64;
        for &robot in &cfg.robot_states {
            for (t, len) in takes(empty_per_state, cfg.max_take_s)
                .into_iter()
                .enumerate()
            {
                push(RecordingKind::Empty { robot }, t as u32, None, len);
            }
        }
        for &robot in &cfg.robot_states {
            push(RecordingKind::EmptyCond { robot }, 0, None, cfg.emptycond_s);
        }
    }
    for (i, r) in out.iter_mut().enumerate() {
        r.index = i;
    }
    out
}

/// Whether recording `index` belongs to shard `shard` of `num_shards` (round robin, so every
/// shard gets a mix of rooms and kinds).
pub fn in_shard(index: usize, shard: usize, num_shards: usize) -> bool {
    index % num_shards.max(1) == shard
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_grid_matches_the_dataset() {
        assert_eq!(clip_count(0.9), 0);
        assert_eq!(clip_count(1.0), 1);
        assert_eq!(clip_count(1.24), 1);
        assert_eq!(clip_count(1.25), 2);
        assert_eq!(clip_count(7.5), 27);
    }

    #[test]
    fn plan_covers_styles_states_empties_and_emptyconds() {
        let cfg = GenConfig::default();
        let p = plan(&cfg);
        let persons = p
            .iter()
            .filter(|r| matches!(r.kind, RecordingKind::Person { .. }))
            .count();
        let conds = p
            .iter()
            .filter(|r| matches!(r.kind, RecordingKind::EmptyCond { .. }))
            .count();
        assert!(persons >= cfg.rooms * cfg.styles.len() * cfg.robot_states.len());
        assert_eq!(conds, cfg.rooms * cfg.robot_states.len());
        let person_s: f64 = p
            .iter()
            .filter(|r| matches!(r.kind, RecordingKind::Person { .. }))
            .map(|r| r.length_s)
            .sum();
        assert!((person_s - cfg.rooms as f64 * cfg.minutes * 60.0).abs() < 1e-6);
        assert!(p.iter().enumerate().all(|(i, r)| r.index == i));
        let shards: usize = (0..3)
            .map(|s| p.iter().filter(|r| in_shard(r.index, s, 3)).count())
            .sum();
        assert_eq!(shards, p.len());
    }
}
