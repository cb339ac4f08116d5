//! Decision thresholds chosen on rooms held out from training (`data.calibration_rooms`).
//!
//! A network's near/far logit is trained at the training rooms' balance: in rooms it has not
//! seen its scores shift (in sneak's own held-out rooms the transfer recipe said "far" for ≈ 50 %
//! of clips where 60 % are, docs/transfer.md), so the threshold at logit 0 is not the accurate
//! one even in rooms of the same generator. After training, the run moves the near/far head's
//! bias so that logit 0 is the threshold most accurate on the calibration rooms' clips; every
//! reader of the run (eval, predict, fine-tuning) then sees the calibrated decision without
//! knowing of it. The shift is reported in `summary.json`.

use crate::data::{Clip, ClipSet};
use crate::error::Result;
use crate::eval::{EvalOptions, Prediction};
use crate::model::Net;
use burn::module::Module;
use std::sync::Arc;

/// `net` with its near/far decision moved to the threshold most accurate on `set`'s clips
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

/// The near/far logit threshold most accurate on `(label, logit)` pairs (label 1 far, 0 near,
/// −1 unlabelled and ignored): the midpoint between two neighbouring sorted logits, or one
/// beyond the ends; among equally accurate thresholds the one nearest 0 (the training's own).
/// `None` without labelled pairs.
pub fn far_threshold(pairs: impl IntoIterator<Item = (f32, f32)>) -> Option<f64> {
    let mut scored: Vec<(f64, bool)> = pairs
        .into_iter()
        .filter(|&(far, l)| far >= 0.0 && l.is_finite())
        .map(|(far, l)| (l as f64, far > 0.5))
        .collect();
    if scored.is_empty() {
        return None;
    }
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Threshold below every logit: every clip called far.
    let mut correct = scored.iter().filter(|s| s.1).count();
    let mut best = (correct, scored[0].0 - 1.0);
    let candidate = |i: usize| match scored.get(i + 1) {
        Some(next) => 0.5 * (scored[i].0 + next.0),
        None => scored[i].0 + 1.0,
    };
    for i in 0..scored.len() {
        // Moving the threshold above clip i calls it near.
        correct = if scored[i].1 {
            correct - 1
        } else {
            correct + 1
        };
        let t = candidate(i);
        if correct > best.0 || (correct == best.0 && t.abs() < best.1.abs()) {
            best = (correct, t);
        }
    }
    Some(best.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_threshold_is_the_most_accurate_and_ignores_unlabelled_clips() {
        // Far clips score −1 and 2, near ones −3, −2.5; an unlabelled one (−1) at 5. Logit 0
        // calls the far clip at −1 near (3 of 4 right); between −2.5 and −1 all 4 are.
        let labels = [1.0, 1.0, 0.0, 0.0, -1.0];
        let pairs = |l: [f32; 5]| labels.into_iter().zip(l).collect::<Vec<_>>();
        let t = far_threshold(pairs([-1.0, 2.0, -3.0, -2.5, 5.0])).unwrap();
        assert!((t - -1.75).abs() < 1e-9, "{t}");
        // Already separated at 0: of the equally good thresholds, the one nearest 0.
        let t = far_threshold(pairs([1.0, 2.0, -3.0, -0.5, 5.0])).unwrap();
        assert!((t - 0.25).abs() < 1e-9, "{t}");
        assert_eq!(far_threshold([(-1.0, 3.0)]), None);
    }

    #[test]
    fn all_far_clips_put_the_threshold_below_every_logit() {
        let t = far_threshold([(1.0, -4.0), (1.0, -2.0)]).unwrap();
        assert!(t < -4.0, "{t}");
    }
}
