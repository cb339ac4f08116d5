//! Weight-space interpolation of two networks of one shape: θ = (1 − α)·θ_from + α·θ_to.
//!
//! WiSE-FT (Wortsman et al., "Robust fine-tuning of zero-shot models", CVPR 2022): a network
//! fine-tuned from a pretrained one stays in the pretrained weights' basin, and the average of
//! the two keeps much of what pretraining knew of other rooms while keeping most of what
//! fine-tuning learnt of the target; on data unlike either training set it often beats both
//! ends. `finetune.wise_alpha` applies it at the end of fine-tuning (docs/sim2real.md);
//! `sneak-train interpolate` between any two runs of one network.
//!
//! Every float the network holds is interpolated, BatchNorm's running statistics included (they
//! are visited as floats): the average of two runs' statistics is what the averaged weights see
//! to first order.

use super::Net;
pub use crate::error::InterpolateError;
use burn::module::{Module, ModuleMapper, ModuleVisitor, Param};
use burn::tensor::{Tensor, TensorData};

/// `(1 − alpha)·from + alpha·to`, tensor by tensor, on `to`'s device: alpha 0 gives `from`'s
/// weights, 1 gives `to`'s. The networks must have the same shape (the same [`NetSpec`]).
///
/// [`NetSpec`]: super::NetSpec
pub fn interpolate(from: &Net, to: Net, alpha: f64) -> Result<Net, InterpolateError> {
    if !(0.0..=1.0).contains(&alpha) {
        return Err(InterpolateError::Alpha(alpha));
    }
    let mut floats = Floats::default();
    from.visit(&mut floats);
    let mut mix = Mix {
        from: floats.tensors,
        next: 0,
        alpha: alpha as f32,
        path: Vec::new(),
        error: None,
    };
    let net = to.map(&mut mix);
    if let Some(e) = mix.error {
        return Err(e);
    }
    if mix.next != mix.from.len() {
        return Err(InterpolateError::Mismatch {
            path: "(end)".into(),
            detail: format!(
                "`to` holds {} float tensors, `from` {}",
                mix.next,
                mix.from.len()
            ),
        });
    }
    Ok(net)
}

/// Every float tensor of a network in visiting order, as host data.
#[derive(Default)]
struct Floats {
    tensors: Vec<TensorData>,
}

impl ModuleVisitor for Floats {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        self.tensors.push(param.val().into_data());
    }
}

/// Replaces each float tensor of `to` by its mix with `from`'s tensor at the same position.
struct Mix {
    from: Vec<TensorData>,
    next: usize,
    alpha: f32,
    path: Vec<String>,
    error: Option<InterpolateError>,
}

impl Mix {
    fn mismatch(&mut self, detail: String) {
        if self.error.is_none() {
            self.error = Some(InterpolateError::Mismatch {
                path: self.path.join("."),
                detail,
            });
        }
    }
}

impl ModuleMapper for Mix {
    fn enter_module(&mut self, name: &str, _container_type: &str) {
        self.path.push(name.to_string());
    }

    fn exit_module(&mut self, _name: &str, _container_type: &str) {
        self.path.pop();
    }

    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let k = self.next;
        self.next += 1;
        let Some(from) = self.from.get(k).cloned() else {
            self.mismatch(format!("`from` has only {} float tensors", self.from.len()));
            return param;
        };
        let a = self.alpha;
        let mut failed = None;
        let out = param.map(|to| {
            let shape = to.shape();
            if from.shape() != &shape {
                failed = Some(format!(
                    "shapes {:?} (from) and {:?} (to)",
                    from.shape(),
                    shape
                ));
                return to;
            }
            let device = to.device();
            let (Ok(x), Ok(y)) = (
                from.try_to_vec::<f32>(),
                to.clone().into_data().try_to_vec::<f32>(),
            ) else {
                failed = Some("not f32 tensors".into());
                return to;
            };
            let mixed: Vec<f32> = (x.iter().zip(&y))
                .map(|(x, y)| (1.0 - a) * x + a * y)
                .collect();
            Tensor::from_data(TensorData::new(mixed, shape), &device)
        });
        if let Some(d) = failed {
            self.mismatch(d);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::FeatureKind;
    use crate::model::{ModelConfig, ModelKind, NetSpec};
    use burn::tensor::Device;

    fn small(mics: usize, seed: u64) -> Net {
        let d = Device::flex();
        d.seed(seed);
        let kind = ModelKind::Small;
        let cfg = ModelConfig {
            kind,
            ..Default::default()
        };
        NetSpec::stft(cfg, mics, FeatureKind::Paper.channels()).init(&d)
    }

    fn floats(n: &Net) -> Vec<f32> {
        let mut f = Floats::default();
        n.visit(&mut f);
        (f.tensors.iter())
            .flat_map(|t| t.try_to_vec::<f32>().unwrap())
            .collect()
    }

    #[test]
    fn every_weight_is_the_convex_mix_and_the_ends_are_the_runs() {
        let (a, b) = (small(4, 1), small(4, 2));
        let (wa, wb) = (floats(&a), floats(&b));
        assert_eq!(wa.len(), wb.len());
        assert!(wa.iter().zip(&wb).filter(|(x, y)| x != y).count() > wa.len() / 2);
        let mixed = floats(&interpolate(&a, b.clone(), 0.25).unwrap());
        for ((x, y), m) in wa.iter().zip(&wb).zip(&mixed) {
            assert!((0.75 * x + 0.25 * y - m).abs() <= 1e-6 * (1.0 + x.abs() + y.abs()));
        }
        assert_eq!(floats(&interpolate(&a, b.clone(), 0.0).unwrap()), wa);
        assert_eq!(floats(&interpolate(&a, b, 1.0).unwrap()), wb);
    }

    #[test]
    fn different_networks_and_alphas_outside_the_unit_interval_are_refused() {
        let e = interpolate(&small(4, 1), small(3, 1), 0.5).unwrap_err();
        assert!(
            matches!(&e, InterpolateError::Mismatch { detail, .. } if detail.contains("shapes")),
            "{e}"
        );
        for a in [-0.1, 1.5, f64::NAN] {
            let e = interpolate(&small(4, 1), small(4, 2), a).unwrap_err();
            assert!(matches!(e, InterpolateError::Alpha(_)), "{a}: {e}");
        }
    }
}
