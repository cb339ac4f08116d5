//! `sneak-sim`: fast image-source room acoustics for synthetic footstep data.
//!
//! A [`Room`] is a shoebox with per-wall energy absorption (broadband or per octave band,
//! [`Absorption`]) and convex [`Occluder`]s; a [`Source`] emits towards any number of
//! [`Mic`]s, each with its own first-order [`Directivity`] `p + (1 − p) cos θ`.
//! [`compute_rir`] returns one [`Rir`] per mic in a [`RirSet`], by the image-source method
//! of Allen & Berkley (1979), "Image method for efficiently simulating small-room
//! acoustics", JASA 65(4):943–950. Each wall's energy absorption α becomes the pressure
//! reflection β = √(1 − α); an image reached after n_w reflections on wall w arrives at
//! `τ = r/c · fs` with amplitude `A Π_w β_w^{n_w} / r` (A = 1/(4π) or 1, see
//! [`Convention`]), rendered with a Hann-windowed sinc.
//!
//! Beyond the plain ISM: images culled by arrival time (a sphere, not a cube), octave-band
//! absorption through a crossover, air absorption, random ISM, a hybrid diffuse tail, the
//! Allen–Berkley high-pass, occluders, rayon batches that are bit-identical for any thread
//! count ([`compute_rir_batch`]), RT60 tools ([`rt60`]) and convolution/rendering
//! ([`render`]).
//!
//! ```
//! use sneak_sim::prelude::*;
//! let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.5, SPEED_OF_SOUND_M_S).unwrap();
//! let mics = [Mic::new([3.1, 2.6, 1.0], Directivity::CARDIOID, 45f64.to_radians(), 0.0)];
//! let opts = RirOptions { length_s: 0.1, ..Default::default() };
//! let set = compute_rir(&room, &Source::omni([1.5, 4.0, 1.2]), &mics, &opts).unwrap();
//! let rir = &set.rirs[0];
//! assert!((rir.direct_delay_samples - 274.553).abs() < 1e-3);
//! ```
#![deny(missing_docs)]
// `!(x >= lo)` is how the validators reject NaN along with values out of range.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod band;
mod compute;
mod cost;
pub mod details;
mod error;
mod hybrid;
mod mic;
mod occluder;
mod options;
pub mod render;
mod rir;
mod room;
pub mod rt60;
pub mod seed;
mod slab;
mod source;

pub use band::{AIR_ATTENUATION_20C, Absorption, Bands, N_BANDS, OCTAVE_BANDS_HZ};
pub use compute::{
    MIN_SOURCE_MIC_DISTANCE_M, RirJob, RirWorkspace, compute_early_rir_into, compute_rir,
    compute_rir_batch, compute_rir_into, validate,
};
pub use cost::{MAX_MEMORY_BYTES, RirCost};
pub use error::{Result, SimError};
pub use hybrid::{GainPoint, LateField};
pub use mic::{CapsuleBands, Directivity, MAX_MIC_GAIN, Mic, look_vector};
pub use occluder::Occluder;
pub use options::{
    Convention, DEFAULT_WORK_BUDGET, HighPass, Hybrid, MAX_C_M_S, MAX_SAMPLES, MIN_C_M_S,
    RandomIsm, RirOptions, SPEED_OF_SOUND_M_S,
};
pub use rir::{Rir, RirSet};
pub use room::{MAX_ROOM_SIZE_M, MIN_ROOM_SIZE_M, Room, WALL_NAMES};
pub use source::Source;

/// The everyday vocabulary: `use sneak_sim::prelude::*;`.
pub mod prelude {
    pub use crate::render::{Convolver, Event, fft_convolve, render_events};
    pub use crate::{
        Absorption, Bands, Convention, Directivity, HighPass, Hybrid, Mic, OCTAVE_BANDS_HZ,
        Occluder, RandomIsm, Rir, RirCost, RirJob, RirOptions, RirSet, RirWorkspace, Room,
        SPEED_OF_SOUND_M_S, SimError, Source, compute_rir, compute_rir_batch, compute_rir_into,
    };
}
