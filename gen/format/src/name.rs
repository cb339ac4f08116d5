//! Clip folder names: `date_room_participant_style_robot_take_idx` (7 fields) for people,
//! `date_room_empty_robot_take_idx` (6 fields) for empty rooms ([`ClipName`]). The original
//! code splits them on `_`, so no field may contain one; rooms use hyphens
//! ([`check_name_field`]).

use crate::class::{Movement, RobotState, Style};
use std::fmt;
use std::str::FromStr;

/// A clip folder name that does not parse, or a name field the layout forbids.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("clip name {value:?}: {why}")]
pub struct NameError {
    /// The name (or field) as given.
    pub value: String,
    /// What is wrong with it.
    pub why: String,
}

/// The parts of a clip folder name.
///
/// [`Display`](fmt::Display) writes the name as sneak-gen does (the index zero-padded to 4
/// digits); [`FromStr`] reads any Robot-Kidnapper-layout name (padded or not, a trailing `/`
/// ignored). A recorded name may not be padded: keep the `path` string to find its folder.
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

impl ClipName {
    /// The movement class: the person's style, or [`Movement::Empty`].
    pub fn movement(&self) -> Movement {
        self.person
            .as_ref()
            .map_or(Movement::Empty, |(_, s)| Movement::from(*s))
    }

    /// The participant id, `None` for empty-room clips.
    pub fn participant(&self) -> Option<&str> {
        self.person.as_ref().map(|(p, _)| p.as_str())
    }

    /// The evaluation bucket: `{movement}_{robot}`, e.g. `sneaky_static` or `empty_dynamic`.
    pub fn bucket(&self) -> String {
        format!("{}_{}", self.movement(), self.robot)
    }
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

impl FromStr for ClipName {
    type Err = NameError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: String| NameError {
            value: s.to_string(),
            why,
        };
        let f: Vec<&str> = s.trim_end_matches('/').split('_').collect();
        if f.len() != 7 && f.len() != 6 {
            return Err(bad(format!(
                "expected 7 (person) or 6 (empty) `_`-separated fields, found {}",
                f.len()
            )));
        }
        if let Some(i) = f.iter().position(|x| x.is_empty()) {
            return Err(bad(format!("field {} is empty", i + 1)));
        }
        let robot = |x: &str| {
            RobotState::from_name(x).ok_or_else(|| {
                bad(format!(
                    "robot field {x:?} is neither `static` nor `dynamic`"
                ))
            })
        };
        let number = |what: &str, x: &str| {
            x.parse::<u32>()
                .map_err(|_| bad(format!("{what} field {x:?} is not a whole number")))
        };
        let person = if f.len() == 7 {
            let style = Style::ALL
                .into_iter()
                .find(|st| st.name() == f[3])
                .ok_or_else(|| {
                    bad(format!(
                        "movement field {:?} is not still|sneaky|normal|loud",
                        f[3]
                    ))
                })?;
            Some((f[2].to_string(), style))
        } else if f[2] == "empty" {
            None
        } else {
            return Err(bad(format!(
                "6-field name must have `empty` as 3rd field, found {:?}",
                f[2]
            )));
        };
        let k = f.len() - 3;
        Ok(ClipName {
            date: f[0].into(),
            room: f[1].into(),
            person,
            robot: robot(f[k])?,
            take: number("take", f[k + 1])?,
            idx: number("index", f[k + 2])?,
        })
    }
}

/// Checks a name field (date, room, participant) for the characters the layout forbids:
/// it must be non-empty ASCII letters, digits and hyphens.
pub fn check_name_field(value: &str) -> Result<(), NameError> {
    if value.is_empty() || !value.chars().all(|c| c.is_ascii_alphanumeric() || c == '-') {
        return Err(NameError {
            value: value.to_string(),
            why: "must be non-empty ASCII letters, digits and hyphens (no underscores: the dataset's names split on '_')".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_into_seven_or_six_fields_and_round_trip() {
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
        assert_eq!(s.parse::<ClipName>().unwrap(), n);
        assert_eq!(n.bucket(), "sneaky_dynamic");
        n.person = None;
        assert_eq!(n.to_string().split('_').count(), 6);
        assert!(n.to_string().contains("_empty_dynamic_"));
        assert_eq!(n.to_string().parse::<ClipName>().unwrap(), n);
        assert_eq!(n.bucket(), "empty_dynamic");
        assert!(check_name_field("room_a").is_err());
        assert!(check_name_field("").is_err());
        assert!(check_name_field("room-a").is_ok());
    }

    #[test]
    fn recorded_names_parse_and_bad_ones_name_the_value() {
        let p: ClipName = "20230101_cherry-320_p01_sneaky_dynamic_2_117"
            .parse()
            .unwrap();
        assert_eq!(p.room, "cherry-320");
        assert_eq!(p.movement(), Movement::Sneaky);
        assert_eq!(p.robot, RobotState::Dynamic);
        assert_eq!((p.take, p.idx), (2, 117));
        let e: ClipName = "20230101_howey-l4_empty_static_1_5/".parse().unwrap();
        assert_eq!(e.movement(), Movement::Empty);
        assert_eq!(e.bucket(), "empty_static");
        for (bad, why) in [
            ("a_b_c", "found 3"),
            ("d_r_p_jog_static_1_2", "jog"),
            ("d_r_p_loud_parked_1_2", "parked"),
            ("d_r_full_static_1_2", "full"),
            ("d_r_empty_static_x_2", "take"),
            ("d__empty_static_1_2", "empty"),
        ] {
            let e = bad.parse::<ClipName>().unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains(why), "{e}");
        }
    }
}
