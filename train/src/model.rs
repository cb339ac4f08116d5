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

use crate::error::{Error, Result};
use burn::module::{Module, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::pool::{AvgPool2d, AvgPool2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, Initializer, Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::{leaky_relu, relu};
use burn::tensor::module::interpolate;
use burn::tensor::ops::{InterpolateMode, InterpolateOptions};
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

mod circular;
mod compact;
pub use circular::CircularNet;
pub use compact::CompactNet;

/// Which network.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// The original network.
    #[default]
    Paper,
    /// Ours, CPU-friendly.
    Small,
    /// Ours, over `gcc-phat` features ([`compact`]).
    Compact,
    /// Ours, over `srp-phat` maps: circular convolutions along azimuth ([`circular`]).
    Circular,
}

impl ModelKind {
    /// Parses `paper` / `small` / `compact`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "paper" => Some(ModelKind::Paper),
            "small" => Some(ModelKind::Small),
            "compact" => Some(ModelKind::Compact),
            "circular" => Some(ModelKind::Circular),
            _ => None,
        }
    }
}

/// Model settings (paper values by default).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ModelConfig {
    /// `paper` or `small`.
    pub kind: ModelKind,
    /// Learned background subtraction (the original's `--background_sub --learn_backsub`).
    pub background_sub: bool,
    /// Per-mic bottleneck width of `paper` (`--spec_feat_nc`, 256).
    pub spec_feat_nc: usize,
    /// ASPP branch width of `paper` (128).
    pub aspp_width: usize,
    /// ASPP dilation rates of `paper` (2, 4, 8).
    pub dilations: Vec<usize>,
    /// Channel widths of `small`'s conv blocks.
    pub small_widths: Vec<usize>,
    /// Hidden width of `compact` (256).
    pub compact_width: usize,
    /// Channel width of `circular`'s convolutions (32).
    pub circular_width: usize,
    /// Dropout probability of `compact` (0.1).
    pub dropout: f64,
    /// Predict as the average over the layout's symmetries g of g⁻¹(f(g·x)) (test-time
    /// augmentation): the prediction is then exactly equivariant under them.
    pub symmetrize: bool,
}

impl Default for ModelConfig {
    fn default() -> Self {
        ModelConfig {
            kind: ModelKind::Paper,
            background_sub: true,
            spec_feat_nc: 256,
            aspp_width: 128,
            dilations: vec![2, 4, 8],
            small_widths: vec![32, 48, 64, 96, 128],
            compact_width: 256,
            circular_width: 32,
            dropout: 0.1,
            symmetrize: false,
        }
    }
}

/// What a saved run needs to rebuild its network.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct NetSpec {
    /// Model settings.
    pub model: ModelConfig,
    /// Mic count.
    pub mics: usize,
    /// Feature channels per mic.
    pub in_channels: usize,
    /// Frequency bins (or lags) per channel; 257 for the STFT features.
    #[serde(default = "default_bins")]
    pub bins: usize,
    /// Frames (or segments) per clip; 345 for the STFT features of a 1-s clip.
    #[serde(default = "default_frames")]
    pub frames: usize,
}

fn default_bins() -> usize {
    crate::features::N_BINS
}

fn default_frames() -> usize {
    crate::features::n_frames(crate::data::CLIP_SAMPLES)
}

/// Largest accepted [`NetSpec::estimated_params`]: 10⁸ (400 MB of f32 weights; `paper` has
/// 8.4 M). A larger spec, e.g. from a corrupt `net.json`, is refused before any allocation.
pub const MAX_PARAMS: f64 = 1e8;
/// Largest accepted mic count of a [`NetSpec`].
pub const MAX_MICS: usize = 64;

impl ModelConfig {
    /// Checks every size: widths, dilations and rates must be positive and bounded.
    pub fn validate(&self) -> Result<()> {
        let bounded = |field: &str, v: usize, hi: usize| {
            if (1..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::invalid(field, v, &format!("must be in 1..={hi}")))
            }
        };
        bounded("model.spec_feat_nc", self.spec_feat_nc, 4096)?;
        bounded("model.aspp_width", self.aspp_width, 4096)?;
        bounded("model.dilations (count)", self.dilations.len(), 16)?;
        for (i, &d) in self.dilations.iter().enumerate() {
            bounded(&format!("model.dilations[{i}]"), d, 64)?;
        }
        bounded("model.small_widths (count)", self.small_widths.len(), 16)?;
        for (i, &w) in self.small_widths.iter().enumerate() {
            bounded(&format!("model.small_widths[{i}]"), w, 4096)?;
        }
        bounded("model.compact_width", self.compact_width, 4096)?;
        bounded("model.circular_width", self.circular_width, 1024)?;
        if self.compact_width < 2 {
            return Err(Error::invalid(
                "model.compact_width",
                self.compact_width,
                "must be >= 2",
            ));
        }
        if !(0.0..1.0).contains(&self.dropout) {
            return Err(Error::invalid(
                "model.dropout",
                self.dropout,
                "must be in [0, 1)",
            ));
        }
        Ok(())
    }
}

impl NetSpec {
    /// The spec of `model` for the STFT features (`paper`, `logmag-ipd`) of 1-s clips:
    /// 257 bins × 345 frames per channel.
    pub fn stft(model: ModelConfig, mics: usize, in_channels: usize) -> Self {
        NetSpec {
            model,
            mics,
            in_channels,
            bins: default_bins(),
            frames: default_frames(),
        }
    }

    /// The spec of `model` for feature maps of `shape`.
    pub fn for_shape(model: ModelConfig, shape: crate::features::FeatureShape) -> Self {
        NetSpec {
            model,
            mics: shape.mics,
            in_channels: shape.channels,
            bins: shape.bins,
            frames: shape.frames,
        }
    }

    /// Checks the model settings, the mic and channel counts, and that the network's size
    /// ([`NetSpec::estimated_params`]) is at most [`MAX_PARAMS`]; errors name the field.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        if !(1..=MAX_MICS).contains(&self.mics) {
            return Err(Error::invalid(
                "mics",
                self.mics,
                &format!("must be in 1..={MAX_MICS}"),
            ));
        }
        if !(1..=16).contains(&self.in_channels) {
            return Err(Error::invalid(
                "in_channels",
                self.in_channels,
                "must be in 1..=16",
            ));
        }
        let n = self.estimated_params();
        if !(n <= MAX_PARAMS) {
            return Err(Error::invalid(
                "model (estimated parameters)",
                format!("{n:.3e}"),
                &format!(
                    "exceeds MAX_PARAMS = {MAX_PARAMS:.0e} (kind {:?}, {} mics, {} channels)",
                    self.model.kind, self.mics, self.in_channels
                ),
            ));
        }
        Ok(())
    }

    /// The network's parameter count, estimated from the spec alone (weights of the convs
    /// and linear layers; within a few per cent).
    pub fn estimated_params(&self) -> f64 {
        let m = &self.model;
        let (mics, cin) = (self.mics as f64, self.in_channels as f64);
        match m.kind {
            ModelKind::Paper => {
                let nc = m.spec_feat_nc as f64;
                let fused = nc * mics;
                let r = m.aspp_width as f64;
                let l = m.dilations.len() as f64;
                let enc = 16.0 * (cin * 64.0 + 64.0 * 128.0 + 128.0 * 256.0 + 256.0 * 512.0);
                let backsub = if m.background_sub {
                    16.0 * (cin * 64.0 + 64.0) + 4800.0
                } else {
                    0.0
                };
                enc + backsub
                    + 512.0 * nc
                    + fused * fused
                    + 2.0 * fused * r
                    + 9.0 * l * fused * r
                    + r * (2.0 + l) * 256.0
                    + 9.0 * 256.0
                    + 4.0 * 240.0 * 480.0
            }
            ModelKind::Circular => {
                CircularNet::params(self.in_channels, self.bins, m.circular_width)
            }
            ModelKind::Compact => {
                CompactNet::params(self.mics * self.in_channels * self.bins, m.compact_width)
            }
            ModelKind::Small => {
                let mut prev = mics * cin;
                let mut n = 0.0;
                for &w in &m.small_widths {
                    n += 9.0 * prev * w as f64;
                    prev = w as f64;
                }
                let mut fq = 64usize;
                for _ in 1..m.small_widths.len() {
                    fq = fq.div_ceil(2);
                }
                n + 2.0 * prev * fq as f64 * 64.0 + 64.0 * 4.0
            }
        }
    }

    /// Builds the network on `device`.
    pub fn init(&self, device: &Device) -> Net {
        match self.model.kind {
            ModelKind::Paper => Net::Paper(PaperNet::new(
                &self.model,
                self.mics,
                self.in_channels,
                device,
            )),
            ModelKind::Small => Net::Small(SmallNet::new(
                &self.model,
                self.mics,
                self.in_channels,
                device,
            )),
            ModelKind::Circular => Net::Circular(CircularNet::new(
                self.in_channels,
                self.bins,
                self.model.circular_width,
                device,
            )),
            ModelKind::Compact => Net::Compact(CompactNet::new(
                self.mics * self.in_channels * self.bins,
                self.model.compact_width,
                self.model.dropout,
                device,
            )),
        }
    }
}

/// The four per-clip outputs, each `[batch]`.
#[derive(Clone, Debug)]
pub struct Output {
    /// sin θ, clamped to [−1, 1].
    pub sin: Tensor<1>,
    /// cos θ, clamped to [−1, 1].
    pub cos: Tensor<1>,
    /// Near/far logit (positive = far).
    pub far: Tensor<1>,
    /// Presence logit.
    pub presence: Tensor<1>,
}

/// The heads without the clamp of sin and cos (for [`CompactNet`]).
fn split_heads_unclamped(o: Tensor<2>) -> Output {
    let [b, _] = o.dims();
    let col = |i: usize| o.clone().narrow(1, i, 1).reshape([b]);
    Output {
        sin: col(0),
        cos: col(1),
        far: col(2),
        presence: col(3),
    }
}

fn split_heads(o: Tensor<2>) -> Output {
    let [b, _] = o.dims();
    let col = |i: usize| o.clone().narrow(1, i, 1).reshape([b]);
    Output {
        sin: col(0).clamp(-1.0, 1.0),
        cos: col(1).clamp(-1.0, 1.0),
        far: col(2),
        presence: col(3),
    }
}

fn resize(x: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
    interpolate(
        x,
        InterpolateOptions::new(InterpolateMode::Bilinear).with_output_size([h, w]),
    )
}

/// Either network.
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

    /// Freezes the per-mic encoder and the background-subtraction branch (fine-tuning).
    pub fn freeze_encoder(self) -> Net {
        match self {
            Net::Paper(mut n) => {
                n.encoder = n.encoder.freeze();
                n.backsub = n.backsub.map(|b| b.freeze());
                Net::Paper(n)
            }
            Net::Small(mut n) => {
                let k = n.blocks.len().saturating_sub(2);
                n.blocks = n
                    .blocks
                    .into_iter()
                    .enumerate()
                    .map(|(i, b)| if i < k { b.freeze() } else { b })
                    .collect();
                Net::Small(n)
            }
            Net::Compact(n) => Net::Compact(n.freeze_encoder()),
            Net::Circular(n) => Net::Circular(n.freeze_encoder()),
        }
    }

    /// Named parameter counts of the top-level parts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        match self {
            Net::Paper(n) => vec![
                (
                    "encoder (4 × unet_conv, shared)",
                    trainable_params(&n.encoder),
                ),
                ("bot_aud1 (1×1, shared)", trainable_params(&n.bot_aud1)),
                ("bot_multiaud (1×1)", trainable_params(&n.bot_multiaud)),
                ("aspp", trainable_params(&n.aspp)),
                ("bot_aspp (1×1)", trainable_params(&n.bot_aspp)),
                ("final (3×3)", trainable_params(&n.final_conv)),
                (
                    "heads (sin, cos, near/far, presence)",
                    trainable_params(&n.heads),
                ),
                (
                    "learned back-sub CNN + linear",
                    n.backsub.as_ref().map_or(0, |b| trainable_params(b)),
                ),
            ],
            Net::Small(n) => vec![
                (
                    "back-sub weights (per mic)",
                    n.bs_w.as_ref().map_or(0, |p| trainable_params(p)),
                ),
                ("conv blocks", trainable_params(&n.blocks)),
                ("fc1", trainable_params(&n.fc1)),
                ("heads", trainable_params(&n.fc2)),
            ],
            Net::Compact(n) => n.parts(),
            Net::Circular(n) => n.parts(),
        }
    }
}

/// Conv + BatchNorm + LeakyReLU(0.2) (the original's `unet_conv` when k4 s2 p1).
#[derive(Module, Debug)]
pub struct ConvBn {
    conv: Conv2d,
    bn: BatchNorm,
}

impl ConvBn {
    fn new(i: usize, o: usize, k: usize, s: usize, p: usize, device: &Device) -> Self {
        ConvBn {
            conv: Conv2dConfig::new([i, o], [k, k])
                .with_stride([s, s])
                .with_padding(PaddingConfig2d::Explicit(p, p, p, p))
                .init(device),
            bn: BatchNormConfig::new(o).init(device),
        }
    }
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        leaky_relu(self.bn.forward(self.conv.forward(x)), 0.2)
    }
}

/// Learned background subtraction of `paper`.
#[derive(Module, Debug)]
pub struct BackSub {
    c1: ConvBn,
    c2: ConvBn,
    lin: Linear,
}

/// `[B, C]` conv + BN + ReLU branch of the ASPP.
#[derive(Module, Debug)]
pub struct ConvBnRelu {
    conv: Conv2d,
    bn: BatchNorm,
}

impl ConvBnRelu {
    fn new(i: usize, o: usize, k: usize, d: usize, device: &Device) -> Self {
        let p = if k == 1 { 0 } else { d };
        ConvBnRelu {
            conv: Conv2dConfig::new([i, o], [k, k])
                .with_dilation([d, d])
                .with_padding(PaddingConfig2d::Explicit(p, p, p, p))
                .with_bias(false)
                .init(device),
            bn: BatchNormConfig::new(o).init(device),
        }
    }
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        relu(self.bn.forward(self.conv.forward(x)))
    }
}

/// Atrous spatial pyramid pooling.
#[derive(Module, Debug)]
pub struct Aspp {
    pool: ConvBnRelu,
    one: ConvBnRelu,
    dilated: Vec<ConvBnRelu>,
}

impl Aspp {
    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let [_, _, h, w] = x.dims();
        let pooled = x.clone().mean_dim(2).mean_dim(3);
        let p = resize(self.pool.forward(pooled), h, w);
        let mut parts = vec![p, self.one.forward(x.clone())];
        for d in &self.dilated {
            parts.push(d.forward(x.clone()));
        }
        Tensor::cat(parts, 1)
    }
}

/// The original network.
#[derive(Module, Debug)]
pub struct PaperNet {
    backsub: Option<BackSub>,
    encoder: Vec<ConvBn>,
    bot_aud1: Conv2d,
    bot_multiaud: Conv2d,
    aspp: Aspp,
    bot_aspp: Conv2d,
    final_conv: Conv2d,
    heads: Linear,
    mics: usize,
}

fn conv1x1(i: usize, o: usize, init: Option<Initializer>, device: &Device) -> Conv2d {
    let mut c = Conv2dConfig::new([i, o], [1, 1]).with_bias(false);
    if let Some(init) = init {
        c = c.with_initializer(init);
    }
    c.init(device)
}

fn kaiming_normal() -> Initializer {
    // torch.nn.init.kaiming_normal_ defaults: a = 0, fan_in, gain √2.
    Initializer::KaimingNormal {
        gain: std::f64::consts::SQRT_2,
        fan_out_only: false,
    }
}

impl PaperNet {
    /// Builds the network for `mics` mics and `cin` feature channels per mic.
    pub fn new(cfg: &ModelConfig, mics: usize, cin: usize, device: &Device) -> Self {
        let nc = cfg.spec_feat_nc;
        let fused = nc * mics;
        let r = cfg.aspp_width;
        let backsub = cfg.background_sub.then(|| BackSub {
            c1: ConvBn::new(cin, 64, 4, 2, 1, device),
            c2: ConvBn::new(64, 1, 4, 2, 1, device),
            lin: LinearConfig::new(60 * 80, 1).init(device),
        });
        let ch = [cin, 64, 128, 256, 512];
        PaperNet {
            backsub,
            encoder: (0..4)
                .map(|i| ConvBn::new(ch[i], ch[i + 1], 4, 2, 1, device))
                .collect(),
            bot_aud1: conv1x1(512, nc, Some(kaiming_normal()), device),
            bot_multiaud: conv1x1(fused, fused, Some(kaiming_normal()), device),
            aspp: Aspp {
                pool: ConvBnRelu::new(fused, r, 1, 1, device),
                one: ConvBnRelu::new(fused, r, 1, 1, device),
                dilated: cfg
                    .dilations
                    .iter()
                    .map(|&d| ConvBnRelu::new(fused, r, 3, d, device))
                    .collect(),
            },
            bot_aspp: conv1x1(r * (2 + cfg.dilations.len()), 256, None, device),
            final_conv: Conv2dConfig::new([256, 1], [3, 3])
                .with_padding(PaddingConfig2d::Explicit(1, 1, 1, 1))
                .with_bias(false)
                .with_initializer(kaiming_normal())
                .init(device),
            heads: LinearConfig::new(240 * 480, 4).init(device),
            mics,
        }
    }

    fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
        let [b, m, c, f, t] = spec.dims();
        let mut x = spec.reshape([b * m, c, f, t]);
        if let Some(bs) = &self.backsub {
            let e = profile.reshape([b * m, c, f, t]);
            let z = relu(bs.c2.forward(bs.c1.forward(e.clone())));
            let z = resize(z, 60, 80).reshape([b * m, 60 * 80]);
            let w = bs
                .lin
                .forward(z)
                .clamp(-0.01, 1.0)
                .reshape([b * m, 1, 1, 1]);
            x = x - e * w;
        }
        for blk in &self.encoder {
            x = blk.forward(x);
        }
        let x = self.bot_aud1.forward(resize(x, 60, 120));
        let [_, nc, h, w] = x.dims();
        let x = x.reshape([b, m * nc, h, w]);
        let x = self.aspp.forward(self.bot_multiaud.forward(x));
        let x = resize(self.bot_aspp.forward(x), 240, 480);
        let x = relu(self.final_conv.forward(x)).reshape([b, 240 * 480]);
        split_heads(self.heads.forward(x))
    }
}

/// Our CPU-friendly network.
#[derive(Module, Debug)]
pub struct SmallNet {
    bs_w: Option<Param<Tensor<1>>>,
    pool: AvgPool2d,
    blocks: Vec<ConvBn>,
    fc1: Linear,
    fc2: Linear,
    mics: usize,
}

impl SmallNet {
    /// Builds the network for `mics` mics and `cin` feature channels per mic.
    pub fn new(cfg: &ModelConfig, mics: usize, cin: usize, device: &Device) -> Self {
        let mut chans = vec![mics * cin];
        chans.extend(cfg.small_widths.iter().copied());
        let blocks: Vec<ConvBn> = (0..cfg.small_widths.len())
            .map(|i| {
                ConvBn::new(
                    chans[i],
                    chans[i + 1],
                    3,
                    if i == 0 { 1 } else { 2 },
                    1,
                    device,
                )
            })
            .collect();
        // Frequency after 4× pooling: 64, then halved (ceil) by each stride-2 block.
        let mut fq = 64usize;
        for _ in 1..cfg.small_widths.len() {
            fq = fq.div_ceil(2);
        }
        let last = *chans.last().unwrap_or(&1);
        SmallNet {
            bs_w: cfg
                .background_sub
                .then(|| Param::from_tensor(Tensor::full([mics], 0.5, device))),
            pool: AvgPool2dConfig::new([4, 4]).with_strides([4, 4]).init(),
            blocks,
            fc1: LinearConfig::new(2 * last * fq, 64).init(device),
            fc2: LinearConfig::new(64, 4).init(device),
            mics,
        }
    }

    fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
        let [b, m, c, f, t] = spec.dims();
        // Pooling is linear, so pool(spec − w·E) = pool(spec) − w·pool(E): pool first, and the
        // full-resolution maps never enter the autodiff graph.
        let mut x = self.pool.forward(spec.reshape([b, m * c, f, t]));
        if let Some(w) = &self.bs_w {
            let e = self.pool.forward(profile.reshape([b, m * c, f, t]));
            let [_, _, fp, tp] = e.dims();
            let w = w.val().clamp(-0.01, 1.0).reshape([1, m, 1, 1, 1]);
            x = (x.reshape([b, m, c, fp, tp]) - e.reshape([b, m, c, fp, tp]) * w).reshape([
                b,
                m * c,
                fp,
                tp,
            ]);
        }
        for blk in &self.blocks {
            x = blk.forward(x);
        }
        let [_, ch, fq, _] = x.dims();
        // Footsteps are transients: keep the time-max beside the time-mean.
        let x = Tensor::cat(vec![x.clone().mean_dim(3), x.max_dim(3)], 1).reshape([b, 2 * ch * fq]);
        let x = leaky_relu(self.fc1.forward(x), 0.2);
        split_heads(self.fc2.forward(x))
    }
}

/// Counts learnable parameters, as torch's `sum(p.numel() for p in m.parameters())`: burn's
/// `num_params` also counts BatchNorm running means and variances (`RunningState` buffers),
/// which this skips by their field names (`running_mean`, `running_var`).
pub fn trainable_params<M: Module>(m: &M) -> usize {
    struct V {
        stack: Vec<String>,
        n: usize,
    }
    impl burn::module::ModuleVisitor for V {
        fn enter_module(&mut self, name: &str, _container_type: &str) {
            self.stack.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.stack.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            if !self.stack.last().is_some_and(|s| s.starts_with("running_")) {
                self.n += param.lazy_shape().num_elements();
            }
        }
    }
    let mut v = V {
        stack: Vec::new(),
        n: 0,
    };
    m.visit(&mut v);
    v.n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::FeatureKind;

    fn spec(kind: ModelKind, mics: usize) -> NetSpec {
        NetSpec::stft(
            ModelConfig {
                kind,
                ..Default::default()
            },
            mics,
            FeatureKind::Paper.channels(),
        )
    }

    #[test]
    fn paper_parameter_count_is_the_originals() {
        let net = spec(ModelKind::Paper, 4).init(&Device::flex());
        assert_eq!(trainable_params(&net), 8_374_472);
        let parts: usize = net.parts().iter().map(|p| p.1).sum();
        assert_eq!(parts, 8_374_472);
        let mut no_bs = spec(ModelKind::Paper, 4);
        no_bs.model.background_sub = false;
        assert_eq!(trainable_params(&no_bs.init(&Device::flex())), 8_366_404);
    }

    #[test]
    fn the_size_estimate_is_close_and_corrupt_specs_are_refused_before_allocating() {
        for (kind, m) in [
            (ModelKind::Paper, 4),
            (ModelKind::Small, 4),
            (ModelKind::Small, 1),
        ] {
            let s = spec(kind, m);
            s.validate().unwrap();
            let n = trainable_params(&s.init(&Device::flex())) as f64;
            let e = s.estimated_params();
            assert!(
                (e / n - 1.0).abs() < 0.05,
                "{kind:?} {m} mics: estimate {e}, actual {n}"
            );
        }
        // Found by sneak-fuzz (checkpoint target): a net.json with a huge width made
        // load_run allocate 38 GB and abort.
        let mut s = spec(ModelKind::Small, 4);
        s.model.small_widths = vec![32, 100_000, 64];
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("small_widths[1]") && e.contains("100000"), "{e}");
        s.model.small_widths = vec![4096; 16];
        let e = s.validate().unwrap_err().to_string();
        assert!(
            e.contains("estimated parameters") && e.contains("MAX_PARAMS"),
            "{e}"
        );
        let mut s = spec(ModelKind::Paper, 64);
        s.model.spec_feat_nc = 4096;
        assert!(s.validate().unwrap_err().to_string().contains("MAX_PARAMS"));
        for bad in [0, 65, usize::MAX] {
            let s = spec(ModelKind::Small, bad);
            assert!(s.validate().unwrap_err().to_string().contains("mics"));
        }
        let mut s = spec(ModelKind::Paper, 4);
        s.model.dilations = vec![2, 0];
        assert!(
            s.validate()
                .unwrap_err()
                .to_string()
                .contains("dilations[1]")
        );
    }

    #[test]
    fn small_is_well_under_a_million() {
        for m in [1, 2, 4, 8] {
            let n = trainable_params(&spec(ModelKind::Small, m).init(&Device::flex()));
            assert!(n < 1_000_000 && n > 10_000, "{m} mics: {n}");
        }
    }

    #[test]
    fn output_shapes() {
        let d = Device::flex();
        for (kind, m, b) in [(ModelKind::Small, 3, 2), (ModelKind::Paper, 2, 1)] {
            let net = spec(kind, m).init(&d).valid();
            let x = Tensor::<5>::random(
                [b, m, 2, 257, 345],
                burn::tensor::Distribution::Normal(0.0, 1.0),
                &d,
            );
            let o = net.forward(x.clone(), x);
            assert_eq!(o.sin.dims(), [b]);
            assert_eq!(o.presence.dims(), [b]);
            let s: Vec<f32> = o.sin.into_data().try_to_vec::<f32>().unwrap();
            assert!(s.iter().all(|v| v.abs() <= 1.0 && v.is_finite()));
        }
    }
}
