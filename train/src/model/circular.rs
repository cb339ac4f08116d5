//! `circular`: a network over `srp-phat` maps ([`crate::srp`]) that works on the azimuth axis
//! with circular convolutions, so what it learns about one direction holds for every direction
//! (the translation equivariance of SRP-DNN's and Cross3D's convolutions over direction maps).
//!
//! Input `[B, 1, E, A, S]` (elevation rows, azimuth bins, time segments) and the room's
//! empty-room map of the same shape (steady sources, the robot's own fans). Both are stacked as
//! 2E channels; three `[k, 1]` convolutions, circularly padded along azimuth, map them to
//! features; a last one gives one logit per (azimuth, segment), maxed over segments, plus a
//! learned per-azimuth bias (the robot's body and fans sit at fixed robot-frame directions,
//! the one thing that is not rotation invariant). The angle is read out as the softmax-weighted
//! mean of the bins' unit vectors, `(Σ p_k sin a_k, Σ p_k cos a_k)`; near/far and presence come
//! from the features' global mean and max.

use super::Output;
use burn::module::{Module, Param};
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig};
use burn::tensor::activation::{relu, softmax};
use burn::tensor::{Device, Tensor};

/// Kernel length along azimuth (bins).
pub const KERNEL: usize = 7;

/// The network.
#[derive(Module, Debug)]
pub struct CircularNet {
    convs: Vec<Conv2d>,
    logit: Conv2d,
    az_bias: Param<Tensor<1>>,
    heads: Linear,
    azimuths: usize,
}

fn conv(cin: usize, cout: usize, device: &Device) -> Conv2d {
    Conv2dConfig::new([cin, cout], [KERNEL, 1]).init(device)
}

impl CircularNet {
    /// For `elevations` rows, `azimuths` bins and hidden width `w`.
    pub fn new(elevations: usize, azimuths: usize, w: usize, device: &Device) -> Self {
        CircularNet {
            convs: vec![
                conv(2 * elevations, w, device),
                conv(w, w, device),
                conv(w, w, device),
            ],
            logit: conv(w, 1, device),
            az_bias: Param::from_tensor(Tensor::zeros([azimuths], device)),
            heads: LinearConfig::new(2 * w, 2).init(device),
            azimuths,
        }
    }

    /// Parameters of [`CircularNet::new`].
    pub fn params(elevations: usize, azimuths: usize, w: usize) -> f64 {
        let (e, a, w, k) = (elevations as f64, azimuths as f64, w as f64, KERNEL as f64);
        k * (2.0 * e * w + 2.0 * w * w + w) + 4.0 * w + 1.0 + a + (2.0 * w + 1.0) * 2.0
    }

    /// Named parameter counts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        use super::trainable_params as n;
        vec![
            ("circular convs (3)", n(&self.convs)),
            ("logit conv + azimuth bias", n(&self.logit) + self.azimuths),
            ("heads (near/far, presence)", n(&self.heads)),
        ]
    }

    /// The near/far logit lowered by `by` (its decision moved to `by`; `crate::calibrate`).
    pub fn shift_far_logit(mut self, by: f32) -> Self {
        self.heads = super::heads::shift_bias(self.heads, 0, by);
        self
    }

    /// Freezes the convolutions (fine-tuning keeps the direction features).
    pub fn freeze_encoder(mut self) -> Self {
        self.convs = self.convs.into_iter().map(|c| c.freeze()).collect();
        self
    }

    /// Forward pass; `spec`, `profile`: `[B, 1, E, A, S]`.
    pub fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
        let [b, m, e, a, s] = spec.dims();
        let x = Tensor::cat(
            vec![
                spec.reshape([b, m * e, a, s]),
                profile.reshape([b, m * e, a, s]),
            ],
            1,
        );
        let mut h = x;
        for c in &self.convs {
            h = relu(c.forward(wrap(h)));
        }
        let l = self
            .logit
            .forward(wrap(h.clone()))
            .max_dim(3)
            .reshape([b, a])
            + self.az_bias.val().reshape([1, a]);
        let p = softmax(l, 1);
        let device = p.device();
        let az: Vec<f32> = (0..a)
            .map(|k| (k as f64 * std::f64::consts::TAU / a as f64) as f32)
            .collect();
        let az = Tensor::<1>::from_floats(az.as_slice(), &device).reshape([1, a]);
        let sin = (p.clone() * az.clone().sin()).sum_dim(1).reshape([b]);
        let cos = (p * az.cos()).sum_dim(1).reshape([b]);
        let [_, w, _, _] = h.dims();
        let flat = h.reshape([b, w, a * s]);
        let pooled =
            Tensor::cat(vec![flat.clone().mean_dim(2), flat.max_dim(2)], 1).reshape([b, 2 * w]);
        let o = self.heads.forward(pooled);
        Output {
            sin,
            cos,
            far: o.clone().narrow(1, 0, 1).reshape([b]),
            presence: o.narrow(1, 1, 1).reshape([b]),
            trunk_far: None,
            trunk_presence: None,
        }
    }
}

/// Pads the azimuth axis (dim 2) circularly by `KERNEL / 2` on each side.
fn wrap(x: Tensor<4>) -> Tensor<4> {
    let [_, _, a, _] = x.dims();
    let p = KERNEL / 2;
    Tensor::cat(
        vec![x.clone().narrow(2, a - p, p), x.clone(), x.narrow(2, 0, p)],
        2,
    )
}
