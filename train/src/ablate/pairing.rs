//! Are two datasets paired? [`check_paired`] compares their `meta/clips.csv` column by column.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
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

/// Compares `a/meta/clips.csv` with `b/meta/clips.csv` column by column: clip paths, the person's
/// and robot's positions, azimuth, range, footstep count, person-to-noise and self-noise draws,
/// scene and participant. Errors when the files cannot be read or have different rows.
pub fn check_paired(a: &Path, b: &Path) -> Result<PairCheck> {
    let read = |d: &Path| -> Result<(Vec<String>, Vec<Vec<String>>)> {
        let p = d.join("meta").join("clips.csv");
        let mut r = csv::Reader::from_path(&p).map_err(|source| Error::Csv {
            path: p.clone(),
            source,
        })?;
        let h = r
            .headers()
            .map_err(|source| Error::Csv {
                path: p.clone(),
                source,
            })?
            .iter()
            .map(String::from)
            .collect();
        let mut rows = Vec::new();
        for rec in r.records() {
            rows.push(
                rec.map_err(|source| Error::Csv {
                    path: p.clone(),
                    source,
                })?
                .iter()
                .map(String::from)
                .collect(),
            );
        }
        Ok((h, rows))
    };
    let (ha, ra) = read(a)?;
    let (hb, rb) = read(b)?;
    if ha != hb || ra.len() != rb.len() {
        return Err(Error::Empty(format!(
            "{} and {} are not paired: {} vs {} clips (or different columns)",
            a.display(),
            b.display(),
            ra.len(),
            rb.len()
        )));
    }
    let mut diff = Vec::new();
    for (j, col) in ha.iter().enumerate() {
        if ra.iter().zip(&rb).any(|(x, y)| x.get(j) != y.get(j)) {
            diff.push(col.clone());
        }
    }
    Ok(PairCheck {
        clips: ra.len(),
        differing_columns: diff,
    })
}
