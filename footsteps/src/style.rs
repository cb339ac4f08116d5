//! Walking styles, as recorded in the Robot Kidnapper dataset.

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
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Style::ALL
            .into_iter()
            .find(|st| st.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownStyle(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_classes_are_distinct() {
        for st in Style::ALL {
            assert_eq!(st.name().parse::<Style>().unwrap(), st);
        }
        let classes: Vec<u8> = Style::ALL.iter().map(|s| s.class_index()).collect();
        assert_eq!(classes, vec![1, 2, 3, 4]);
        assert!("tiptoe".parse::<Style>().is_err());
    }
}
