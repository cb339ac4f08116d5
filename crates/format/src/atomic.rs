//! Files that appear whole or not at all.
//!
//! Every file of a dataset goes to a temporary name in the same folder and is then renamed
//! over its final name: a rename within one file system is atomic, so a reader (or a resumed
//! run) never sees half a file, whatever moment the process was killed at.

use crate::error::{FormatError, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The temporary name used while `path` is being written: `.<name>.partial` beside it.
///
/// Leftovers with this suffix are what a killed run leaves behind; sneak-gen's `--resume`
/// ignores and overwrites them.
pub fn partial_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Writes `bytes` to `path` atomically (temporary file, fsync-free rename).
///
/// Creates the parent folder if needed. Errors name the path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_parts(path, &[bytes])
}

/// [`write_atomic`] of the concatenation of `parts` (no copy into one buffer).
pub fn write_atomic_parts(path: &Path, parts: &[&[u8]]) -> Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(|e| FormatError::io(parent, e))?;
    }
    let tmp = partial_name(path);
    let mut f = fs::File::create(&tmp).map_err(|e| FormatError::io(&tmp, e))?;
    for part in parts {
        if let Err(e) = f.write_all(part) {
            // A full disk or a size limit: leave no partial file behind.
            drop(f);
            let _ = fs::remove_file(&tmp);
            return Err(FormatError::io(path, e));
        }
    }
    drop(f);
    fs::rename(&tmp, path).map_err(|e| FormatError::io(path, e))
}

/// Copies `from` to `to` atomically: a hard link when the file system allows, else a copy, to
/// the temporary name, then renamed. Creates the parent folder if needed.
pub fn copy_atomic(from: &Path, to: &Path) -> Result<()> {
    if let Some(parent) = to.parent() {
        fs::create_dir_all(parent).map_err(|e| FormatError::io(parent, e))?;
    }
    let tmp = partial_name(to);
    let _ = fs::remove_file(&tmp);
    if fs::hard_link(from, &tmp).is_err() {
        fs::copy(from, &tmp).map_err(|e| FormatError::io(from, e))?;
    }
    fs::rename(&tmp, to).map_err(|e| FormatError::io(to, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_and_copies_leave_no_partial_file() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("x").join("a.txt");
        write_atomic_parts(&a, &[b"ab", b"c"]).unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"abc");
        assert!(!partial_name(&a).exists());
        assert_eq!(partial_name(&a).file_name().unwrap(), ".a.txt.partial");
        let b = dir.path().join("y").join("b.txt");
        copy_atomic(&a, &b).unwrap();
        assert_eq!(fs::read(&b).unwrap(), b"abc");
        assert!(!partial_name(&b).exists());
        let e = copy_atomic(&dir.path().join("missing"), &b).unwrap_err();
        assert!(e.to_string().contains("missing"), "{e}");
    }
}
