//! What the CSV readers and writers of the layout share: columns found by name, numbers that
//! must be finite, errors naming file, row, column and value, and rows written with Rust's
//! shortest round-trip float formatting (`Display`), `\n`-terminated.

use crate::error::{FormatError, Result};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// A float type labels can be read into: `f64` (the written precision) or `f32` (the trainer).
pub trait Float: Copy + PartialEq + PartialOrd + FromStr + fmt::Display + sealed::Sealed {
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// −1, the layout's "no value" for positions.
    const MINUS_ONE: Self;
    /// Neither NaN nor infinite.
    fn finite(self) -> bool;
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

impl Float for f32 {
    const ZERO: f32 = 0.0;
    const ONE: f32 = 1.0;
    const MINUS_ONE: f32 = -1.0;
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl Float for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const MINUS_ONE: f64 = -1.0;
    fn finite(self) -> bool {
        self.is_finite()
    }
}

/// An open CSV file with its header (names trimmed).
pub(crate) struct Table {
    pub path: PathBuf,
    pub headers: Vec<String>,
    pub reader: csv::Reader<std::fs::File>,
}

impl Table {
    /// Opens `path` and reads its header.
    pub fn open(path: &Path) -> Result<Table> {
        let csv_err = |source| FormatError::Csv {
            path: path.to_path_buf(),
            source,
        };
        let mut reader = csv::Reader::from_path(path).map_err(csv_err)?;
        let headers = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        Ok(Table {
            path: path.to_path_buf(),
            headers,
            reader,
        })
    }

    /// The index of column `name`, or `None`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.headers.iter().position(|h| h == name)
    }

    /// The index of column `name`; the error lists the columns there are.
    pub fn column(&self, name: &str) -> Result<usize> {
        self.find(name).ok_or_else(|| FormatError::Field {
            path: self.path.clone(),
            row: 0,
            field: name.into(),
            value: String::new(),
            why: format!(
                "column missing from the header (columns: {:?})",
                self.headers
            ),
        })
    }

    /// Every data row with its 1-based number; CSV errors name the file.
    pub fn rows(&mut self) -> impl Iterator<Item = Result<(usize, csv::StringRecord)>> + '_ {
        let path = self.path.clone();
        self.reader.records().enumerate().map(move |(i, r)| {
            r.map(|rec| (i + 1, rec))
                .map_err(|source| FormatError::Csv {
                    path: path.clone(),
                    source,
                })
        })
    }
}

/// A field of `rec` (trimmed; empty when the row is short).
pub(crate) fn text(rec: &csv::StringRecord, col: usize) -> &str {
    rec.get(col).unwrap_or("").trim()
}

/// A field error on `path`, data row `row`.
pub(crate) fn field_err(
    path: &Path,
    row: usize,
    field: &str,
    value: &str,
    why: String,
) -> FormatError {
    FormatError::Field {
        path: path.to_path_buf(),
        row,
        field: field.into(),
        value: value.into(),
        why,
    }
}

/// Parses a finite number: `nan`, `inf` and values beyond the type (`1e39` in `f32`) parse
/// as floats but are refused, naming the row, column and value.
pub(crate) fn number<F: Float>(path: &Path, row: usize, field: &str, v: &str) -> Result<F>
where
    F::Err: fmt::Display,
{
    match v.parse::<F>() {
        Ok(x) if x.finite() => Ok(x),
        Ok(x) => Err(field_err(
            path,
            row,
            field,
            v,
            format!("{x} is not a finite number"),
        )),
        Err(e) => Err(field_err(path, row, field, v, e.to_string())),
    }
}

/// An optional value as the tables write it: `Display`, or an empty field.
pub(crate) fn opt<T: fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}
