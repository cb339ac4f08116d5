//! The original's losses (`train.py`, `get_loss_and_pred`).
//!
//! * Angle: θ̂ = atan2(sin, cos) shifted into [0, 2π); the per-clip error is the wrap-around
//!   distance min(|θ̂ − θ|, 2π − |θ̂ − θ|) in pixels of a 1440-px panorama (× 1440/2π), L1,
//!   summed over person clips and divided by (n_person + 1e-8). Gradients flow through atan2.
//! * Near/far: BCE-with-logits over clips with a valid depth (target −1 masked), mean over them.
//! * Presence: BCE-with-logits with pos_weight (n_empty / n_person), mean over the batch.
//! * Total: reg_w · angle + depth_w · near/far + cls_w · presence (+ depth_w · the trunk's own
//!   near/far BCE and cls_w · its presence BCE when the network reports them from separate
//!   heads: they stay the trunk's tasks).
//!
//! With `loss.angle = "vector"` the angle term is instead the mean over person clips of
//! (sin − sin θ)² + (cos − cos θ)², the Cartesian DOA regression of the SELD baselines
//! (Adavanne et al. 2019); `angle_px` is still reported, in pixels, for comparison.

use crate::config::{AngleLoss, LossConfig};
use crate::model::Output;
use burn::tensor::Tensor;
use std::f32::consts::PI;

/// Pixels per radian of the 1440-px panorama.
pub const PX_PER_RAD: f32 = sneak_format::label::PANORAMA_WIDTH_PX_F32 / (2.0 * PI);

/// The loss terms of one batch.
#[derive(Clone, Debug)]
pub struct Losses {
    /// Weighted total.
    pub total: Tensor<1>,
    /// Angle L1, pixels.
    pub angle_px: Tensor<1>,
    /// Near/far BCE.
    pub far: Tensor<1>,
    /// Presence BCE.
    pub presence: Tensor<1>,
}

/// Wrap-around angular distance in radians, elementwise; `theta` in [0, 2π).
pub fn wrap_distance(sin: Tensor<1>, cos: Tensor<1>, theta: Tensor<1>) -> Tensor<1> {
    let a = sin.atan2(cos);
    let neg = a.clone().lower_elem(0.0).float();
    let a = a + neg * (2.0 * PI);
    let d = (a - theta).abs();
    let wrap = d.clone().greater_elem(PI);
    let other = d.clone().neg().add_scalar(2.0 * PI);
    d.mask_where(wrap, other)
}

/// Elementwise BCE with logits and pos_weight: (1−y)·x + (1 + (p−1)·y)·(log(1+e^{−|x|}) + max(−x, 0)).
pub fn bce_with_logits(x: Tensor<1>, y: Tensor<1>, pos_weight: f32) -> Tensor<1> {
    let l = y.clone().mul_scalar(pos_weight - 1.0).add_scalar(1.0);
    let sp = x.clone().abs().neg().exp().log1p() + x.clone().neg().clamp_min(0.0);
    y.neg().add_scalar(1.0) * x + l * sp
}

/// The original's total loss for a batch. `person`: 0/1; `far`: 1/0/−1 (masked).
pub fn losses(
    out: &Output,
    theta: Tensor<1>,
    person: Tensor<1>,
    far: Tensor<1>,
    cfg: &LossConfig,
    pos_weight: f32,
) -> Losses {
    let n_person = person.clone().sum();
    let d = wrap_distance(out.sin.clone(), out.cos.clone(), theta.clone()).mul_scalar(PX_PER_RAD);
    let angle_px = (d * person.clone()).sum() / n_person.clone().add_scalar(1e-8);
    let angle_term = match cfg.angle {
        AngleLoss::Pixels => angle_px.clone(),
        AngleLoss::Vector => {
            let es = out.sin.clone() - theta.clone().sin();
            let ec = out.cos.clone() - theta.cos();
            ((es.clone() * es + ec.clone() * ec) * person.clone()).sum() / n_person.add_scalar(1e-8)
        }
    };
    let valid = far.clone().greater_equal_elem(0.0).float();
    let n_valid = valid.clone().sum().clamp_min(1.0);
    let far_target = far.clamp_min(0.0);
    let far_bce = |l: Tensor<1>| {
        (bce_with_logits(l, far_target.clone(), 1.0) * valid.clone()).sum() / n_valid.clone()
    };
    let pres_bce = |l: Tensor<1>| bce_with_logits(l, person.clone(), pos_weight).mean();
    let far_l = far_bce(out.far.clone());
    let pres = pres_bce(out.presence.clone());
    let mut total = angle_term.mul_scalar(cfg.reg_w)
        + far_l.clone().mul_scalar(cfg.depth_w)
        + pres.clone().mul_scalar(cfg.cls_w);
    // The trunk's own answers, its tasks beside the heads that report them.
    if let Some(trunk) = out.trunk_far.clone() {
        total = total + far_bce(trunk).mul_scalar(cfg.depth_w);
    }
    if let Some(trunk) = out.trunk_presence.clone() {
        total = total + pres_bce(trunk).mul_scalar(cfg.cls_w);
    }
    Losses {
        total,
        angle_px,
        far: far_l,
        presence: pres,
    }
}

/// Exact wrap-around distance in degrees, host side (the baselines' estimators score with it
/// too, so it lives in `sneak-doa`).
pub use sneak_doa::angle::wrap_deg;

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::Device;

    fn t(v: &[f32]) -> Tensor<1> {
        Tensor::from_floats(v, &Device::flex())
    }

    #[test]
    fn wrap_around_at_0_and_360() {
        // Prediction 359°, truth 1°: 2°, not 358°. Prediction 1°, truth 359°: 2°.
        let p = [
            359f32.to_radians(),
            1f32.to_radians(),
            180f32.to_radians(),
            0.0,
        ];
        let th = t(&[1f32.to_radians(), 359f32.to_radians(), 0.0, 0.0]);
        let d: Vec<f32> = wrap_distance(t(&p.map(f32::sin)), t(&p.map(f32::cos)), th)
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        let deg: Vec<f32> = d.iter().map(|x| x.to_degrees()).collect();
        assert!((deg[0] - 2.0).abs() < 1e-3, "{deg:?}");
        assert!((deg[1] - 2.0).abs() < 1e-3, "{deg:?}");
        assert!((deg[2] - 180.0).abs() < 1e-3, "{deg:?}");
        assert!(deg[3].abs() < 1e-3, "{deg:?}");
        assert!((wrap_deg(359f64.to_radians(), 1f64.to_radians()) - 2.0).abs() < 1e-9);
        assert!((wrap_deg(-1f64.to_radians(), 359f64.to_radians())).abs() < 1e-9);
    }

    #[test]
    fn bce_matches_the_closed_form() {
        let x = t(&[0.0, 2.0, -3.0]);
        let y = t(&[1.0, 0.0, 1.0]);
        let v: Vec<f32> = bce_with_logits(x, y, 2.0)
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        let sig = |x: f32| 1.0 / (1.0 + (-x).exp());
        let want = [
            -2.0 * sig(0.0).ln(),
            -(1.0 - sig(2.0)).ln(),
            -2.0 * sig(-3.0).ln(),
        ];
        for (a, b) in v.iter().zip(want) {
            assert!((a - b).abs() < 1e-5, "{v:?}");
        }
    }

    #[test]
    fn angle_loss_ignores_empty_clips_and_is_in_pixels() {
        let o = Output {
            sin: t(&[0.0, 0.0]),
            cos: t(&[1.0, -1.0]),
            far: t(&[0.0, 0.0]),
            presence: t(&[0.0, 0.0]),
            trunk_far: None,
            trunk_presence: None,
        };
        // Clip 0: person, truth 90° → error 90° = 360 px. Clip 1: empty (ignored).
        let l = losses(
            &o,
            t(&[PI / 2.0, 0.0]),
            t(&[1.0, 0.0]),
            t(&[-1.0, -1.0]),
            &LossConfig::default(),
            1.0,
        );
        let a: f32 = l.angle_px.into_scalar();
        assert!((a - 360.0).abs() < 1e-2, "{a}");
        let f: f32 = l.far.into_scalar();
        assert_eq!(f, 0.0);
    }

    #[test]
    fn the_trunks_near_far_adds_its_bce_at_the_near_far_weight() {
        // Clip 0 far (trunk says −2), clip 1 masked: the trunk's term is depth_w · BCE(−2, 1).
        let out = |trunk: Option<&[f32]>| Output {
            sin: t(&[0.0, 0.0]),
            cos: t(&[1.0, 1.0]),
            far: t(&[1.0, 0.0]),
            presence: t(&[0.5, 0.5]),
            trunk_far: trunk.map(t),
            trunk_presence: None,
        };
        let cfg = LossConfig {
            depth_w: 0.3,
            ..LossConfig::default()
        };
        let total = |o: &Output| -> f32 {
            let l = losses(
                o,
                t(&[0.0, 0.0]),
                t(&[1.0, 1.0]),
                t(&[1.0, -1.0]),
                &cfg,
                1.0,
            );
            l.total.into_scalar()
        };
        let got = total(&out(Some(&[-2.0, 9.0]))) - total(&out(None));
        let want = 0.3 * (1.0 + 2f32.exp()).ln();
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }
}
