//! `sneak-scenes`: the rooms, furniture, robot and mic layouts that sneak simulates.
//!
//! # Overview
//!
//! - [`Material`]: a built-in table of octave-band absorption coefficients (Vorländer 2008).
//! - [`RoomSpec`] and [`Furniture`]: a shoebox room, a material per surface, boxes that people
//!   and the robot walk around and that occlude sound ([`OccluderBox`]).
//! - [`reverb`]: furnishing absorption that brings a room to a drawn reverberation time
//!   (`SceneConfig::rt60_s`; the bare materials alone ring for seconds).
//! - [`StretchGeometry`] and [`RobotPose`]: the Stretch RE-1 body (dimensions in one place,
//!   [`StretchGeometry::RE1`]) as parry3d boxes, and where it stands.
//! - [`CapsuleConfig`]: real capsules (per-band pattern and response) drawn per scene.
//! - [`MicLayout`]: mics in the robot frame, loaded from TOML; presets `stretch4` (default),
//!   `front2`, `mono`, `tetra4`, `line4`, `circle8`; [`MicLayout::world_mics`] places them.
//! - [`RobotMotion`]: `static`, or `dynamic` (random room-covering drive at 0.25 m/s and
//!   0.17 rad/s), with [`RobotMotion::pose_at`] and [`RobotMotion::speed_at`].
//! - [`FloorPlan`]: free-space queries (through parry3d) shared by the robot planner and the
//!   walking planner in `sneak-footsteps`.
//! - [`SceneConfig`] and [`Scene`]: domain-randomised scenes from one seed
//!   ([`Scene::sample`]), serialisable to TOML/JSON and back.
//!
//! From upstream this crate takes `sneak-sim`'s room, occluder and mic types (see
//! [`acoustics`]), parry3d for collision queries, and the workspace seed scheme (`sneak-seed`, [`seed`]) for seeded draws.
//!
//! ```
//! use sneak_scenes::{Scene, SceneConfig};
//! let scene = Scene::sample(&SceneConfig::default(), 7).unwrap();
//! assert_eq!(scene, Scene::sample(&SceneConfig::default(), 7).unwrap());
//! assert_eq!(scene.world_mics_at(0.0).len(), 4);
//! ```
#![deny(missing_docs)]
// `!(x >= lo)` is how the validators reject NaN along with values out of range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod acoustics;
pub mod capsule;
pub mod error;
pub mod geometry;
pub mod layout;
pub mod material;
pub mod motion;
pub mod reverb;
pub mod robot;
pub mod room;
pub mod scene;
pub mod seed;

pub use capsule::{CapsuleConfig, CapsuleResponse};
pub use error::{Result, SceneError};
pub use geometry::{FloorPlan, Rect2};
pub use layout::{MIN_MIC_HEIGHT_M, MicLayout, MicPerturbation, MicSpec, Pattern, WorldMic};
pub use material::{BAND_CENTRES_HZ, FloorClass, Material, Surface};
pub use motion::{MotionConfig, MotionKind, MotionLeg, RobotMotion};
pub use robot::{BodyPart, RobotPose, StretchGeometry};
pub use room::{Furniture, FurnitureKind, OccluderBox, RoomSpec};
pub use scene::{Scene, SceneConfig};
