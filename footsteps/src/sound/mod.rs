//! Footstep sounds: procedural synthesis and recorded sample banks (issue 3).
//!
//! # Overview
//!
//! - [`FootstepSynth`] renders one step from a [`Style`](crate::Style), a [`Floor`] and a
//!   [`Shoe`]: heel impact, toe slap and scuff sub-events on a GRF-shaped time line, shaped by
//!   floor modes and surface absorption, with the style changing the mix (a sneaky step has
//!   little impact energy, its friction noise remains). Tuned by [`SynthConfig`].
//! - [`SampleBank`] draws recorded footstep WAVs (any rate, resampled once with rubato) with
//!   gain and pitch jitter ([`BankConfig`]).
//! - [`FootstepSource`] puts either behind one [`step`](FootstepSource::step) call.
//! - [`clothing_rustle`] is the optional body sound of very quiet gait.
//! - [`step_rng`] / [`rustle_rng`] derive each step's RNG from the master seed, the walker and
//!   the step index; every generator takes its RNG explicitly and never uses a global one.
//! - [`band_energy`], [`db_spl_to_pa`], [`pa_to_db_spl`] help calibrate and test.
//!
//! # Output convention
//!
//! Every sound is **sound pressure in Pa at 1 m from the source, free field** (as if radiated
//! into a half-space from the floor-contact point, before any room), f32, mono, at the rate the
//! synthesiser or bank was built for (the project uses 44 100 Hz). Levels are not normalised:
//! a `loud` step carries more energy than a `normal` one, which carries more than a `sneaky`
//! one, and `still` steps (shifting weight) are like sneaky ones, so the generator can mix
//! person-to-noise ratios directly. Pa is "arbitrary but consistent": the absolute scale is a
//! calibration estimate (reference notes §1.3), but every source in the crate shares it.
//!
//! # Units and ranges
//!
//! | quantity | unit | name suffix | typical range |
//! |---|---|---|---|
//! | sample rate | Hz (f64) | `_hz` | 44 100 (8 000–384 000 accepted) |
//! | time, duration | s (f64) | `_s` | step 0.1–0.4, heel–toe gap 0.04–0.25, contact 0.0008–0.02 |
//! | frequency | Hz (f64) | `_hz` | modes 50–7 800, scuff band 250–10 000 |
//! | level | dB SPL re 20 µPa at 1 m (f32) | `_db` | impact peak 35–70, scuff RMS 28–40, rustle 25–35 |
//! | level offset / jitter | dB (f32) | `_db` | ±2–3 per step |
//! | pressure (samples) | Pa at 1 m (f32) | `_pa` | peaks 0.001–0.1 |
//! | pitch jitter | semitones (f32) | `_semitones` | ±1 |
//! | relative jitter | fraction (f64) | none | 0.08–0.15 |
//!
//! # Example
//!
//! ```
//! use sneak_footsteps::Style;
//! use sneak_footsteps::sound::{band_energy, step_rng, Floor, FootstepSynth, Shoe, SynthConfig};
//! let synth = FootstepSynth::new(SynthConfig::default(), 44_100.0).unwrap();
//! let energy = |style| -> f64 {
//!     (0..20)
//!         .map(|i| {
//!             let x = synth.synthesize(style, Floor::Wood, Shoe::Sneaker, &mut step_rng(1, 0, i));
//!             band_energy(&x, 44_100.0, 0.0, f64::INFINITY)
//!         })
//!         .sum()
//! };
//! assert!(energy(Style::Loud) > energy(Style::Normal));
//! assert!(energy(Style::Normal) > energy(Style::Sneaky));
//! ```

mod analysis;
mod bank;
mod config;
mod error;
pub mod filter;
mod material;
mod rustle;
mod source;
mod synth;

pub use crate::seed::{rustle_rng, step_rng};
pub use analysis::{P_REF_PA, band_energy, db_spl_to_pa, pa_to_db_spl};
pub use bank::{BankConfig, SampleBank, read_wav_mono};
pub use config::{StyleMix, SynthConfig};
pub use error::{Result, SoundError};
pub use material::{Floor, Shoe};
pub use rustle::clothing_rustle;
pub use source::FootstepSource;
pub use synth::FootstepSynth;
