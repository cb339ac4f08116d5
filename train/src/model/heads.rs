//! The four per-clip outputs ([`Output`]) split from a `[batch, 4]` head.

use burn::nn::Linear;
use burn::tensor::Tensor;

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
    /// The trunk's own near/far logit when a separate head gives `far` (`compact` with
    /// distance rows): still the trunk's task in the loss (`crate::loss`), never reported.
    pub trunk_far: Option<Tensor<1>>,
    /// The same for presence (`model.compact_distance_presence`).
    pub trunk_presence: Option<Tensor<1>>,
}

/// The heads without the clamp of sin and cos (for [`super::CompactNet`]).
pub(super) fn split_heads_unclamped(o: Tensor<2>) -> Output {
    let [b, _] = o.dims();
    let col = |i: usize| o.clone().narrow(1, i, 1).reshape([b]);
    Output {
        sin: col(0),
        cos: col(1),
        far: col(2),
        presence: col(3),
        trunk_far: None,
        trunk_presence: None,
    }
}

/// The heads, sin and cos clamped to [−1, 1] (the original's "linear" activation).
pub(super) fn split_heads(o: Tensor<2>) -> Output {
    let [b, _] = o.dims();
    let col = |i: usize| o.clone().narrow(1, i, 1).reshape([b]);
    Output {
        sin: col(0).clamp(-1.0, 1.0),
        cos: col(1).clamp(-1.0, 1.0),
        far: col(2),
        presence: col(3),
        trunk_far: None,
        trunk_presence: None,
    }
}

/// `lin` with `by` subtracted from the bias of output `col`: a logit's decision moved to `by`
/// (calibration, `crate::calibrate`); a layer without bias is returned as it is.
pub(super) fn shift_bias(mut lin: Linear, col: usize, by: f32) -> Linear {
    lin.bias = lin.bias.map(|b| {
        b.map(|t| {
            let mut v = vec![0.0f32; t.dims()[0]];
            if let Some(x) = v.get_mut(col) {
                *x = by;
            }
            let shift = Tensor::<1>::from_floats(v.as_slice(), &t.device());
            t - shift
        })
    });
    lin
}
