//! The random streams of walks and footstep sounds, in the workspace's one seed scheme
//! ([`sneak_seed`]). A walker is whoever walks (in a dataset: the recording index), so a step's
//! sound is a function of (master seed, walker, step index) alone: it can be regenerated on its
//! own, in any order, on any thread — `sneak-gen footsteps --seed S --walker W` renders exactly
//! the dry steps of recording W of a dataset generated with seed S.

use rand_chacha::ChaCha8Rng;
use sneak_seed::{Tag, rng};

/// A walk's path and gait draws (path: walker, planning attempt).
pub const WALK: Tag = Tag::new("footsteps/walk");
/// One footstep's sound (path: walker, step index).
pub const STEP_SOUND: Tag = Tag::new("footsteps/step-sound");
/// One clothing-rustle segment (path: walker, segment index).
pub const RUSTLE: Tag = Tag::new("footsteps/rustle");

/// Every tag of this crate (checked for clashes across the workspace).
pub const TAGS: &[Tag] = &[WALK, STEP_SOUND, RUSTLE];

/// The RNG for step `step` of walker `walker` under `master_seed`: the stream
/// [`STEP_SOUND`] at `[walker, step]`.
///
/// - Allocates: nothing.
///
/// ```
/// use rand::RngExt;
/// use sneak_footsteps::sound::step_rng;
/// let a: u64 = step_rng(1, 0, 5).random();
/// assert_eq!(a, step_rng(1, 0, 5).random::<u64>());
/// assert_ne!(a, step_rng(1, 0, 6).random::<u64>());
/// ```
pub fn step_rng(master_seed: u64, walker: u64, step: u64) -> ChaCha8Rng {
    rng(master_seed, STEP_SOUND, &[walker, step])
}

/// The RNG for clothing-rustle segment `segment` of walker `walker`: the stream [`RUSTLE`],
/// disjoint from [`step_rng`]'s.
///
/// - Allocates: nothing.
pub fn rustle_rng(master_seed: u64, walker: u64, segment: u64) -> ChaCha8Rng {
    rng(master_seed, RUSTLE, &[walker, segment])
}
