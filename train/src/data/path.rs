//! A clip's `path` and what it says: date, room, participant, [`Movement`], robot state, take
//! and index ([`parse_path`]).

use serde::{Deserialize, Serialize};

/// Movement class, the 4th field of a person path (or `Empty`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Movement {
    /// Standing still.
    Still,
    /// Quiet walking.
    Sneaky,
    /// Normal walking.
    Normal,
    /// Loud walking.
    Loud,
    /// Empty room.
    Empty,
}

impl Movement {
    /// The path spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Movement::Still => "still",
            Movement::Sneaky => "sneaky",
            Movement::Normal => "normal",
            Movement::Loud => "loud",
            Movement::Empty => "empty",
        }
    }
}

/// Fields parsed from a sample `path`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PathMeta {
    /// Recording date.
    pub date: String,
    /// Room (hyphenated, e.g. `cherry-320`).
    pub room: String,
    /// Participant (None for empty clips).
    pub participant: Option<String>,
    /// Movement class.
    pub movement: Movement,
    /// True for `static` robot, false for `dynamic`.
    pub robot_static: bool,
    /// Take.
    pub take: String,
    /// Time index.
    pub idx: String,
}

impl PathMeta {
    /// The evaluation bucket: `{move}_{robot}` or `empty_{robot}`.
    pub fn bucket(&self) -> String {
        format!(
            "{}_{}",
            self.movement.as_str(),
            if self.robot_static {
                "static"
            } else {
                "dynamic"
            }
        )
    }
}

/// Parses `date_room_participant_move_robot_take_idx` (7) or `date_room_empty_robot_take_idx` (6).
pub fn parse_path(path: &str) -> std::result::Result<PathMeta, String> {
    let f: Vec<&str> = path.trim_end_matches('/').split('_').collect();
    let robot = |s: &str| match s {
        "static" => Ok(true),
        "dynamic" => Ok(false),
        o => Err(format!(
            "robot field {o:?} is neither `static` nor `dynamic`"
        )),
    };
    match f.len() {
        7 => {
            let movement = match f[3] {
                "still" => Movement::Still,
                "sneaky" => Movement::Sneaky,
                "normal" => Movement::Normal,
                "loud" => Movement::Loud,
                o => {
                    return Err(format!(
                        "movement field {o:?} is not still|sneaky|normal|loud"
                    ));
                }
            };
            Ok(PathMeta {
                date: f[0].into(),
                room: f[1].into(),
                participant: Some(f[2].into()),
                movement,
                robot_static: robot(f[4])?,
                take: f[5].into(),
                idx: f[6].into(),
            })
        }
        6 => {
            if f[2] != "empty" {
                return Err(format!(
                    "6-field path must have `empty` as 3rd field, found {:?}",
                    f[2]
                ));
            }
            Ok(PathMeta {
                date: f[0].into(),
                room: f[1].into(),
                participant: None,
                movement: Movement::Empty,
                robot_static: robot(f[3])?,
                take: f[4].into(),
                idx: f[5].into(),
            })
        }
        n => Err(format!(
            "expected 7 (person) or 6 (empty) `_`-separated fields, found {n}"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_person_and_empty_paths() {
        let p = parse_path("20230101_cherry-320_p01_sneaky_dynamic_2_117").unwrap();
        assert_eq!(p.room, "cherry-320");
        assert_eq!(p.movement, Movement::Sneaky);
        assert!(!p.robot_static);
        assert_eq!(p.bucket(), "sneaky_dynamic");
        let e = parse_path("20230101_howey-l4_empty_static_1_5").unwrap();
        assert_eq!(e.movement, Movement::Empty);
        assert_eq!(e.bucket(), "empty_static");
        assert!(parse_path("a_b_c").is_err());
        assert!(parse_path("d_r_p_jog_static_1_2").is_err());
    }
}
