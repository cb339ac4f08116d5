//! The dataset's classes as it spells them: walking [`Style`] (the person classes), the
//! [`RobotState`], and [`Movement`] (a style or `empty`: what a clip name says).
//!
//! `data.csv`'s `classes` column is 0 = empty, 1 = still, 2 = sneaky, 3 = normal, 4 = loud;
//! clip names spell the same classes `still`, `sneaky`, `normal`, `loud`, `empty` and the robot
//! `static` or `dynamic`.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How the person moves: the dataset's four person classes.
///
/// The numeric class (`classes` column of `data.csv`) is 1 = still, 2 = sneaky, 3 = normal,
/// 4 = loud; 0 is reserved for empty rooms and is not a style.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Style {
    /// Stands for about 5 s, takes one or two steps, repeats.
    Still,
    /// Quiet walking: slow, short steps, little heel impact.
    Sneaky,
    /// Ordinary walking.
    Normal,
    /// Heavy, stomping walk.
    Loud,
}

impl Style {
    /// All styles in class order.
    pub const ALL: [Style; 4] = [Style::Still, Style::Sneaky, Style::Normal, Style::Loud];

    /// The dataset's `classes` value (1..=4).
    pub fn class_index(self) -> u8 {
        match self {
            Style::Still => 1,
            Style::Sneaky => 2,
            Style::Normal => 3,
            Style::Loud => 4,
        }
    }

    /// The lowercase name used in clip folder names (`still`, `sneaky`, `normal`, `loud`).
    pub fn name(self) -> &'static str {
        match self {
            Style::Still => "still",
            Style::Sneaky => "sneaky",
            Style::Normal => "normal",
            Style::Loud => "loud",
        }
    }
}

impl fmt::Display for Style {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The error for a style name that is not one of the four.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown walking style {0:?} (expected still, sneaky, normal or loud)")]
pub struct UnknownStyle(pub String);

impl FromStr for Style {
    type Err = UnknownStyle;
    /// Any case, surrounding whitespace ignored (config files); clip names are lowercase.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Style::ALL
            .into_iter()
            .find(|st| st.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownStyle(s.to_string()))
    }
}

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

    /// The state spelled exactly `static` or `dynamic` (clip names are case-sensitive).
    pub fn from_name(s: &str) -> Option<RobotState> {
        RobotState::ALL.into_iter().find(|r| r.name() == s)
    }
}

impl fmt::Display for RobotState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a clip shows: a person moving in one of the four [`Style`]s, or an empty room. The
/// 4th field of a person clip name, `empty` in an empty-room name.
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
    /// The name spelling (`still`, `sneaky`, `normal`, `loud`, `empty`).
    pub fn as_str(self) -> &'static str {
        match self {
            Movement::Still => "still",
            Movement::Sneaky => "sneaky",
            Movement::Normal => "normal",
            Movement::Loud => "loud",
            Movement::Empty => "empty",
        }
    }

    /// The walking style, `None` for an empty room.
    pub fn style(self) -> Option<Style> {
        match self {
            Movement::Still => Some(Style::Still),
            Movement::Sneaky => Some(Style::Sneaky),
            Movement::Normal => Some(Style::Normal),
            Movement::Loud => Some(Style::Loud),
            Movement::Empty => None,
        }
    }

    /// The `classes` value: 0 for an empty room, else [`Style::class_index`].
    pub fn class_index(self) -> u8 {
        self.style().map_or(0, Style::class_index)
    }
}

impl From<Style> for Movement {
    fn from(s: Style) -> Self {
        match s {
            Style::Still => Movement::Still,
            Style::Sneaky => Movement::Sneaky,
            Style::Normal => Movement::Normal,
            Style::Loud => Movement::Loud,
        }
    }
}

impl fmt::Display for Movement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_classes_are_distinct() {
        for st in Style::ALL {
            assert_eq!(st.name().parse::<Style>().unwrap(), st);
            assert_eq!(Movement::from(st).as_str(), st.name());
            assert_eq!(Movement::from(st).class_index(), st.class_index());
        }
        let classes: Vec<u8> = Style::ALL.iter().map(|s| s.class_index()).collect();
        assert_eq!(classes, vec![1, 2, 3, 4]);
        assert!("tiptoe".parse::<Style>().is_err());
        assert_eq!(Movement::Empty.class_index(), 0);
        assert_eq!(Movement::Empty.as_str(), "empty");
        for r in RobotState::ALL {
            assert_eq!(RobotState::from_name(r.name()), Some(r));
        }
        assert_eq!(RobotState::from_name("Static"), None);
    }
}
