//! sneak-train's integration tests, one test binary (one link of burn and the crate).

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
