//! The one seed scheme of sneak: every random draw, in every crate, comes from a stream named by
//! a master seed, a [`Tag`] (what is drawn, in words: `"gen/walk"`) and a path of indices (room,
//! recording, step, …):
//!
//! ```text
//! h₀ = mix(seed ⊕ mix(id(tag)))        id(tag) = FNV-1a-64 of the tag's name
//! hᵢ = mix(hᵢ₋₁ ⊕ mix(pᵢ + φ₂))        for each index pᵢ of the path
//! derive(seed, tag, path) = hₙ,   rng(seed, tag, path) = ChaCha8Rng::seed_from_u64(hₙ)
//! ```
//!
//! with `mix` SplitMix64's finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
//! generators", OOPSLA 2014) and φ₂ the second golden-ratio constant (so that index 0 is not a
//! fixed point of the chain). A stream depends on nothing but its three keys: not on the order
//! in which things are drawn, the thread that draws them or how many there are, which is what
//! makes a dataset bit-identical at any thread count, sharded or not, and lets any part of it
//! (a room, a recording, one footstep's sound) be regenerated alone. ChaCha8 and the mixing are
//! defined on `u64`s, so the streams are the same on every platform.
//!
//! Bulk noise — millions of Gaussian samples per recording (diffuse room noise drawn per
//! frequency bin, the mics' self-noise, the dry signals of fans) — comes from [`bulk`]: a
//! Xoshiro256++ generator (Blackman & Vigna, "Scrambled linear pseudorandom number generators",
//! ACM TOMS 47(4), 2021) seeded by one draw of the stream it serves. It is portable (defined on
//! `u64`s, its output pinned by its crate) and part of that stream, so the scheme above is
//! unchanged; it costs about a third of ChaCha8's time per Gaussian sample.
//!
//! Each crate names its tags in one place (`sneak_scenes::seed`, `sneak_footsteps::seed`,
//! `sneak_gen::seeds`, …) and lists them in a `TAGS` table; the workspace test
//! `seed_tags_are_distinct` checks that no two tags anywhere share a name or an id.
//!
//! ```
//! use rand::RngExt;
//! use sneak_seed::{Tag, rng};
//! const STEP: Tag = Tag::new("example/step");
//! let a: u64 = rng(7, STEP, &[3, 0]).random();
//! assert_eq!(a, rng(7, STEP, &[3, 0]).random::<u64>()); // the same keys, the same stream
//! assert_ne!(a, rng(7, STEP, &[0, 3]).random::<u64>()); // the path's order matters
//! ```

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The generator of bulk noise: see [`bulk`].
pub type BulkRng = Xoshiro256PlusPlus;

/// The name of a family of random streams (`"scenes/room"`, `"footsteps/step-sound"`): part of
/// every seed derived for it, so two tags never share a stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Tag {
    name: &'static str,
    id: u64,
}

impl Tag {
    /// A tag named `name` (by convention `crate/what`); its id is the FNV-1a-64 hash of the name.
    pub const fn new(name: &'static str) -> Tag {
        let bytes = name.as_bytes();
        let mut h = 0xCBF2_9CE4_8422_2325u64;
        let mut i = 0;
        while i < bytes.len() {
            h = (h ^ bytes[i] as u64).wrapping_mul(0x0000_0100_0000_01B3);
            i += 1;
        }
        Tag { name, id: h }
    }

    /// The tag's name.
    pub const fn name(self) -> &'static str {
        self.name
    }

    /// The tag's 64-bit id (the FNV-1a hash of its name).
    pub const fn id(self) -> u64 {
        self.id
    }
}

/// SplitMix64's finaliser: a bijective avalanche of a 64-bit word (every input bit flips each
/// output bit with probability ≈ ½). Also the hash for keyed, stateless draws (e.g. per image
/// source in `sneak-sim`'s randomized image method).
pub const fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of the stream `tag` at `path` under the master `seed`.
pub fn derive(seed: u64, tag: Tag, path: &[u64]) -> u64 {
    let mut h = mix(seed ^ mix(tag.id));
    for &p in path {
        h = mix(h ^ mix(p.wrapping_add(0x5851_F42D_4C95_7F2D)));
    }
    h
}

/// The ChaCha8 generator of the stream `tag` at `path` under the master `seed`.
pub fn rng(seed: u64, tag: Tag, path: &[u64]) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive(seed, tag, path))
}

/// A fast generator for bulk noise, seeded by one `u64` of `stream` (which moves on by it):
/// what it draws is as reproducible as the stream itself.
pub fn bulk<R: Rng + ?Sized>(stream: &mut R) -> BulkRng {
    Xoshiro256PlusPlus::seed_from_u64(stream.next_u64())
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Tag = Tag::new("test/a");
    const B: Tag = Tag::new("test/b");

    #[test]
    fn every_key_changes_the_seed() {
        let s = derive(1, A, &[0, 1]);
        assert_eq!(s, derive(1, A, &[0, 1]));
        assert_ne!(s, derive(2, A, &[0, 1]));
        assert_ne!(s, derive(1, B, &[0, 1]));
        assert_ne!(s, derive(1, A, &[1, 0]));
        assert_ne!(s, derive(1, A, &[0, 1, 0]));
        assert_ne!(derive(1, A, &[]), derive(1, A, &[0]));
    }

    /// The scheme is part of the dataset's bytes: pinned values catch an accidental change of
    /// the mixing, the hash or ChaCha8's seeding (a deliberate one records the new dataset hash).
    #[test]
    fn the_scheme_is_pinned() {
        assert_eq!(Tag::new("").id(), 0xCBF2_9CE4_8422_2325);
        assert_eq!(Tag::new("a").id(), 0xAF63_DC4C_8601_EC8C);
        assert_eq!(mix(0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(derive(0, Tag::new("a"), &[1]), 10_267_484_899_762_317_238);
        let first: u64 = rand::RngExt::random(&mut rng(0, Tag::new("a"), &[1]));
        assert_eq!(first, 5_271_633_656_338_464_589);
        let bulk_first: u64 = rand::RngExt::random(&mut bulk(&mut rng(0, Tag::new("a"), &[1])));
        assert_eq!(bulk_first, 510_666_103_144_005_501);
    }

    #[test]
    fn tags_keep_their_names() {
        assert_eq!(A.name(), "test/a");
        assert_ne!(A.id(), B.id());
    }
}
