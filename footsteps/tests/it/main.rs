//! sneak-footsteps' integration tests, one test binary (one link of the crate and its dependencies).

mod sound_bank;
mod sound_synth;
mod walk_props;
