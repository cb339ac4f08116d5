//! [`Net`]: whichever network a run trains, behind one forward pass.

use super::{CircularNet, CompactNet, Output, PaperNet, SmallNet};
use burn::module::Module;
use burn::tensor::Tensor;

/// Either network.
// One value per run, moved rarely: boxing the large variants would buy nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Module, Debug)]
pub enum Net {
    /// The original.
    Paper(PaperNet),
    /// Ours.
    Small(SmallNet),
    /// Ours, over GCC-PHAT.
    Compact(CompactNet),
    /// Ours, over SRP-PHAT maps.
    Circular(CircularNet),
}

impl Net {
    /// Forward pass; `spec`, `profile`: `[B, M, C, F, T]`.
    pub fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
        match self {
            Net::Paper(n) => n.forward(spec, profile),
            Net::Small(n) => n.forward(spec, profile),
            Net::Compact(n) => n.forward(spec, profile),
            Net::Circular(n) => n.forward(spec, profile),
        }
    }

    /// The near/far logit lowered by `by`: its decision moved to logit `by` of before
    /// (`crate::calibrate`).
    pub fn shift_far_logit(self, by: f32) -> Net {
        match self {
            Net::Paper(n) => Net::Paper(n.shift_far_logit(by)),
            Net::Small(n) => Net::Small(n.shift_far_logit(by)),
            Net::Compact(n) => Net::Compact(n.shift_far_logit(by)),
            Net::Circular(n) => Net::Circular(n.shift_far_logit(by)),
        }
    }

    /// Freezes the per-mic encoder and the background-subtraction branch (fine-tuning).
    pub fn freeze_encoder(self) -> Net {
        match self {
            Net::Paper(n) => Net::Paper(n.freeze_encoder()),
            Net::Small(n) => Net::Small(n.freeze_encoder()),
            Net::Compact(n) => Net::Compact(n.freeze_encoder()),
            Net::Circular(n) => Net::Circular(n.freeze_encoder()),
        }
    }

    /// Named parameter counts of the top-level parts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        match self {
            Net::Paper(n) => n.parts(),
            Net::Small(n) => n.parts(),
            Net::Compact(n) => n.parts(),
            Net::Circular(n) => n.parts(),
        }
    }
}
