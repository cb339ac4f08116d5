//! Seed derivation: every random draw in sneak comes from one master seed.
//!
//! A sub-seed is a hash of the master seed and a path of integers (stream id, walker index,
//! step index, …), so any part of a scene can be regenerated on its own, in any order.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Stream ids used by this crate (other crates pick ids ≥ 100).
pub mod stream {
    /// Room size, materials, furniture.
    pub const ROOM: u64 = 1;
    /// Robot start pose and motion plan.
    pub const ROBOT: u64 = 2;
    /// Per-mic gain and position jitter.
    pub const MICS: u64 = 3;
    /// The room's target reverberation time (furnishing absorption).
    pub const REVERB: u64 = 4;
}

/// SplitMix64 finaliser: a bijective avalanche of a 64-bit word.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A sub-seed of `master` for the path `parts` (order matters).
pub fn derive_seed(master: u64, parts: &[u64]) -> u64 {
    parts.iter().fold(mix(master), |h, p| mix(h ^ mix(*p)))
}

/// A ChaCha8 generator for the sub-seed of `master` and `parts`.
pub fn rng_for(master: u64, parts: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive_seed(master, parts))
}

/// A uniform draw in `[span[0], span[1]]` that never panics (a degenerate span returns its
/// lower end).
pub fn uniform<R: rand::Rng + ?Sized>(rng: &mut R, span: [f64; 2]) -> f64 {
    use rand::RngExt;
    span[0] + (span[1] - span[0]) * rng.random::<f64>()
}
