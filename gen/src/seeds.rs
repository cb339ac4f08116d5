//! Seed derivation: one master seed, an independent portable stream per thing drawn.
//!
//! Every random draw in a dataset comes from a `ChaCha8Rng` seeded by [`derive`] from the
//! master seed and a path of tags (what is being drawn, room index, recording index, …). The
//! streams do not depend on the order in which recordings are rendered or on the thread that
//! renders them, which is what makes the output bit-identical at any thread count and equal
//! between sharded and unsharded runs.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a derived stream is used for; the discriminant is part of the seed path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Stream {
    /// The room's scene (size, materials, furniture, mic gains).
    Scene = 1,
    /// The room's noise character (ambient and robot self-noise).
    RoomNoise = 2,
    /// The room's participants (shoes, gait scale).
    Participants = 3,
    /// Everything inside one recording (robot path, walk, steps, noise samples, PNR).
    Recording = 4,
    /// What the recordings of one bucket (style × robot state) share across rooms: the
    /// offset of their stratified start directions.
    Bucket = 5,
}

/// SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a bijective 64-bit mix with good avalanche.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed for `stream` under `master` at `path` (e.g. `[room, recording]`).
pub fn derive(master: u64, stream: Stream, path: &[u64]) -> u64 {
    let mut h = mix(master ^ mix(stream as u64));
    for &p in path {
        h = mix(h ^ mix(p.wrapping_add(0x5851_F42D_4C95_7F2D)));
    }
    h
}

/// A ChaCha8 generator for `stream` at `path`.
pub fn rng(master: u64, stream: Stream, path: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive(master, stream, path))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_and_streams_give_distinct_seeds() {
        let a = derive(1, Stream::Recording, &[0, 1]);
        assert_ne!(a, derive(1, Stream::Recording, &[1, 0]));
        assert_ne!(a, derive(1, Stream::Scene, &[0, 1]));
        assert_ne!(a, derive(2, Stream::Recording, &[0, 1]));
        assert_eq!(a, derive(1, Stream::Recording, &[0, 1]));
    }
}
