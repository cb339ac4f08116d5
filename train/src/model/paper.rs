//! `paper`: the original network (`DeepWV3PlusMultilossLearnBacksubDepth`), see the module doc
//! of [`super`].

use super::heads::split_heads;
use super::layers::{Aspp, ConvBn, ConvBnRelu, resize};
use super::{ModelConfig, Output, trainable_params};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Initializer, Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::relu;
use burn::tensor::module::conv2d;
use burn::tensor::ops::{ConvOptions, PadMode};
use burn::tensor::{Device, Tensor};

/// Learned background subtraction of `paper`.
#[derive(Module, Debug)]
pub struct BackSub {
    c1: ConvBn,
    c2: ConvBn,
    lin: Linear,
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

    /// The near/far logit lowered by `by` (its decision moved to `by`; `crate::calibrate`).
    pub fn shift_far_logit(mut self, by: f32) -> Self {
        self.heads = super::heads::shift_bias(self.heads, 2, by);
        self
    }

    /// Freezes the per-mic encoder and the background-subtraction branch (fine-tuning).
    pub fn freeze_encoder(mut self) -> Self {
        self.encoder = self.encoder.freeze();
        self.backsub = self.backsub.map(|b| b.freeze());
        self
    }

    /// Named parameter counts of the top-level parts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        vec![
            (
                "encoder (4 × unet_conv, shared)",
                trainable_params(&self.encoder),
            ),
            ("bot_aud1 (1×1, shared)", trainable_params(&self.bot_aud1)),
            ("bot_multiaud (1×1)", trainable_params(&self.bot_multiaud)),
            ("aspp", trainable_params(&self.aspp)),
            ("bot_aspp (1×1)", trainable_params(&self.bot_aspp)),
            ("final (3×3)", trainable_params(&self.final_conv)),
            (
                "heads (sin, cos, near/far, presence)",
                trainable_params(&self.heads),
            ),
            (
                "learned back-sub CNN + linear",
                self.backsub.as_ref().map_or(0, trainable_params),
            ),
        ]
    }

    /// Forward pass; `spec`, `profile`: `[B, M, C, F, T]`.
    pub fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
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
        // The original resizes the encoder's 512 channels to 60×120, then projects them to
        // 256 (1×1, no bias); a 1×1 conv mixes channels and a resize mixes pixels, both
        // linearly, so they commute: projecting first resizes half the channels, and the
        // projection runs on 16×21 pixels instead of 60×120.
        let x = resize(self.bot_aud1.forward(x), 60, 120);
        let [_, nc, h, w] = x.dims();
        let x = x.reshape([b, m * nc, h, w]);
        let x = self.aspp.forward(self.bot_multiaud.forward(x));
        let x = self.resized_final_conv(self.bot_aspp.forward(x), 240, 480);
        let x = relu(x).reshape([b, 240 * 480]);
        split_heads(self.heads.forward(x))
    }

    /// `final_conv(resize(y, h, w))`, the original's last stage, with the resize moved inside
    /// the convolution. A 3×3 kernel over C channels is nine 1×1 projections (C → 1, one per
    /// tap k) whose outputs are summed shifted by the tap's offset:
    /// conv(u)[i, j] = Σ_k (W_k · u)[i + dy_k, j + dx_k], zero outside the map. Resizing acts
    /// on every channel alike and the projections mix channels only, so
    /// W_k · resize(y) = resize(W_k · y): the nine projections run on `y` (60×120), nine
    /// channels are resized instead of 256, and the shifted sum replaces a 3×3 convolution over
    /// 256 channels at 240×480 — whose input alone (B × 256 × 240 × 480 floats, 472 MB at
    /// batch 4) is more than a wgpu buffer may hold. The same function up to float rounding
    /// (a unit test compares it with the direct form); the weight keeps the original's
    /// `[1, 256, 3, 3]`.
    fn resized_final_conv(&self, y: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
        let [b, c, _, _] = y.dims();
        let kernel = self.final_conv.weight.val(); // [1, C, 3, 3]
        let taps = kernel.reshape([c, 9]).transpose().reshape([9, c, 1, 1]);
        let z = conv2d(y, taps, None, ConvOptions::new([1, 1], [0, 0], [1, 1], 1));
        let z = resize(z, h, w).pad((1, 1, 1, 1), PadMode::Constant(0.0));
        let tap = |k: usize| {
            let (dy, dx) = (k / 3, k % 3);
            z.clone().slice([0..b, k..k + 1, dy..dy + h, dx..dx + w])
        };
        (1..9).fold(tap(0), |sum, k| sum + tap(k))
    }

    /// The original's last stage as written (resize, then the 3×3 conv), for the test of
    /// [`PaperNet::resized_final_conv`].
    #[cfg(test)]
    pub(super) fn direct_final_conv(&self, y: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
        self.final_conv.forward(resize(y, h, w))
    }

    /// [`PaperNet::resized_final_conv`], for its test.
    #[cfg(test)]
    pub(super) fn final_conv_for_test(&self, y: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
        self.resized_final_conv(y, h, w)
    }
}
