//! Clip folder names: `date_room_participant_style_robot_take_idx` (7 fields) for people,
//! `date_room_empty_robot_take_idx` (6 fields) for empty rooms. The original code splits
//! them on `_`, so no field may contain one; rooms use hyphens.

use serde::{Deserialize, Serialize};
use sneak_footsteps::Style;
use std::fmt;

/// Whether the robot stands or drives during a recording.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RobotState {
    /// The robot stands still.
    Static,
    /// The robot drives around the room.
    Dynamic,
}

impl RobotState {
    /// Both states, static first.
    pub const ALL: [RobotState; 2] = [RobotState::Static, RobotState::Dynamic];

    /// `static` or `dynamic`.
    pub fn name(self) -> &'static str {
        match self {
            RobotState::Static => "static",
            RobotState::Dynamic => "dynamic",
        }
    }
}

impl fmt::Display for RobotState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The parts of a clip folder name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClipName {
    /// Recording date field (digits, no underscores).
    pub date: String,
    /// Room name (hyphens, no underscores).
    pub room: String,
    /// `None` for empty-room clips; otherwise the participant id and their style.
    pub person: Option<(String, Style)>,
    /// Robot state.
    pub robot: RobotState,
    /// Take number within (room, participant, style, robot).
    pub take: u32,
    /// Clip index on the 4 Hz grid within the take.
    pub idx: u32,
}

impl fmt::Display for ClipName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.person {
            Some((who, style)) => write!(
                f,
                "{}_{}_{}_{}_{}_{}_{:04}",
                self.date, self.room, who, style, self.robot, self.take, self.idx
            ),
            None => write!(
                f,
                "{}_{}_empty_{}_{}_{:04}",
                self.date, self.room, self.robot, self.take, self.idx
            ),
        }
    }
}

/// Checks a name field for the characters the layout forbids; `field` names it in the error.
pub fn check_name_field(field: &str, value: &str) -> crate::Result<()> {
    if value.is_empty() || !value.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
        return Err(crate::GenError::field(
            field,
            format!("{value:?}"),
            "must be non-empty ASCII letters, digits and hyphens (no underscores: the dataset's names split on '_')",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_into_seven_or_six_fields() {
        let mut n = ClipName {
            date: "20240101".into(),
            room: "synth-03".into(),
            person: Some(("p07".into(), Style::Sneaky)),
            robot: RobotState::Dynamic,
            take: 2,
            idx: 13,
        };
        let s = n.to_string();
        assert_eq!(s, "20240101_synth-03_p07_sneaky_dynamic_2_0013");
        assert_eq!(s.split('_').count(), 7);
        n.person = None;
        assert_eq!(n.to_string().split('_').count(), 6);
        assert!(n.to_string().contains("_empty_dynamic_"));
        assert!(check_name_field("room_prefix", "room_a").is_err());
        assert!(check_name_field("room_prefix", "room-a").is_ok());
    }
}
