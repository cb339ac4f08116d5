//! Decision thresholds chosen on rooms held out from training (`data.calibration_rooms`).
//!
//! A network's near/far logit is trained at the training rooms' balance: in rooms it has not
//! seen its scores shift (in sneak's own held-out rooms the transfer recipe said "far" for ≈ 50 %
//! of clips where 60 % are, docs/transfer.md), so the threshold at logit 0 is not the accurate
//! one even in rooms of the same generator. After training, the run moves the near/far head's
//! bias so that logit 0 is the threshold a logistic fit on the calibration rooms' clips gives
//! ([`far_threshold`]); every reader of the run (eval, predict, fine-tuning) then sees the
//! calibrated decision without knowing of it. The shift is reported in `summary.json`.

use crate::data::{Clip, ClipSet};
use crate::error::Result;
use crate::eval::{EvalOptions, Prediction};
use crate::model::Net;
use burn::module::Module;
use std::sync::Arc;

/// `net` with its near/far decision moved to the threshold fitted on `set`'s clips
/// ([`far_threshold`]), and that threshold as a logit of `net` (None without labelled clips:
/// `net` unchanged).
pub fn calibrate_far(net: Net, set: &Arc<ClipSet>, o: &EvalOptions) -> Result<(Net, Option<f64>)> {
    let (preds, _) = crate::eval::predict_set(&net.valid(), set.clone(), o)?;
    match far_threshold_of(&set.clips[..preds.len()], &preds) {
        Some(t) => Ok((net.shift_far_logit(t as f32), Some(t))),
        None => Ok((net, None)),
    }
}

/// [`far_threshold`] of a set's clips and their predictions (same order).
pub fn far_threshold_of(clips: &[Clip], preds: &[Prediction]) -> Option<f64> {
    far_threshold(
        clips
            .iter()
            .zip(preds)
            .filter_map(|(c, p)| p.far_logit.map(|l| (c.far, l))),
    )
}

/// The near/far logit threshold fitted on `(label, logit)` pairs (label 1 far, 0 near, −1
/// unlabelled and ignored): the bias of a one-parameter logistic calibration (Platt, "Probabilistic
/// outputs for support vector machines", 1999, without the slope), i.e. the `t` minimising the
/// binary cross-entropy of σ(l − t), where the mean of σ(l − t) equals the fraction of far clips.
/// Unlike the most accurate threshold, which on a few hundred clips jumps between the plateaus
/// of a flat accuracy curve (with 128 pretraining rooms it put sneak's held-out near/far at 56 %
/// where the fit gives 69 %, docs/transfer.md), the fit moves smoothly with every clip.
/// With one class only, one logit unit beyond every clip; `None` without labelled pairs.
pub fn far_threshold(pairs: impl IntoIterator<Item = (f32, f32)>) -> Option<f64> {
    let scored: Vec<(f64, f64)> = pairs
        .into_iter()
        .filter(|&(far, l)| far >= 0.0 && l.is_finite())
        .map(|(far, l)| (l as f64, if far > 0.5 { 1.0 } else { 0.0 }))
        .collect();
    let (lo, hi) = scored
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.0), hi.max(s.0))
        });
    let far: f64 = scored.iter().map(|s| s.1).sum();
    if scored.is_empty() {
        return None;
    } else if far == scored.len() as f64 {
        return Some(lo - 1.0);
    } else if far == 0.0 {
        return Some(hi + 1.0);
    }
    // Σ σ(l − t) falls monotonically in t from n to 0: bisect for Σ σ(l − t) = far, which
    // lies within the logits' range widened by the odds of the rarer class.
    let sigmoid = |x: f64| 1.0 / (1.0 + (-x).exp());
    let excess = |t: f64| scored.iter().map(|s| sigmoid(s.0 - t)).sum::<f64>() - far;
    let n = scored.len() as f64;
    let (mut a, mut b) = (lo - n.ln() - 1.0, hi + n.ln() + 1.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if excess(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    Some(0.5 * (a + b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_threshold_makes_the_mean_far_probability_the_far_fraction() {
        // Far clips score −1, 2 and 1.5, near ones −3, −2.5 and 0.5; an unlabelled one at 5.
        let labels = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, -1.0];
        let logits = [-1.0, 2.0, 1.5, -3.0, -2.5, 0.5, 5.0];
        let t = far_threshold(labels.into_iter().zip(logits)).unwrap();
        let sigmoid = |x: f64| 1.0 / (1.0 + (-x).exp());
        let mean: f64 = logits[..6]
            .iter()
            .map(|&l| sigmoid(l as f64 - t))
            .sum::<f64>()
            / 6.0;
        assert!((mean - 0.5).abs() < 1e-9, "{t}: {mean}");
        // It is the cross-entropy's minimum: moving it either way costs.
        let bce = |t: f64| -> f64 {
            labels[..6]
                .iter()
                .zip(&logits[..6])
                .map(|(&y, &l)| {
                    let q = sigmoid(l as f64 - t);
                    -(y as f64 * q.ln() + (1.0 - y as f64) * (1.0 - q).ln())
                })
                .sum()
        };
        assert!(bce(t) < bce(t - 0.05) && bce(t) < bce(t + 0.05), "{t}");
        // More far clips move it down: more of the same logits are called far.
        let more_far = [1.0, 1.0, 1.0, 1.0, 0.0, 0.0];
        let t2 = far_threshold(more_far.into_iter().zip(logits)).unwrap();
        assert!(t2 < t, "{t2} vs {t}");
        assert_eq!(far_threshold([(-1.0, 3.0)]), None);
    }

    #[test]
    fn one_class_puts_the_threshold_beyond_every_logit() {
        let t = far_threshold([(1.0, -4.0), (1.0, -2.0)]).unwrap();
        assert!(t < -4.0, "{t}");
        let t = far_threshold([(0.0, -4.0), (0.0, -2.0)]).unwrap();
        assert!(t > -2.0, "{t}");
    }
}
