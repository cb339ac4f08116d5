//! `compact`: a small network over `gcc-phat` features, for localisation that transfers to
//! unseen rooms (issue 12; the shape of the DCASE SELD baseline for microphone arrays, whose
//! input is the same per-pair GCC-PHAT, with its recurrent layer replaced by a temporal
//! convolution: our clips have 8 segments, not hundreds of frames).
//!
//! Input `[B, P, 1, L, S]` (pairs, lags, time segments, [`crate::gcc::GccSegments`]) and the
//! background profile of the same shape (the room's empty-room GCC-PHAT: where its steady
//! sources and the robot's own fans sit). Per segment, the P·L lags of the clip and the
//! profile's segment mean are encoded by two dense layers; a kernel-3 convolution over
//! segments mixes neighbouring segments (a footstep falls between two); mean and max over
//! segments pool; a dense layer and four linear heads give (sin θ, cos θ, near/far, presence).
//! The lag axis is kept dense, not convolved: a lag *is* a direction for a fixed pair, so
//! position along it carries the answer (a convolution would have to relearn that).
//!
//! sin and cos are not clamped (the paper's clamp to ±1 stops the gradient when both
//! saturate); the loss reads only their angle, or their distance to the unit vector.
//!
//! Trailing *distance rows* (the onset elevation profile, [`crate::model::NetSpec`]'s
//! `distance_rows`) bypass this trunk: a dense encoder of theirs and the trunk's pooled
//! features, detached, feed a near/far head (and with `model.compact_distance_presence` a
//! presence head) whose answers are reported. The trunk keeps its own near/far and presence
//! outputs as its tasks ([`Output::trunk_far`]), so it learns as it would without the heads:
//! a geometric distance cue cannot bend the direction.

use super::Output;
use super::heads::split_heads_unclamped;
use burn::module::Module;
use burn::nn::conv::{Conv1d, Conv1dConfig};
use burn::nn::{
    Dropout, DropoutConfig, LayerNorm, LayerNormConfig, Linear, LinearConfig, PaddingConfig1d,
};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};

/// The network.
#[derive(Module, Debug)]
pub struct CompactNet {
    input_norm: LayerNorm,
    segment_in: Linear,
    segment_hidden: Linear,
    temporal: Conv1d,
    fc: Linear,
    heads: Linear,
    dropout: Dropout,
    /// Trailing feature rows that are clip-level distance cues (the onset elevation profile):
    /// they bypass the segment encoder and reach the near/far head only (0: none).
    distance_rows: usize,
    /// Encoder of those rows' first segment (`d·L → h/4`).
    distance_in: Option<Linear>,
    /// The near/far head over the trunk's and the distance encoder's features.
    far_head: Option<Linear>,
    /// The presence head over the same features (`model.compact_distance_presence`).
    presence_head: Option<Linear>,
}

impl CompactNet {
    /// For inputs of `inputs` = P·L values per segment (`lags` = L values per row), the last
    /// `distance_rows` of the P rows routed to the near/far head (and, with `presence`, to a
    /// presence head) alone, and hidden width `h`.
    pub fn new(
        inputs: usize,
        lags: usize,
        (distance_rows, presence): (usize, bool),
        h: usize,
        dropout: f64,
        device: &Device,
    ) -> Self {
        let dist = distance_rows * lags;
        let inputs = inputs - dist;
        let head = || LinearConfig::new(h / 2 + (h / 4).max(1), 1).init(device);
        // The trunk first: its initial weights are those of the same network without
        // distance rows (one seeded device stream, drawn in this order).
        let input_norm = LayerNormConfig::new(2 * inputs).init(device);
        let segment_in = LinearConfig::new(2 * inputs, h).init(device);
        let segment_hidden = LinearConfig::new(h, h).init(device);
        let temporal = Conv1dConfig::new(h, h, 3)
            .with_padding(PaddingConfig1d::Explicit(1, 1))
            .init(device);
        let fc = LinearConfig::new(2 * h, h / 2).init(device);
        let heads = LinearConfig::new(h / 2, 4).init(device);
        let distance_in = (dist > 0).then(|| LinearConfig::new(dist, (h / 4).max(1)).init(device));
        CompactNet {
            distance_rows,
            distance_in,
            far_head: (dist > 0).then(head),
            presence_head: (dist > 0 && presence).then(head),
            input_norm,
            segment_in,
            segment_hidden,
            temporal,
            fc,
            heads,
            dropout: DropoutConfig::new(dropout).init(),
        }
    }

    /// Parameters of [`CompactNet::new`], for the spec's size check.
    pub fn params(
        inputs: usize,
        lags: usize,
        (distance_rows, presence): (usize, bool),
        h: usize,
    ) -> f64 {
        let d = (distance_rows * lags) as f64;
        let (i, h) = (inputs as f64 - d, h as f64);
        let heads = 1.0 + presence as u8 as f64;
        let distance = if d > 0.0 {
            (d + 1.0) * (h / 4.0) + heads * (h / 2.0 + h / 4.0 + 1.0)
        } else {
            0.0
        };
        distance
            + 4.0 * i
            + (2.0 * i + 1.0) * h
            + (h + 1.0) * h
            + (3.0 * h + 1.0) * h
            + (2.0 * h + 1.0) * (h / 2.0)
            + (h / 2.0 + 1.0) * 4.0
    }

    /// The near/far logit lowered by `by` (its decision moved to `by`; `crate::calibrate`).
    pub fn shift_far_logit(mut self, by: f32) -> Self {
        match self.far_head.take() {
            Some(h) => self.far_head = Some(super::heads::shift_bias(h, 0, by)),
            None => self.heads = super::heads::shift_bias(self.heads, 2, by),
        }
        self
    }

    /// Freezes the two segment layers (fine-tuning keeps what was learnt about lags).
    pub fn freeze_encoder(mut self) -> Self {
        self.segment_in = self.segment_in.freeze();
        self.segment_hidden = self.segment_hidden.freeze();
        self
    }

    /// Named parameter counts, for `info`.
    pub fn parts(&self) -> Vec<(&'static str, usize)> {
        use super::trainable_params as n;
        vec![
            (
                "input norm + segment encoder (2 dense)",
                n(&self.input_norm) + n(&self.segment_in) + n(&self.segment_hidden),
            ),
            ("temporal conv (k 3)", n(&self.temporal)),
            ("fc", n(&self.fc)),
            ("heads (sin, cos, near/far, presence)", n(&self.heads)),
            (
                "distance rows' encoder + near/far (and presence) head",
                self.distance_in.as_ref().map_or(0, n)
                    + self.far_head.as_ref().map_or(0, n)
                    + self.presence_head.as_ref().map_or(0, n),
            ),
        ]
    }

    /// Forward pass; `spec`, `profile`: `[B, P, 1, L, S]`.
    pub fn forward(&self, spec: Tensor<5>, profile: Tensor<5>) -> Output {
        let [_, rows, ..] = spec.dims();
        let d = self.distance_rows.min(rows.saturating_sub(1));
        let distance = (d > 0).then(|| spec.clone().narrow(1, rows - d, d));
        let (spec, profile) = if d > 0 {
            (spec.narrow(1, 0, rows - d), profile.narrow(1, 0, rows - d))
        } else {
            (spec, profile)
        };
        let [b, p, c, l, s] = spec.dims();
        let n = p * c * l;
        let x = spec.reshape([b, n, s]).swap_dims(1, 2); // [B, S, P·L]
        let e = profile
            .reshape([b, n, s])
            .mean_dim(2)
            .reshape([b, 1, n])
            .repeat_dim(1, s);
        // GCC-PHAT values are small (a clip's mean over lags is ~0.01): normalise each
        // segment's vector so the first layer starts in its working range.
        let x = self.input_norm.forward(Tensor::cat(vec![x, e], 2));
        let h = relu(self.segment_in.forward(x));
        let h = relu(self.segment_hidden.forward(self.dropout.forward(h)));
        let h = relu(self.temporal.forward(h.swap_dims(1, 2))); // [B, H, S]
        let [_, w, _] = h.dims();
        let pooled = Tensor::cat(vec![h.clone().mean_dim(2), h.max_dim(2)], 1).reshape([b, 2 * w]);
        let z = self.dropout.forward(relu(self.fc.forward(pooled)));
        let mut out = split_heads_unclamped(self.heads.forward(z.clone()));
        if let (Some(x), Some(enc), Some(head)) = (distance, &self.distance_in, &self.far_head) {
            // A clip-level row repeats in every segment: its first segment is the clip's.
            let x = x.narrow(4, 0, 1).reshape([b, d * l]);
            // The heads read the trunk's features without training them (the trunk keeps its
            // own near/far output as a task: `Output::trunk_far`), and no dropout of their own
            // (its masks would come from the trunk's stream): the trunk learns as it would
            // without them.
            let dz = relu(enc.forward(x));
            let zd = Tensor::cat(vec![z.detach(), dz], 1);
            if let Some(p) = &self.presence_head {
                let presence = p.forward(zd.clone()).reshape([b]);
                out.trunk_presence = Some(std::mem::replace(&mut out.presence, presence));
            }
            let far = head.forward(zd).reshape([b]);
            out.trunk_far = Some(std::mem::replace(&mut out.far, far));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::Distribution;

    /// The heads that read the distance rows learn from the near/far and presence losses; the
    /// trunk learns only from its own outputs (`trunk_far`, `trunk_presence`, the direction).
    #[test]
    fn the_distance_heads_do_not_train_the_trunk() {
        let d = Device::flex().autodiff();
        let (rows, lags) = (7, 33);
        let net = CompactNet::new(rows * lags, lags, (1, true), 16, 0.0, &d);
        let x = || Tensor::<5>::random([3, rows, 1, lags, 8], Distribution::Normal(0.0, 1.0), &d);
        let nonzero =
            |g: Option<Tensor<2>>| g.is_some_and(|g| g.abs().sum().into_scalar::<f32>() > 0.0);
        let (far_head, fc) = (net.far_head.as_ref().unwrap(), &net.fc);

        let (a, b) = (x(), x());
        let out = net.forward(a, b);
        let grads = (out.far + out.presence).sum().backward();
        assert!(nonzero(far_head.weight.val().grad(&grads)));
        assert!(nonzero(
            net.distance_in.as_ref().unwrap().weight.val().grad(&grads)
        ));
        assert!(
            !nonzero(fc.weight.val().grad(&grads)),
            "the heads reached the trunk"
        );

        let (a, b) = (x(), x());
        let out = net.forward(a, b);
        let trunk = out.trunk_far.unwrap() + out.trunk_presence.unwrap();
        let grads = trunk.sum().backward();
        assert!(nonzero(fc.weight.val().grad(&grads)));
        assert!(!nonzero(far_head.weight.val().grad(&grads)));
    }
}
