//! `sneak-footsteps`: people walking around the robot, and the sound of their steps.
//!
//! # Overview
//!
//! Walking (paths, gait, events):
//! - [`GaitConfig`] per [`Style`] (speed, cadence, step length/width, pauses, the `still`
//!   style's stand-and-step bouts), collected in a [`GaitTable`], defaults from the reference
//!   gait numbers.
//! - [`plan_walk`] plans a [`Walk`] for a style and duration in a [`sneak_scenes::Scene`]:
//!   collision-checked against walls, furniture and the (possibly moving) robot, with the
//!   distance to the robot kept in range ([`WalkConfig`]); [`plan_walk_with`] takes the
//!   waypoint rule ([`Waypoints`]: anywhere on the floor, or circling the robot at log-normal
//!   distances).
//! - A [`Walk`] labels any instant ([`Walk::position_at`], [`Walk::heading_at`],
//!   [`Walk::is_moving`]) and lists its [`Footstep`] events (onset, floor position, foot).
//!
//! Sound: [`sound`] synthesises the waveform of each footstep (the generator combines the
//! two). From upstream this crate takes `sneak-scenes` (scenes, free-space queries through
//! parry3d); its random streams are named in [`seed`] (the workspace scheme, `sneak-seed`), and
//! `Style` is shared by both halves.
//!
//! ```
//! use sneak_footsteps::{plan_walk, Style, WalkConfig};
//! use sneak_scenes::{MotionKind, Scene, SceneConfig};
//! let mut cfg = SceneConfig::default();
//! cfg.motion.kind = MotionKind::Dynamic;
//! let scene = Scene::sample(&cfg, 3).unwrap();
//! let walk = plan_walk(&scene, Style::Sneaky, 10.0, &WalkConfig::default(), 3, 0).unwrap();
//! let t = 4.2;
//! let (pose, body) = (scene.robot_pose_at(t), walk.position_at(t));
//! let d = pose.distance_to(body);
//! assert!((0.6..=6.0).contains(&d));
//! let _azimuth_rad = pose.azimuth_of(body); // label: CCW from the robot's forward axis
//! assert!(walk.footsteps.iter().all(|f| f.position_m[2] == 0.0));
//! ```
#![deny(missing_docs)]

pub mod error;
pub mod events;
pub mod gait;
pub mod path;
pub mod seed;
pub mod sound;
pub mod walk;
pub mod waypoints;

pub use error::WalkError;
pub use events::{Foot, Footstep, sound_floor};
pub use gait::{GaitConfig, GaitTable};
pub use path::{PathSample, Trajectory};
/// The walking styles as the dataset spells them (defined in `sneak-format`).
pub use sneak_format::{Style, UnknownStyle};
pub use walk::{Walk, WalkConfig, plan_walk, plan_walk_with};
pub use waypoints::{AroundRobot, Waypoints};
