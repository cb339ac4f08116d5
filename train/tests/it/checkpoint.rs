//! Checkpoint round trip: a saved `small` network loads back with identical outputs.

use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};
use sneak_train::model::{ModelConfig, ModelKind, NetSpec};
use sneak_train::training::load_weights;

#[test]
fn record_round_trip_gives_identical_outputs() {
    let d = Device::flex();
    let spec = NetSpec::stft(
        ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        2,
        2,
    );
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

/// Found by sneak-fuzz (checkpoint target): a corrupt net.json asking for a huge network
/// made `load_run` allocate 38 GB and abort the process; it is now an error naming the file.
#[test]
fn a_run_whose_net_json_asks_for_a_huge_network_is_refused_naming_the_file() {
    use sneak_train::training::{RunMeta, load_run};
    let d = Device::flex();
    let dir = tempfile::tempdir().unwrap();
    let mut spec = NetSpec::stft(
        ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        2,
        2,
    );
    spec.init(&d)
        .into_record()
        .save(dir.path().join("model.bpk"))
        .unwrap();
    let cfg = sneak_train::config::ExperimentConfig::default();
    std::fs::write(
        dir.path().join("config.json"),
        serde_json::to_string(&cfg).unwrap(),
    )
    .unwrap();
    spec.model.small_widths = vec![32, 48, 75_000_000];
    let meta = RunMeta {
        spec,
        features: Default::default(),
        pos_weight: 1.0,
        train_rooms: vec![],
        test_rooms: vec![],
    };
    std::fs::write(
        dir.path().join("net.json"),
        serde_json::to_string(&meta).unwrap(),
    )
    .unwrap();
    let e = load_run(dir.path(), &d).err().unwrap().to_string();
    assert!(
        e.contains("net.json") && e.contains("small_widths[2]") && e.contains("75000000"),
        "{e}"
    );
}

/// Found by sneak-fuzz (checkpoint target): a record with a flipped exponent bit loaded as a
/// network holding NaN weights; it is now an error naming the file and the parameter.
#[test]
fn a_record_holding_nan_is_refused_naming_the_parameter() {
    let d = Device::flex();
    let spec = NetSpec::stft(
        ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        2,
        2,
    );
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("model.bpk");
    spec.init(&d).into_record().save(&p).unwrap();
    let mut bytes = std::fs::read(&p).unwrap();
    // The tensors' data ends the file: make its last f32 a NaN.
    let at = (bytes.len() - 4) / 4 * 4;
    bytes[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    std::fs::write(&p, &bytes).unwrap();
    let e = load_weights(spec.init(&d), &p).err().unwrap().to_string();
    assert!(e.contains("model.bpk") && e.contains("holds NaN"), "{e}");
}
