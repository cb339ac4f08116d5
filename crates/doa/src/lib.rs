//! `sneak-doa`: classical direction-of-arrival processing for a mic array — what the trainer
//! computes from a clip before any network sees it, and the classical baselines it is
//! compared with. No burn here (nor anything that pulls it in): it builds and tests alone.
//!
//! * [`stft`]: the centred STFT every feature starts from ([`Stft`], n_fft 512, hop 128);
//! * [`pairs`]: mic pairs and their lag ranges, far-field lags ([`pairs::far_field_lag`]);
//! * [`phat`]: **the** GCC-PHAT ([`phat::Correlator`]), its lag sign and its maths — the
//!   per-frame maps of [`gcc`] and the whole-clip correlations of [`phat::ClipGcc`] are both
//!   computed by it;
//! * [`gcc`]: per-frame GCC-PHAT over every pair ([`gcc::PairGeometry`]) and its
//!   energy-weighted pooling into time segments ([`gcc::GccSegments`]);
//! * [`steer`]: SRP-PHAT steering of pair correlations to far-field directions;
//!   [`srp`]: the steered maps for learning ([`srp::SrpMap`]);
//! * [`levels`]: per-mic transient band levels ([`levels::MicLevels`]);
//! * [`elevation`]: the pooled GCC-PHAT's best response per elevation, a distance cue for floor
//!   sources ([`elevation::ElevationProfile`]); [`onset`]: the frames that carry a sound's
//!   direct path ([`onset::onset_weights`]);
//! * [`symmetry`]: the layout's symmetry group ([`symmetry::find_symmetries`]);
//! * [`estimate`]: the classical baselines' per-clip azimuths (constant front and GCC-PHAT of
//!   the oracle pair, SRP-PHAT over all pairs).
//!
//! Takes from upstream: the one speed of sound, [`SPEED_OF_SOUND_M_S`], from `sneak-sim`; the
//! mic layout ([`Layout`], `meta/layout.json`) and the recorder's [`SAMPLE_RATE`] from
//! `sneak-format`. Positions are metres in the robot frame (x forward, y left, z up), azimuths
//! radians counter-clockwise from +x, lags samples at [`SAMPLE_RATE`].
//!
//! ```
//! use sneak_doa::{Layout, gcc::PairGeometry};
//! let l = Layout::square4(0.12, 1.0); // 0.34 m diagonal: 44 samples at 44.1 kHz
//! let g = PairGeometry::from_layout(&l, 44_100.0, sneak_doa::SPEED_OF_SOUND_M_S);
//! assert_eq!((g.pairs.len(), g.max_lag), (6, 44 + sneak_doa::gcc::LAG_MARGIN));
//! ```
#![deny(missing_docs)]

pub mod angle;
pub mod elevation;
pub mod estimate;
pub mod gcc;
pub mod levels;
pub mod onset;
pub mod pairs;
pub mod phat;
pub mod srp;
pub mod steer;
pub mod stft;
pub mod symmetry;
#[cfg(test)]
mod test_signals;

pub use sneak_format::layout::{LayoutFile as Layout, LayoutMic as Mic};
pub use sneak_format::wav::SAMPLE_RATE;
pub use sneak_sim::SPEED_OF_SOUND_M_S;
pub use stft::Stft;
