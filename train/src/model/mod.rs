//! The networks: `paper` (the original `DeepWV3PlusMultilossLearnBacksubDepth`) and `small` (ours).
//!
//! Both take per-mic feature maps `spec` and background profiles `profile`, each
//! `[batch, mics, channels, 257, frames]`, and return four per-clip outputs: sin θ and cos θ
//! (clamped to [−1, 1], the original's "linear" activation), a near/far logit and a presence
//! logit. Any mic count works; the layout (the dataset's WAV channel count) decides.
//!
//! **paper** (8,374,472 parameters for 4 mics, 2 feature channels): learned background
//! subtraction — per mic, the profile E goes through two `unet_conv` blocks (k4 s2 p1 conv, BN,
//! LeakyReLU 0.2; 2→64→1), ReLU, bilinear (align corners) resize to 60×80, Linear(4800→1) and a
//! clamp to [−0.01, 1], giving w; spec ← spec − w·E. A shared 4-block encoder (64-128-256-512),
//! bilinear resize to 60×120, a shared 1×1 conv to 256 per mic, concatenation in mic order, a
//! 1×1 conv (256M→256M), ASPP (image pooling, 1×1, 3×3 dilations 2/4/8; 128 each, BN, ReLU), a
//! 1×1 conv 640→256, bilinear resize to 240×480, a 3×3 conv to 1 channel + ReLU, flattened
//! (115 200) into four linear heads, stored as one `Linear(115200 → 4)` (same parameters as four
//! `Linear(115200 → 1)`). `final`, `bot_aud1` and `bot_multiaud` use Kaiming-normal init.
//!
//! **small** (ours, ≈ 0.25 M parameters for 4 mics): per-mic learned scalar background weight
//! w_m ∈ [−0.01, 1] (spec − w_m·E), mics stacked as channels (early fusion keeps inter-mic phase
//! and level cues aligned per time-frequency bin), 4×4 average pooling (257×345 → 64×86), five
//! 3×3 conv + BN + LeakyReLU blocks (32-48-64-96-128, strides 1-2-2-2-2), mean and max over time,
//! then Linear(1024→64) + LeakyReLU + Linear(64→4).
//!
//! One file per job: [`ModelKind`]/[`ModelConfig`] (`config`), [`NetSpec`] (`spec`), the heads
//! ([`Output`]), shared blocks (`layers`), one file per network ([`PaperNet`], [`SmallNet`],
//! [`CompactNet`], [`CircularNet`]); [`Net`] (`net`) and
//! [`trainable_params`] (`params`); weight-space [`interpolate`] (WiSE-FT).

mod circular;
mod compact;
mod config;
mod heads;
mod interpolate;
mod layers;
mod net;
mod paper;
mod params;
mod small;
mod spec;
#[cfg(test)]
mod tests;

pub use circular::CircularNet;
pub use compact::CompactNet;
pub use config::{ModelConfig, ModelKind};
pub use heads::Output;
pub use interpolate::{InterpolateError, interpolate};
pub use layers::{Aspp, ConvBn, ConvBnRelu};
pub use net::Net;
pub use paper::{BackSub, PaperNet};
pub use params::trainable_params;
pub use small::SmallNet;
pub use spec::{MAX_MICS, MAX_PARAMS, NetSpec};
