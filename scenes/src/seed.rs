//! The scene's random streams, in the workspace's one seed scheme ([`sneak_seed`]): a scene is a
//! function of its seed, each part drawn from its own stream so that any part can be redrawn alone
//! and a new draw in one part leaves the others as they were.

use sneak_seed::Tag;

/// Room size, materials, furniture.
pub const ROOM: Tag = Tag::new("scenes/room");
/// Robot start pose and motion plan.
pub const ROBOT: Tag = Tag::new("scenes/robot");
/// Per-mic gain and position jitter.
pub const MICS: Tag = Tag::new("scenes/mics");
/// The room's target reverberation time (furnishing absorption).
pub const REVERB: Tag = Tag::new("scenes/reverb");
/// The mics' capsules (per-band pattern and response), when drawn.
pub const CAPSULES: Tag = Tag::new("scenes/capsules");

/// Every tag of this crate (checked for clashes across the workspace).
pub const TAGS: &[Tag] = &[ROOM, ROBOT, MICS, REVERB, CAPSULES];

/// A uniform draw in `[span[0], span[1]]` that never panics (a degenerate span returns its
/// lower end).
pub fn uniform<R: rand::Rng + ?Sized>(rng: &mut R, span: [f64; 2]) -> f64 {
    use rand::RngExt;
    span[0] + (span[1] - span[0]) * rng.random::<f64>()
}
