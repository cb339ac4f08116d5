//! Blocks shared by `paper` and `small`: conv + BN + activation, and `paper`'s ASPP.

use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{BatchNorm, BatchNormConfig, PaddingConfig2d};
use burn::tensor::activation::{leaky_relu, relu};
#[cfg(test)]
use burn::tensor::ops::{InterpolateMode, InterpolateOptions};
use burn::tensor::{Device, Tensor, TensorData};

/// Bilinear resize with aligned corners (the original's `F.interpolate(x, size, mode="bilinear",
/// align_corners=True)`) as two matrix products per channel, out = A · x · Bᵀ, where A (h′×h)
/// and B (w′×w) hold the 1-D linear-interpolation weights at the source coordinates
/// i·(n − 1)/(n′ − 1) ([`interpolation_weights`]); bilinear interpolation is separable, so
/// this is burn's `interpolate` up to float rounding (a unit test compares them). Written
/// this way because its gradient is two more matrix products, which every backend has, while
/// burn's CubeCL backends (wgpu, CUDA) have no backward for bilinear interpolation.
pub(super) fn resize(x: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
    let [n, c, h0, w0] = x.dims();
    let device = x.device();
    let x = if w0 == w {
        x
    } else {
        let bt = interpolation_weights(w0, w, &device); // [w0, w]
        x.reshape([n * c * h0, w0])
            .matmul(bt)
            .reshape([n, c, h0, w])
    };
    if h0 == h {
        return x;
    }
    let at = interpolation_weights(h0, h, &device); // [h0, h]
    x.swap_dims(2, 3)
        .reshape([n * c * w, h0])
        .matmul(at)
        .reshape([n, c, w, h])
        .swap_dims(2, 3)
}

/// `[n_in, n_out]`: column i holds the linear-interpolation weights of output sample i at the
/// source coordinate i·(n_in − 1)/(n_out − 1) (aligned corners; 0 when n_out = 1).
pub(super) fn interpolation_weights(n_in: usize, n_out: usize, device: &Device) -> Tensor<2> {
    let mut m = vec![0f32; n_in * n_out];
    for i in 0..n_out {
        let src = if n_out > 1 {
            i as f64 * (n_in - 1) as f64 / (n_out - 1) as f64
        } else {
            0.0
        };
        let p0 = (src.floor() as usize).min(n_in - 1);
        let p1 = (p0 + 1).min(n_in - 1);
        let frac = (src - p0 as f64) as f32;
        m[p0 * n_out + i] += 1.0 - frac;
        m[p1 * n_out + i] += frac;
    }
    Tensor::<2>::from_data(TensorData::new(m, [n_in, n_out]), device)
}

/// burn's own bilinear `interpolate`, for the test of [`resize`].
#[cfg(test)]
pub(super) fn resize_reference(x: Tensor<4>, h: usize, w: usize) -> Tensor<4> {
    burn::tensor::module::interpolate(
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
