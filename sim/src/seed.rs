//! The simulator's random streams, in the workspace's one seed scheme ([`sneak_seed`]).
//!
//! The simulator draws nothing unless asked: the randomized image method keys its jitter by the
//! caller's seed and each image's lattice indices, and the reverberant tail's noise bank is a
//! fixed stream per mic, offset by the caller's seed.

use sneak_seed::Tag;

/// Per-image jitter of the randomized image method (path: the image's three lattice keys).
pub const RANDOM_ISM: Tag = Tag::new("sim/random-ism");
/// The reverberant tail's noise bank of one mic (path: mic index); fixed, not the caller's seed.
pub const TAIL_BANK: Tag = Tag::new("sim/tail-bank");
/// Where in its bank a mic's tail starts (path: mic index; seed: `RirOptions` tail seed).
pub const TAIL_OFFSET: Tag = Tag::new("sim/tail-offset");

/// Every tag of this crate (checked for clashes across the workspace).
pub const TAGS: &[Tag] = &[RANDOM_ISM, TAIL_BANK, TAIL_OFFSET];
