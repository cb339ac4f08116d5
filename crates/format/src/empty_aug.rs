//! `OUT/empty/empty_aug.csv`: the long empty-room recordings (the original's
//! `--empty_data_dir`), `path,length`: a WAV path relative to `OUT/empty/` and its length (s).

use crate::error::Result;
use crate::table::{Table, field_err, number, text};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// The header line of `empty/empty_aug.csv` (with its newline).
pub const EMPTY_AUG_CSV_HEADER: &str = "path,length\n";

/// One row of `empty/empty_aug.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EmptyAugRow {
    /// The recording, relative to the `empty/` folder (`<emptycond>.wav`).
    pub path: String,
    /// Its length (s).
    pub length: f64,
}

impl EmptyAugRow {
    /// Appends the row's line (the length in shortest round-trip form).
    pub fn write_line(&self, out: &mut String) {
        let _ = writeln!(out, "{},{}", self.path, self.length);
    }
}

/// Reads an `empty_aug.csv` file (values trimmed, extra columns ignored); `length` must be a
/// finite number. Errors name the file, row, column and value.
pub fn read_empty_aug_csv(path: &Path) -> Result<Vec<EmptyAugRow>> {
    let mut t = Table::open(path)?;
    let (cp, cl) = (t.column("path")?, t.column("length")?);
    let file = t.path.clone();
    let mut out = Vec::new();
    for r in t.rows() {
        let (row, rec) = r?;
        let p = text(&rec, cp);
        if p.is_empty() {
            return Err(field_err(&file, row, "path", p, "is empty".into()));
        }
        out.push(EmptyAugRow {
            path: p.to_string(),
            length: number(&file, row, "length", text(&rec, cl))?,
        });
    }
    Ok(out)
}
