//! `paper`: the original network (`DeepWV3PlusMultilossLearnBacksubDepth`), see the module doc
//! of [`super`].

use super::heads::split_heads;
use super::layers::{Aspp, ConvBn, ConvBnRelu, resize};
use super::{ModelConfig, Output, trainable_params};
use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Initializer, Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::relu;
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
        let x = self.bot_aud1.forward(resize(x, 60, 120));
        let [_, nc, h, w] = x.dims();
        let x = x.reshape([b, m * nc, h, w]);
        let x = self.aspp.forward(self.bot_multiaud.forward(x));
        let x = resize(self.bot_aspp.forward(x), 240, 480);
        let x = relu(self.final_conv.forward(x)).reshape([b, 240 * 480]);
        split_heads(self.heads.forward(x))
    }
}
