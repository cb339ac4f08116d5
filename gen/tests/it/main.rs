//! sneak-gen's integration tests, one test binary (one link of the crate and its dependencies).

mod bad_input;
mod closed_pipe;
mod exit_status;
mod footsteps_reproduce;
mod recorded_noise;
mod rir_cli;
mod room_events;
