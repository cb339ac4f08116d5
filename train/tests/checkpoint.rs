//! Checkpoint round trip: a saved `small` network loads back with identical outputs.

use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};
use sneak_train::model::{ModelConfig, ModelKind, NetSpec};
use sneak_train::training::load_weights;

#[test]
fn record_round_trip_gives_identical_outputs() {
    let d = Device::flex();
    let spec = NetSpec {
        model: ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        mics: 2,
        in_channels: 2,
    };
    d.seed(1);
    let a = spec.init(&d);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.bpk");
    a.clone().into_record().save(&p).unwrap();
    d.seed(2);
    let b = load_weights(spec.init(&d), &p).unwrap();
    let x = Tensor::<5>::random([2, 2, 2, 257, 345], Distribution::Normal(0.0, 1.0), &d);
    let oa = a.valid().forward(x.clone(), x.clone());
    let ob = b.valid().forward(x.clone(), x);
    let va: Vec<f32> = oa.presence.into_data().try_to_vec::<f32>().unwrap();
    let vb: Vec<f32> = ob.presence.into_data().try_to_vec::<f32>().unwrap();
    assert_eq!(va, vb);
    // A missing file is an error naming it, not a panic.
    let e = load_weights(spec.init(&d), &dir.path().join("none.bpk"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("none.bpk"), "{e}");
}
