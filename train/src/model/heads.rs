//! The four per-clip outputs ([`Output`]) split from a `[batch, 4]` head.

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
    }
}
