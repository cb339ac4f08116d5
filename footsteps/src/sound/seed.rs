//! Per-step random streams derived from the master seed, the walker and the step index.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const TAG_STEP: u64 = u64::from_le_bytes(*b"sneakStp");
const TAG_RUSTLE: u64 = u64::from_le_bytes(*b"sneakRst");

fn derive(master_seed: u64, tag: u64, walker: u64, index: u64) -> ChaCha8Rng {
    let mut seed = [0u8; 32];
    for (chunk, word) in seed
        .chunks_exact_mut(8)
        .zip([master_seed, tag, walker, index])
    {
        chunk.copy_from_slice(&word.to_le_bytes());
    }
    ChaCha8Rng::from_seed(seed)
}

/// The RNG for step `step` of walker `walker` under `master_seed`.
///
/// A ChaCha8 generator keyed by the 32 bytes `master_seed ‖ "sneakStp" ‖ walker ‖ step`
/// (little-endian `u64`s), so every step's sound can be regenerated alone, in any order, on
/// any thread (fundsp-style structural seeding).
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
    derive(master_seed, TAG_STEP, walker, step)
}

/// The RNG for clothing-rustle segment `segment` of walker `walker`; a stream disjoint from
/// [`step_rng`]'s (different key tag).
///
/// - Allocates: nothing.
pub fn rustle_rng(master_seed: u64, walker: u64, segment: u64) -> ChaCha8Rng {
    derive(master_seed, TAG_RUSTLE, walker, segment)
}
