//! `small`: our CPU-friendly network, see the module doc of [`super`].

use super::heads::split_heads;
use super::layers::ConvBn;
use super::{ModelConfig, Output, trainable_params};
use burn::module::{Module, Param};
use burn::nn::pool::{AvgPool2d, AvgPool2dConfig};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::leaky_relu;
use burn::tensor::{Device, Tensor};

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

    /// The near/far logit lowered by `by` (its decision moved to `by`; `crate::calibrate`).
    pub fn shift_far_logit(mut self, by: f32) -> Self {
        self.fc2 = super::heads::shift_bias(self.fc2, 2, by);
        self
    }

    /// Freezes all conv blocks but the last two (fine-tuning).
    pub fn freeze_encoder(mut self) -> Self {
        let k = self.blocks.len().saturating_sub(2);
        self.blocks = self
            .blocks
            .into_iter()
            .enumerate()
            .map(|(i, b)| if i < k { b.freeze() } else { b })
            .collect();
        self
    }

    /// Named parameter counts of the top-level parts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        vec![
            (
                "back-sub weights (per mic)",
                self.bs_w.as_ref().map_or(0, trainable_params),
            ),
            ("conv blocks", trainable_params(&self.blocks)),
            ("fc1", trainable_params(&self.fc1)),
            ("heads", trainable_params(&self.fc2)),
        ]
    }

    /// Forward pass; `spec`, `profile`: `[B, M, C, F, T]`.
    pub fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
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
