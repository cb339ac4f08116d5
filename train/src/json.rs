//! JSON files of a run (config, summary, eval, checkpoints): read with the file named in the
//! error, written through `sneak_format::write_atomic` (`.NAME.partial`, then rename) so a killed
//! run leaves no torn file.

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// Reads a JSON file; a parse error names the file.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(p: &Path) -> Result<T> {
    let s = std::fs::read_to_string(p).map_err(Error::io(p))?;
    serde_json::from_str(&s).map_err(|e| Error::Config {
        path: p.into(),
        msg: e.to_string(),
    })
}

/// Writes `v` as pretty JSON to `p` atomically (the format crate's one atomic writer).
pub(crate) fn write_json<T: Serialize>(p: &Path, v: &T) -> Result<()> {
    let s = serde_json::to_string_pretty(v).map_err(|source| Error::Json {
        path: p.to_path_buf(),
        source,
    })?;
    Ok(sneak_format::write_atomic(p, s.as_bytes())?)
}
