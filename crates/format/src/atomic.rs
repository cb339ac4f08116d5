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
    write_atomic_parts_seen(path, parts, |_| {})
}

/// Bytes handed to the file system per write by [`write_atomic_parts_seen`]: small enough to
/// stay in a core's cache between `seen` and the kernel's copy.
const WRITE_PIECE: usize = 128 * 1024;

/// [`write_atomic_parts`], showing `seen` every piece of the file, in order, just before it is
/// written: a digest of the file (its SHA-256, say) reads the bytes while the kernel's copy
/// finds them in cache, instead of a second pass over memory.
pub fn write_atomic_parts_seen(
    path: &Path,
    parts: &[&[u8]],
    mut seen: impl FnMut(&[u8]),
) -> Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(|e| FormatError::io(parent, e))?;
    }
    let tmp = partial_name(path);
    let mut f = fs::File::create(&tmp).map_err(|e| FormatError::io(&tmp, e))?;
    for piece in parts.iter().flat_map(|p| p.chunks(WRITE_PIECE)) {
        seen(piece);
        if let Err(e) = f.write_all(piece) {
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

    /// `seen` gets the file's bytes in order, in pieces of at most [`WRITE_PIECE`], and the
    /// file holds exactly them.
    #[test]
    fn seen_pieces_are_the_files_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c").join("big.bin");
        let head = b"RIFF....";
        let body: Vec<u8> = (0..3 * WRITE_PIECE + 17)
            .map(|i| (i * 7 % 251) as u8)
            .collect();
        let mut seen = Vec::new();
        let mut largest = 0;
        write_atomic_parts_seen(&path, &[head, &body], |b| {
            largest = largest.max(b.len());
            seen.extend_from_slice(b);
        })
        .unwrap();
        let file = fs::read(&path).unwrap();
        assert_eq!(file.len(), head.len() + body.len());
        assert_eq!(seen, file);
        assert_eq!(largest, WRITE_PIECE);
        assert!(!partial_name(&path).exists());
    }
}
