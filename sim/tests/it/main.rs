//! sneak-sim's integration tests, one test binary (one link of the crate and its dependencies).

mod capsule;
mod common;
mod determinism;
mod differential;
mod invalid_input;
mod late_field;
mod occluder;
mod physics;
mod render;
