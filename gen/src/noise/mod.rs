//! The sounds that are not the person: the empty room and the robot itself.
//!
//! - [`ambient`]: synthesised empty-room noise (coloured broadband spectrum, HVAC rumble,
//!   mains hum) with the inter-mic coherence of a spherically isotropic (diffuse) field.
//! - [`ego`]: the robot's self-noise when it drives (stepper whine following wheel speed,
//!   rolling noise, caster clicks), as a mono source signal the pipeline radiates from the base.
//! - [`powered`]: the switched-on robot's fans and electronics, in every recording.
//! - [`sources`]: directional room noise (HVAC diffuser, computer, fridge) as point sources.
//! - [`events`]: transient room events that are not footsteps (doors, chairs, keyboards, knocks).
//! - [`spectrum`]: the parametric stationary spectrum those sources are made from.
//! - [`bank`]: recorded multichannel noise (empty-room or robot-moving recordings), resampled
//!   to 44.1 kHz and cut into segments.

pub mod ambient;
pub mod bank;
pub mod ego;
pub mod events;
pub mod powered;
pub mod sources;
pub mod spectrum;

pub use ambient::{AmbientConfig, AmbientNoise, LateFields};
pub use bank::NoiseBank;
pub use ego::{EgoConfig, EgoNoise};
pub use events::{EventKind, RoomEvent, RoomEventsConfig, draw_events};
pub use powered::{PoweredConfig, PoweredNoise};
pub use sources::{PointSource, PointSourcesConfig, SourceKind, draw_sources};
pub use spectrum::{Density, Spectrum};
