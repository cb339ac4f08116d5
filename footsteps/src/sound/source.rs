//! [`FootstepSource`]: the synthesiser or a sample bank behind one `step` call.

use super::bank::SampleBank;
use super::material::{Floor, Shoe};
use super::synth::FootstepSynth;
use crate::Style;
use rand::Rng;

/// Where footstep sounds come from.
#[derive(Clone, Debug)]
pub enum FootstepSource {
    /// Procedural synthesis; floor and shoe shape the sound.
    Synth(FootstepSynth),
    /// Recorded samples; floor and shoe are whatever was recorded (the arguments are ignored).
    Bank(SampleBank),
}

impl FootstepSource {
    /// One step, in Pa at 1 m, at [`fs_hz`](FootstepSource::fs_hz).
    ///
    /// - Allocates: the output.
    pub fn step<R: Rng + ?Sized>(
        &self,
        style: Style,
        floor: Floor,
        shoe: Shoe,
        rng: &mut R,
    ) -> Vec<f32> {
        match self {
            FootstepSource::Synth(s) => s.synthesize(style, floor, shoe, rng),
            FootstepSource::Bank(b) => b.draw(style, rng),
        }
    }

    /// The sample rate of every step, Hz.
    pub fn fs_hz(&self) -> f64 {
        match self {
            FootstepSource::Synth(s) => s.fs_hz(),
            FootstepSource::Bank(b) => b.fs_hz(),
        }
    }
}

impl From<FootstepSynth> for FootstepSource {
    fn from(s: FootstepSynth) -> Self {
        FootstepSource::Synth(s)
    }
}

impl From<SampleBank> for FootstepSource {
    fn from(b: SampleBank) -> Self {
        FootstepSource::Bank(b)
    }
}
