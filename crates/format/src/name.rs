//! Clip folder names: `date_room_participant_style_robot_take_idx` (7 fields) for people,
//! `date_room_empty_robot_take_idx` (6 fields) for empty rooms ([`ClipName`]). The original
//! code splits them on `_`, so no field may contain one; rooms use hyphens
//! ([`check_name_field`]). The take and the clip index are [`NameIndex`]es: text, as the
//! original treats them, ordered by their number where they are one.

use crate::class::{Movement, RobotState, Style};
use std::cmp::Ordering;
use std::fmt;
use std::str::FromStr;

/// The take or clip-index field of a clip name. The original code never interprets these
/// fields (it splits the name on `_` and keeps the parts as text), so neither does the reader:
/// any non-empty text is accepted (`t0`, `0013`, `12b`) and written back unchanged.
/// Ordering follows the number where both fields are whole numbers (`2` < `10`), the text
/// otherwise (numbers before text), so recorded takes sort as they were recorded.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct NameIndex {
    text: String,
}

impl NameIndex {
    /// The field as `n` without padding (`2`).
    pub fn number(n: u32) -> NameIndex {
        NameIndex {
            text: n.to_string(),
        }
    }
    /// The field as `n` zero-padded to `width` digits (`0013`), as sneak-gen writes indices.
    pub fn padded(n: u32, width: usize) -> NameIndex {
        NameIndex {
            text: format!("{n:0width$}"),
        }
    }
    /// The field as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }
    /// Its value when the field is a whole number (padded or not), else `None`.
    pub fn value(&self) -> Option<u64> {
        if self.text.bytes().all(|b| b.is_ascii_digit()) {
            self.text.parse().ok()
        } else {
            None
        }
    }
}

impl fmt::Display for NameIndex {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl Ord for NameIndex {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self.value(), other.value()) {
            (Some(a), Some(b)) => a.cmp(&b).then_with(|| self.text.cmp(&other.text)),
            (Some(_), None) => Ordering::Less,
            (None, Some(_)) => Ordering::Greater,
            (None, None) => self.text.cmp(&other.text),
        }
    }
}

impl PartialOrd for NameIndex {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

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
/// [`Display`](fmt::Display) writes the fields as they are held (sneak-gen pads the index to 4
/// digits, [`NameIndex::padded`]); [`FromStr`] reads any Robot-Kidnapper-layout name (a
/// trailing `/` ignored), so a parsed name writes back the same text.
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
    /// Take within (room, participant, style, robot): a number in sneak's data, any text in a
    /// recorded dataset.
    pub take: NameIndex,
    /// Clip index on the 4 Hz grid within the take (text as well, see [`NameIndex`]).
    pub idx: NameIndex,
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
                "{}_{}_{}_{}_{}_{}_{}",
                self.date, self.room, who, style, self.robot, self.take, self.idx
            ),
            None => write!(
                f,
                "{}_{}_empty_{}_{}_{}",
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
        // Take and index stay text (the original never reads them as numbers).
        let index = |x: &str| NameIndex { text: x.into() };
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
            take: index(f[k + 1]),
            idx: index(f[k + 2]),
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
            take: NameIndex::number(2),
            idx: NameIndex::padded(13, 4),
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
        assert_eq!((p.take.value(), p.idx.value()), (Some(2), Some(117)));
        let e: ClipName = "20230101_howey-l4_empty_static_1_5/".parse().unwrap();
        assert_eq!(e.movement(), Movement::Empty);
        assert_eq!(e.bucket(), "empty_static");
        for (bad, why) in [
            ("a_b_c", "found 3"),
            ("d_r_p_jog_static_1_2", "jog"),
            ("d_r_p_loud_parked_1_2", "parked"),
            ("d_r_full_static_1_2", "full"),
            ("d__empty_static_1_2", "empty"),
        ] {
            let e = bad.parse::<ClipName>().unwrap_err().to_string();
            assert!(e.contains(bad) && e.contains(why), "{e}");
        }
    }

    #[test]
    fn take_and_index_are_text_as_the_original_reads_them() {
        // The original splits on `_` and never parses these two fields: neither may we refuse them.
        for name in [
            "20230101_cherry-320_p01_sneaky_dynamic_t0_117",
            "20230101_cherry-320_p01_sneaky_dynamic_2_0117b",
            "20230101_howey-l4_empty_static_take-A_x",
        ] {
            let n: ClipName = name.parse().unwrap();
            assert_eq!(n.to_string(), name, "a parsed name writes back unchanged");
        }
        let n: ClipName = "d_r_p_loud_static_t0_5".parse().unwrap();
        assert_eq!((n.take.as_str(), n.take.value()), ("t0", None));
        assert_eq!(n.idx.value(), Some(5));
        // Numbers order by value (padded or not), before text; text orders as text.
        let mut v: Vec<NameIndex> = ["10", "t1", "2", "0003", "a", "1"]
            .iter()
            .map(|t| NameIndex {
                text: t.to_string(),
            })
            .collect();
        v.sort();
        let got: Vec<&str> = v.iter().map(|x| x.as_str()).collect();
        assert_eq!(got, ["1", "2", "0003", "10", "a", "t1"]);
        assert_eq!(NameIndex::padded(7, 4).to_string(), "0007");
        assert_eq!(NameIndex::padded(7, 4).value(), Some(7));
    }
}
