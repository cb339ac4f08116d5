//! Are two datasets paired? [`check_paired`] compares their `meta/clips.csv` column by column.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use sneak_format::read_clips_csv;
use std::path::Path;

/// The result of comparing two datasets' `meta/clips.csv`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct PairCheck {
    /// Clips compared.
    pub clips: usize,
    /// Columns that differ somewhere (empty = paired).
    pub differing_columns: Vec<String>,
}

impl PairCheck {
    /// Same clips with the same geometry and draws.
    pub fn paired(&self) -> bool {
        self.differing_columns.is_empty()
    }
}

/// Compares `a/meta/clips.csv` with `b/meta/clips.csv` column by column (read through
/// `sneak-format`'s schema): clip paths, the person's and robot's positions, azimuth, range,
/// footstep count, person-to-noise and self-noise draws, scene and participant. Errors when
/// the files cannot be read or have different rows.
pub fn check_paired(a: &Path, b: &Path) -> Result<PairCheck> {
    let read = |d: &Path| -> Result<Vec<serde_json::Map<String, serde_json::Value>>> {
        let rows = read_clips_csv(&d.join("meta").join("clips.csv"))?;
        rows.iter()
            .map(|r| match serde_json::to_value(r) {
                Ok(serde_json::Value::Object(m)) => Ok(m),
                _ => Err(Error::Internal("a clips.csv row is not a record".into())),
            })
            .collect()
    };
    let (ra, rb) = (read(a)?, read(b)?);
    if ra.len() != rb.len() {
        return Err(Error::Empty(format!(
            "{} and {} are not paired: {} vs {} clips",
            a.display(),
            b.display(),
            ra.len(),
            rb.len()
        )));
    }
    let columns: Vec<&String> = ra.first().map(|m| m.keys().collect()).unwrap_or_default();
    let diff = columns
        .into_iter()
        .filter(|col| ra.iter().zip(&rb).any(|(x, y)| x.get(*col) != y.get(*col)))
        .cloned()
        .collect();
    Ok(PairCheck {
        clips: ra.len(),
        differing_columns: diff,
    })
}
