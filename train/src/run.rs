//! The run folder on disk, read and written by training, evaluation and prediction alike.
//!
//! A run folder holds `config.json` (the [`ExperimentConfig`]), `net.json` ([`RunMeta`]: what
//! rebuilds the network), `layout.json` (the rig, when the features use one), `model.bpk` (final
//! weights; `checkpoint/` while training, see [`crate::training`]), `metrics.csv`, `curves.png`,
//! `eval.json`, `eval.md` and `summary.json`. [`load_run`] reads one back; the JSON and record
//! writers here replace files atomically (temporary name, then rename).

use crate::config::ExperimentConfig;
use crate::error::{Error, Result};
use crate::features::FeatureKind;
use crate::json::read_json;
use crate::model::{Net, NetSpec};
use burn::module::Module;
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What `net.json` records.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunMeta {
    /// Network shape.
    pub spec: NetSpec,
    /// Feature set.
    pub features: FeatureKind,
    /// Presence pos_weight used in training.
    pub pos_weight: f32,
    /// Training rooms.
    pub train_rooms: Vec<String>,
    /// Held-out rooms.
    pub test_rooms: Vec<String>,
}

/// A run loaded back: config, network spec and weights.
pub struct LoadedRun {
    /// The run's config.
    pub config: ExperimentConfig,
    /// The network spec.
    pub spec: NetSpec,
    /// The network with its final (or last checkpoint) weights.
    pub net: Net,
    /// Presence pos_weight used in training.
    pub pos_weight: f32,
    /// The mic layout the run was trained for (`RUN/layout.json`), if it used one.
    pub layout: Option<crate::layout::Layout>,
}

impl LoadedRun {
    /// Mics of the recordings the run reads: the layout's for `gcc-phat` (whose network sees
    /// pairs), else the network's mic count.
    pub fn rig_mics(&self) -> usize {
        match (&self.layout, self.config.features.kind) {
            (Some(l), FeatureKind::GccPhat | FeatureKind::SrpPhat) => l.mics.len(),
            _ => self.spec.mics,
        }
    }

    /// The run's features, bound to its own layout.
    pub fn featurizer(&self) -> Result<crate::featurizer::Featurizer> {
        crate::featurizer::Featurizer::new(
            &self.config.features,
            self.rig_mics(),
            self.layout.as_ref(),
        )
    }
}

/// Saves `net`'s record to `p` atomically (`p.bpk.tmp`, then rename).
pub(crate) fn save_net(net: &Net, p: &Path) -> Result<()> {
    let tmp = p.with_extension("bpk.tmp");
    net.clone()
        .into_record()
        .save(&tmp)
        .map_err(|e| Error::Record {
            path: tmp.clone(),
            msg: format!("{e:?}"),
        })?;
    std::fs::rename(&tmp, p).map_err(Error::io(p))
}

/// `net`'s weights on `device`: a network of `spec` built there (lazily, so nothing is drawn on
/// it) takes `net`'s record. Unlike `Module::fork`, weights not drawn yet are drawn where `net`
/// is, not on `device`.
pub fn to_device(net: Net, spec: &NetSpec, device: &Device) -> Result<Net> {
    spec.init(device)
        .try_load_record(net.into_record())
        .map_err(|e| Error::Record {
            path: "(network copied to the device)".into(),
            msg: format!("{e:?}"),
        })
}

/// Loads weights into `net` from a `.bpk` record. A record holding a NaN or infinite value
/// (a corrupt file: one flipped bit in an exponent is enough) is an error naming the
/// parameter, never a network that predicts NaN.
pub fn load_weights(net: Net, p: &Path) -> Result<Net> {
    let net = net.try_load_file(p).map_err(|e| Error::Record {
        path: p.into(),
        msg: format!("{e:?}"),
    })?;
    if let Some((param, index, value)) = first_non_finite_param(&net) {
        return Err(Error::Record {
            path: p.into(),
            msg: format!(
                "parameter `{param}` holds {value} at element {index}: the file is corrupt"
            ),
        });
    }
    Ok(net)
}

/// The first NaN/inf float in `net`'s parameters and buffers: (module path, index, value).
fn first_non_finite_param(net: &Net) -> Option<(String, usize, f32)> {
    struct V {
        stack: Vec<String>,
        found: Option<(String, usize, f32)>,
    }
    impl burn::module::ModuleVisitor for V {
        fn enter_module(&mut self, name: &str, _container_type: &str) {
            self.stack.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.stack.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            if self.found.is_some() {
                return;
            }
            let data = param.val().into_data();
            if let Some((i, v)) = data.iter::<f32>().enumerate().find(|(_, v)| !v.is_finite()) {
                self.found = Some((self.stack.join("."), i, v));
            }
        }
    }
    let mut v = V {
        stack: Vec::new(),
        found: None,
    };
    net.visit(&mut v);
    v.found
}

/// Loads a run: `config.json`, `net.json`, and `model.bpk` (else `checkpoint/model.bpk`).
pub fn load_run(dir: &Path, device: &Device) -> Result<LoadedRun> {
    let config: ExperimentConfig = read_json(&dir.join("config.json"))?;
    let meta: RunMeta = read_json(&dir.join("net.json"))?;
    // A corrupt net.json can ask for any size: check it before allocating the network.
    meta.spec.validate().map_err(|e| Error::Config {
        path: dir.join("net.json"),
        msg: format!("spec: {e}"),
    })?;
    let net = load_weights(meta.spec.init(device), &weights_path(dir))?;
    let lp = dir.join("layout.json");
    let layout = if lp.is_file() {
        Some(crate::layout::Layout::load(&lp)?)
    } else {
        None
    };
    Ok(LoadedRun {
        config,
        spec: meta.spec,
        net,
        pos_weight: meta.pos_weight,
        layout,
    })
}

/// The weights of a run folder: `model.bpk`, else (a run still training or killed)
/// `checkpoint/model.bpk`.
pub(crate) fn weights_path(dir: &Path) -> PathBuf {
    let w = dir.join("model.bpk");
    if w.is_file() {
        w
    } else {
        dir.join("checkpoint").join("model.bpk")
    }
}
