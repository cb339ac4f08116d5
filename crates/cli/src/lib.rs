//! `sneak-cli`: the process-level policy both binaries share (as ripgrep's `grep-cli` does for
//! its tools), so that `sneak-gen` and `sneak-train` fail the same way.
//!
//! - **Exit status**: 0 when the command succeeded; [`EXIT_FAILURE`] (1) when it failed — bad
//!   input, I/O, a numeric failure —; 2 for a command line that does not parse (clap prints the
//!   usage and exits with 2 itself, before any work).
//! - **Error report** on stderr: `error: <message>`, then one `  caused by: <cause>` line per
//!   cause of the chain that the message does not already contain ([`error_lines`]).
//! - **SIGPIPE**: restored to the default action ([`restore_sigpipe`]), so `sneak-gen inspect D |
//!   head` ends quietly instead of panicking in `println!`.
//! - **Freed memory kept** for the next recording ([`keep_freed_memory`]).
#![deny(missing_docs)]

use std::process::ExitCode;

/// Exit status of a command that failed (after its arguments parsed).
pub const EXIT_FAILURE: u8 = 1;

/// Exit status clap uses for a command line that does not parse.
pub const EXIT_USAGE: u8 = 2;

/// Rust ignores SIGPIPE, so `println!` into a closed pipe panics. Restore the default action:
/// the process ends quietly, as Unix tools do. Call first in `main`.
pub fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// A render allocates and frees blocks of 1–30 MB per recording (spectra, signals, RIR
/// spectra). glibc maps each such block fresh and unmaps it on free, so every recording
/// page-faulted its memory in again: `sneak-gen bench` took 258,000 page faults and ≈ 1.4 s
/// of kernel time, 53,000 and ≈ 1.0 s with blocks up to 32 MiB served from the heap and
/// freed memory kept there. Call first in `main`. Nothing elsewhere (other allocators, other
/// systems).
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two of glibc's malloc parameters (32 MiB is the largest
    // mmap threshold it accepts); called before any other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 1 << 30);
    }
}

/// The lines of the error report: `error: …`, then each cause not already in the line above
/// (thiserror messages often embed their source, so a chain would repeat itself).
pub fn error_lines(e: &anyhow::Error) -> Vec<String> {
    let mut shown = e.to_string();
    let mut lines = vec![format!("error: {shown}")];
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !shown.contains(&c) {
            lines.push(format!("  caused by: {c}"));
            shown = c;
        }
    }
    lines
}

/// The exit status of `result`, with the error report printed to stderr on failure.
pub fn finish(result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            for line in error_lines(&e) {
                eprintln!("{line}");
            }
            ExitCode::from(EXIT_FAILURE)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::error_lines;
    use anyhow::Context;

    #[test]
    fn the_report_names_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let e = Err::<(), _>(io)
            .context("reading data/a.wav")
            .context("loading the test room")
            .unwrap_err();
        assert_eq!(
            error_lines(&e),
            [
                "error: loading the test room",
                "  caused by: reading data/a.wav",
                "  caused by: no such file"
            ]
        );
        // A message that already quotes its cause does not print it again.
        let inner = anyhow::anyhow!("bad value 3");
        let e = inner.context("config: bad value 3 in field x");
        assert_eq!(error_lines(&e), ["error: config: bad value 3 in field x"]);
    }
}
