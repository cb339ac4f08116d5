//! Blocks shared by `paper` and `small`: conv + BN + activation, and `paper`'s ASPP.

use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, PaddingConfig2d};
use burn::tensor::activation::{leaky_relu, relu};
use burn::tensor::module::interpolate;
use burn::tensor::ops::{InterpolateMode, InterpolateOptions};
use burn::tensor::{Device, Tensor};

pub(super) fn resize(x: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
    interpolate(
        x,
        InterpolateOptions::new(InterpolateMode::Bilinear).with_output_size([h, w]),
    )
}
/// Conv + BatchNorm + LeakyReLU(0.2) (the original's `unet_conv` when k4 s2 p1).
#[derive(Module, Debug)]
pub struct ConvBn {
    conv: Conv2d,
    bn: BatchNorm,
}

impl ConvBn {
    pub(super) fn new(i: usize, o: usize, k: usize, s: usize, p: usize, device: &Device) -> Self {
        ConvBn {
            conv: Conv2dConfig::new([i, o], [k, k])
                .with_stride([s, s])
                .with_padding(PaddingConfig2d::Explicit(p, p, p, p))
                .init(device),
            bn: BatchNormConfig::new(o).init(device),
        }
    }
    pub(super) fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        leaky_relu(self.bn.forward(self.conv.forward(x)), 0.2)
    }
}
/// `[B, C]` conv + BN + ReLU branch of the ASPP.
#[derive(Module, Debug)]
pub struct ConvBnRelu {
    conv: Conv2d,
    bn: BatchNorm,
}

impl ConvBnRelu {
    pub(super) fn new(i: usize, o: usize, k: usize, d: usize, device: &Device) -> Self {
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
    pub(super) fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        relu(self.bn.forward(self.conv.forward(x)))
    }
}

/// Atrous spatial pyramid pooling.
#[derive(Module, Debug)]
pub struct Aspp {
    pub(super) pool: ConvBnRelu,
    pub(super) one: ConvBnRelu,
    pub(super) dilated: Vec<ConvBnRelu>,
}

impl Aspp {
    pub(super) fn forward(&self, x: Tensor<4>) -> Tensor<4> {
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
