//! Streaming: training on rooms that sneak-gen renders on a background thread, straight
//! into the loader, without writing them (`sneak-train pretrain --generate`, `[generate]`).
//!
//! A room is rendered ([`Generator::render_room`]: the recordings `sneak-gen generate` writes
//! for the same config and seed, cut into the same clips), reduced to its clips' feature maps
//! and background profiles ([`pool::featurize`]), and dropped: memory holds features, never
//! a dataset's audio. The pool ([`Pool`]) is a window of W rooms that moves on by k rooms an
//! epoch: fixed (k = 0: rendered once, every epoch goes over it), fresh (k = W: new rooms
//! every epoch) or rolling (0 < k < W). Rendering runs ahead of the trainer by at most
//! `prefetch_rooms` rooms, on threads of lower priority (`render_nice`), so the next rooms
//! render mostly in whatever CPU an epoch leaves idle. Held-out rooms are a fixed generated set or a dataset
//! folder. Everything is a function of the seeds: rooms are rendered and consumed in plan
//! order, whatever the threads' pace.
//!
//! Only [`config`] is compiled without the `generate` feature (so configs parse and say
//! what to rebuild); the rest links sneak-gen.

pub mod config;
#[cfg(feature = "generate")]
pub mod pool;
#[cfg(feature = "generate")]
pub mod render;
#[cfg(feature = "generate")]
mod start;

pub use config::{GenerateConfig, Pool};
#[cfg(feature = "generate")]
pub use render::{Generator, RoomAudio};
#[cfg(feature = "generate")]
pub use start::{Stream, StreamConfigs, Streamed, generator_configs, start};
