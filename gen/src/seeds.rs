//! The generator's random streams, in the workspace's one seed scheme ([`sneak_seed`]): every
//! draw of a dataset comes from `rng(seed, TAG, path)`, the config's master seed, one of the tags
//! below and a path of indices (room, recording, …). Streams depend on nothing else — not on the
//! order in which recordings are rendered or the thread that renders them — which is what makes
//! the output bit-identical at any thread count and equal between sharded and unsharded runs,
//! and lets `sneak-train --generate` render one room alone.
//!
//! Paths: `room` is the room index k, `rec` the recording's index in the plan. A walk's gait and
//! path draws use `sneak_footsteps::seed::WALK` under the seed [`WALK`] gives, and a footstep's
//! sound is `sneak_footsteps::sound::step_rng(seed, rec, step)` — the dataset's master seed, the
//! recording as the walker — so `sneak-gen footsteps --seed S --walker REC` renders the same dry
//! steps.

pub use sneak_seed::{Tag, derive, rng};

/// The room's scene (size, materials, furniture, mic gains): the scene seed. Path `[room]`.
pub const SCENE: Tag = Tag::new("gen/scene");
/// The room's noise character (ambient and robot self-noise, noise files). Path `[room]`.
pub const ROOM_NOISE: Tag = Tag::new("gen/room-noise");
/// The room's powered-robot fans (spectra, levels). Path `[room]`.
pub const POWERED_NOISE: Tag = Tag::new("gen/powered-noise");
/// The room's stationary point sources (kind, place, level). Path `[room]`.
pub const NOISE_SOURCES: Tag = Tag::new("gen/noise-sources");
/// The room's participants (shoes). Path `[room]`.
pub const PARTICIPANTS: Tag = Tag::new("gen/participants");
/// What the recordings of one bucket (style × robot state) share across rooms: the offset of
/// their stratified start directions. Path `[bucket]`.
pub const BUCKET: Tag = Tag::new("gen/bucket");
/// One recording's own draws: robot motion, PNR, room and self-noise signals. Path `[rec]`.
pub const RECORDING: Tag = Tag::new("gen/recording");
/// The robot's pose of a recording, per placement try. Path `[rec, try]`.
pub const ROBOT_POSE: Tag = Tag::new("gen/robot-pose");
/// The seed of a recording's walk, per placement try. Path `[rec, try]`.
pub const WALK: Tag = Tag::new("gen/walk");
/// The RIR of footstep `step` (diffuse tail, randomized images). Path `[rec, step]`.
pub const STEP_RIR: Tag = Tag::new("gen/step-rir");
/// The dry signal of the room's stationary sources in a recording. Path `[rec]`.
pub const SOURCE_SIGNAL: Tag = Tag::new("gen/source-signal");
/// The RIR of stationary source `j` over block `k` of a recording. Path `[rec, j, k]`.
pub const SOURCE_RIR: Tag = Tag::new("gen/source-rir");
/// The powered fans' level and signals in a recording. Path `[rec]`.
pub const FAN_SIGNAL: Tag = Tag::new("gen/fan-signal");
/// The RIR of fan `f` (0 base, 1 head) over block `k`. Path `[rec, f, k]`.
pub const FAN_RIR: Tag = Tag::new("gen/fan-rir");
/// The RIR of the driving robot's self-noise over block `k`. Path `[rec, k]`.
pub const EGO_RIR: Tag = Tag::new("gen/ego-rir");
/// A recording's room events (arrivals, kinds, places, levels, sounds). Path `[rec]`.
pub const ROOM_EVENTS: Tag = Tag::new("gen/room-events");
/// The RIR of room event `j` of a recording. Path `[rec, j]`.
pub const EVENT_RIR: Tag = Tag::new("gen/event-rir");

/// Every tag of this crate (checked for clashes across the workspace).
pub const TAGS: &[Tag] = &[
    SCENE,
    ROOM_NOISE,
    POWERED_NOISE,
    NOISE_SOURCES,
    PARTICIPANTS,
    BUCKET,
    RECORDING,
    ROBOT_POSE,
    WALK,
    STEP_RIR,
    SOURCE_SIGNAL,
    SOURCE_RIR,
    FAN_SIGNAL,
    FAN_RIR,
    EGO_RIR,
    ROOM_EVENTS,
    EVENT_RIR,
];
