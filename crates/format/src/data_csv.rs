//! `OUT/data.csv`, the table the original code reads: one row per clip,
//! `path,person,centerpoint_x,depth,emptycond,classes`.
//!
//! * `path`: the clip folder ([`ClipName`](crate::ClipName)); its audio is `OUT/<path>/audio.wav`.
//! * `person`: 1 when a person is in the room, 0 for empty clips.
//! * `centerpoint_x`: the person's azimuth as a column of a 1440-px panorama
//!   ([`centerpoint_x`](crate::label::centerpoint_x)), −1 for empty clips.
//! * `depth`: horizontal distance robot centre → person (m), −1 where undefined.
//! * `emptycond`: the background-profile key (`…_emptycond`), resolved in
//!   `OUT/empty/<key>.wav`.
//! * `classes`: 0 empty, 1 still, 2 sneaky, 3 normal, 4 loud.

use crate::error::Result;
use crate::name::ClipName;
use crate::table::{Float, Table, field_err, number, text};
use serde::{Deserialize, Serialize};
use std::fmt::{self, Write as _};
use std::path::Path;

/// The header line of `data.csv` (with its newline).
pub const DATA_CSV_HEADER: &str = "path,person,centerpoint_x,depth,emptycond,classes\n";

/// One row of `data.csv` without the path: a clip's label as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipLabel {
    /// 1 when a person is in the room, 0 for empty clips.
    pub person: u8,
    /// Azimuth as a panorama column (px), or −1 for empty clips.
    pub centerpoint_x: f64,
    /// Horizontal distance robot centre → person (m), or −1 where undefined.
    pub depth: f64,
    /// The background-profile key (`…_emptycond`), resolved in `OUT/empty/<key>.wav`.
    pub emptycond: String,
    /// 0 empty, 1 still, 2 sneaky, 3 normal, 4 loud.
    pub classes: u8,
}

/// Appends the `data.csv` line of clip `path` labelled `l` to `out`.
pub fn write_data_row(out: &mut String, path: &str, l: &ClipLabel) {
    let _ = writeln!(
        out,
        "{},{},{},{},{},{}",
        path, l.person, l.centerpoint_x, l.depth, l.emptycond, l.classes
    );
}

impl ClipLabel {
    /// The row clip `path` labelled `self` reads back as from `data.csv`: every number goes
    /// through its written text, so a clip handed over in memory (streaming) carries the
    /// same `F` values as the same clip read from the table. Errors when `path` is not a
    /// clip name or a number does not parse as `F`.
    pub fn record<F: Float>(&self, path: &str) -> Result<DataRecord<F>>
    where
        F::Err: fmt::Display,
    {
        let here = Path::new("<in memory>");
        let num = |field: &str, v: f64| number::<F>(here, 0, field, &v.to_string());
        let name: ClipName = path
            .parse()
            .map_err(|e: crate::NameError| field_err(here, 0, "path", path, e.why))?;
        Ok(DataRecord {
            path: path.to_string(),
            name,
            person: self.person == 1,
            centerpoint_x: num("centerpoint_x", self.centerpoint_x)?,
            depth: num("depth", self.depth)?,
            emptycond: self.emptycond.clone(),
            classes: num("classes", f64::from(self.classes))?,
        })
    }
}

/// One row of `data.csv` as read, labels in `F` (`f64`, or `f32` as the trainer keeps them).
#[derive(Clone, Debug, PartialEq)]
pub struct DataRecord<F> {
    /// The `path` column as written (a recorded name may not be padded: use it to find the
    /// folder).
    pub path: String,
    /// The `path` column parsed.
    pub name: ClipName,
    /// The `person` column (0 or 1).
    pub person: bool,
    /// The `centerpoint_x` column (px); −1 when an empty clip's column is blank or not a number.
    pub centerpoint_x: F,
    /// The `depth` column (m); −1 when an empty clip's column is blank or not a number.
    pub depth: F,
    /// The `emptycond` column.
    pub emptycond: String,
    /// The `classes` column; 0 when the column or the value is absent.
    pub classes: F,
}

/// Reads a `data.csv` file (any Robot-Kidnapper-layout table: header names and values are
/// trimmed, extra columns ignored, `classes` optional).
///
/// Every path must parse as a [`ClipName`], `person` be 0 or 1, a person row's
/// `centerpoint_x` and `depth` and any `classes` value be finite numbers (in `F`); errors
/// name the file, row, column and value. An empty file (header only) reads as no rows.
pub fn read_data_csv<F: Float>(path: &Path) -> Result<Vec<DataRecord<F>>>
where
    F::Err: fmt::Display,
{
    let mut t = Table::open(path)?;
    let (cp, cperson, cx, cd, ce) = (
        t.column("path")?,
        t.column("person")?,
        t.column("centerpoint_x")?,
        t.column("depth")?,
        t.column("emptycond")?,
    );
    let cc = t.find("classes");
    let file = t.path.clone();
    let mut out = Vec::new();
    for r in t.rows() {
        let (row, rec) = r?;
        let num = |c: usize, field: &str| number::<F>(&file, row, field, text(&rec, c));
        let p = text(&rec, cp).to_string();
        let name: ClipName = p
            .parse()
            .map_err(|e: crate::NameError| field_err(&file, row, "path", &p, e.why))?;
        let person = match num(cperson, "person")? {
            v if v == F::ZERO => false,
            v if v == F::ONE => true,
            v => {
                return Err(field_err(
                    &file,
                    row,
                    "person",
                    &v.to_string(),
                    "must be 0 or 1".into(),
                ));
            }
        };
        let (centerpoint_x, depth) = if person {
            (num(cx, "centerpoint_x")?, num(cd, "depth")?)
        } else {
            (
                num(cx, "centerpoint_x").unwrap_or(F::MINUS_ONE),
                num(cd, "depth").unwrap_or(F::MINUS_ONE),
            )
        };
        let classes = match cc {
            Some(c) if !text(&rec, c).is_empty() => num(c, "classes")?,
            _ => F::ZERO,
        };
        out.push(DataRecord {
            path: p,
            name,
            person,
            centerpoint_x,
            depth,
            emptycond: text(&rec, ce).to_string(),
            classes,
        });
    }
    Ok(out)
}

#[cfg(test)]
#[path = "tables_tests.rs"]
mod tests;
