//! sneak-train's integration tests, one test binary (one link of burn and the crate).

use std::process::Command;

/// Runs the `sneak-train` binary: (exit code, stderr).
pub(crate) fn sneak_train_status(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-train"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the `sneak-train` binary, which must succeed: its stdout.
pub(crate) fn sneak_train(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_sneak-train"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "sneak-train {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

// Needs the generator: built with `--features ablate` (as `cargo test --workspace` does).
#[cfg(feature = "ablate")]
mod ablate;
mod checkpoint;
mod closed_pipe;
mod doa_golden;
mod e2e;
mod exit_status;
mod finetune_cli;
mod reader;
// burn's wgpu backend against flex: built with `--features wgpu`, needs a Vulkan driver.
#[cfg(feature = "wgpu")]
mod wgpu;
