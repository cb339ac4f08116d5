//! Fuzzes train's `load_run` and `load_weights` with mutated records and run files.

use crate::mutate::{Rng, chance, mutate_bytes, mutate_text};
use crate::report::{Calls, Res, err};
use crate::tokens::JSON_TOKENS;
use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};
use rand::RngExt;
use sneak_train::model::{ModelConfig, ModelKind, Net, NetSpec};
use std::path::Path;

struct Finite(Option<String>);
impl ModuleVisitor for Finite {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0.is_some() {
            return;
        }
        let data = param.val().into_data();
        if let Some((k, v)) = data.iter::<f32>().enumerate().find(|(_, v)| !v.is_finite()) {
            self.0 = Some(format!(
                "a parameter of shape {:?} holds {v} at {k}",
                data.shape()
            ));
        }
    }
}

fn check_net(net: &Net) -> Res {
    let mut f = Finite(None);
    net.visit(&mut f);
    match f.0 {
        Some(m) => Res::NonFinite(format!("loaded weights: {m}")),
        None => Res::Ok,
    }
}

fn small_spec(mics: usize, in_channels: usize) -> NetSpec {
    NetSpec::stft(
        ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        mics,
        in_channels,
    )
}

/// The base record (small, 2 mics, 2 channels, seed 1) and the run files around it.
pub(crate) struct CkptBase {
    pub(crate) record: Vec<u8>,
    pub(crate) config_json: String,
    pub(crate) net_json: String,
}

pub(crate) fn make_ckpt_base(tmp: &Path) -> CkptBase {
    let d = Device::flex();
    d.seed(1);
    let spec = small_spec(2, 2);
    let net = spec.init(&d);
    let p = tmp.join("base.bpk");
    net.into_record().save(&p).expect("save the base record");
    let record = std::fs::read(&p).expect("read the base record");
    let cfg = sneak_train::config::ExperimentConfig {
        model: spec.model.clone(),
        ..Default::default()
    };
    let meta = sneak_train::training::RunMeta {
        spec,
        features: sneak_train::features::FeatureKind::default(),
        pos_weight: 1.0,
        train_rooms: vec!["synth-00".into()],
        test_rooms: vec!["synth-01".into()],
    };
    CkptBase {
        record,
        config_json: serde_json::to_string_pretty(&cfg).expect("config json"),
        net_json: serde_json::to_string_pretty(&meta).expect("net json"),
    }
}

fn mutate_record(rng: &mut Rng, base: &[u8]) -> Vec<u8> {
    let mut b = base.to_vec();
    match rng.random_range(0..10) {
        0 => b.truncate(rng.random_range(0..b.len())),
        1 => b.clear(),
        2 => {
            b = (0..rng.random_range(1..4096))
                .map(|_| rng.random())
                .collect()
        }
        3..=5 => {
            // The header and tensor table live at the front.
            for _ in 0..rng.random_range(1..6) {
                let hi = 512.min(b.len());
                mutate_bytes(rng, &mut b, 0..hi);
            }
        }
        _ => {
            for _ in 0..rng.random_range(1..8) {
                let len = b.len();
                mutate_bytes(rng, &mut b, 0..len);
            }
        }
    }
    b
}

pub(crate) fn run_checkpoint(rng: &mut Rng, calls: &mut Calls, dir: &Path, base: &CkptBase) {
    let d = Device::flex();
    if chance(rng, 0.5) {
        let bytes = if chance(rng, 0.1) {
            base.record.clone()
        } else {
            mutate_record(rng, &base.record)
        };
        let spec = match rng.random_range(0..10) {
            0 => small_spec(4, 2),
            1 => small_spec(2, 1),
            2 => NetSpec::stft(
                ModelConfig {
                    kind: ModelKind::Small,
                    small_widths: vec![16, 16],
                    ..Default::default()
                },
                2,
                2,
            ),
            _ => small_spec(2, 2),
        };
        if calls.verbose {
            calls.desc = format!(
                "record of {} bytes (base {}), into {spec:?}",
                bytes.len(),
                base.record.len()
            );
            println!("{}", calls.desc);
        }
        let p = dir.join("model.bpk");
        if std::fs::write(&p, &bytes).is_err() {
            return;
        }
        calls.probe("sneak_train::training::load_weights", || {
            match sneak_train::training::load_weights(spec.init(&d), &p) {
                Ok(net) => check_net(&net),
                Err(e) => err(&e),
            }
        });
    } else {
        let mut config = base.config_json.clone().into_bytes();
        let mut net = base.net_json.clone().into_bytes();
        let mut record = base.record.clone();
        match rng.random_range(0..10) {
            0..=3 => net = mutate_text(rng, &base.net_json, ':', JSON_TOKENS),
            4..=6 => config = mutate_text(rng, &base.config_json, ':', JSON_TOKENS),
            7 => record = mutate_record(rng, &base.record),
            8 => {
                net = mutate_text(rng, &base.net_json, ':', JSON_TOKENS);
                config = mutate_text(rng, &base.config_json, ':', JSON_TOKENS);
            }
            _ => {}
        }
        let in_ckpt = chance(rng, 0.2);
        if calls.verbose {
            calls.desc = format!(
                "---- net.json ----\n{}\n---- config.json ----\n{}\n---- record {} bytes, in checkpoint/: {in_ckpt}",
                String::from_utf8_lossy(&net),
                String::from_utf8_lossy(&config),
                record.len()
            );
            println!("{}", calls.desc);
        }
        let _ = std::fs::write(dir.join("config.json"), &config);
        let _ = std::fs::write(dir.join("net.json"), &net);
        let w = if in_ckpt {
            let _ = std::fs::create_dir_all(dir.join("checkpoint"));
            dir.join("checkpoint").join("model.bpk")
        } else {
            dir.join("model.bpk")
        };
        let _ = std::fs::write(w, &record);
        calls.probe(
            "sneak_train::training::load_run",
            || match sneak_train::training::load_run(dir, &d) {
                Ok(run) => check_net(&run.net),
                Err(e) => err(&e),
            },
        );
    }
}
