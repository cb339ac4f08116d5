//! burn's wgpu backend computes what flex computes: a few seeded Adam steps of `compact` and of
//! a reduced `paper` network give the same losses and, after them, the same predictions on both
//! backends within a stated tolerance; and `sneak-train --device wgpu pretrain` trains and
//! evaluates end to end, agreeing with `--device cpu` on the held-out room.
//!
//! Built only with the crate feature `wgpu`. It needs a Vulkan driver: on a machine without a
//! GPU, Mesa's software one (lavapipe; Debian's `mesa-vulkan-drivers`), which `.ci/run`
//! installs and runs this file with as its own step:
//! `cargo test --release --workspace --features sneak-train/wgpu --test it wgpu::`.

use crate::sneak_train;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, Tensor, TensorData};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sneak_train::backend::{self, Backend};
use sneak_train::config::LossConfig;
use sneak_train::loss;
use sneak_train::model::{ModelConfig, ModelKind, Net, NetSpec};

/// Relative tolerance of the first loss (a forward pass from the same weights). f32 sums run in
/// another order on the GPU (tiled reductions, fused multiply-adds): a few ulps per operation.
const RTOL_FORWARD: f32 = 1e-4;
/// Relative tolerance after training steps. Adam's first steps move each weight by about ±lr
/// whatever its gradient's size, so a gradient within rounding of zero may step either way on
/// the two backends, and BatchNorm over a batch of 2 magnifies that: measured on lavapipe,
/// 0.44 % on the reduced paper network's third loss, 2·10⁻⁷ on compact's. A wrong kernel (a
/// transposed weight, a missing bias, a broken reduction or gradient) is off by tens of %.
const RTOL_TRAINED: f32 = 2e-2;
/// Absolute floor of the tolerances, for values near zero.
const ATOL: f32 = 1e-4;

fn wgpu() -> Device {
    backend::open(Backend::Wgpu)
        .unwrap_or_else(|e| panic!("{e} (install a Vulkan driver, e.g. mesa-vulkan-drivers)"))
        .device
}

fn close(what: &str, cpu: &[f32], gpu: &[f32], rtol: f32) {
    assert_eq!(cpu.len(), gpu.len(), "{what}: lengths");
    for (i, (c, g)) in cpu.iter().zip(gpu).enumerate() {
        assert!(
            g.is_finite() && (c - g).abs() <= ATOL + rtol * c.abs(),
            "{what}[{i}]: flex {c} against wgpu {g} (tolerance {ATOL} + {rtol}·|flex|)"
        );
    }
}

fn floats(rng: &mut ChaCha8Rng, dims: &[usize]) -> TensorData {
    let n = dims.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.random_range(-1.0f32..1.0)).collect();
    TensorData::new(v, dims.to_vec())
}

fn values(t: Tensor<1>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap()
}

/// One batch on `device`: inputs, empty-room profiles, angles, person and far flags.
struct Batch {
    x: TensorData,
    e: TensorData,
    theta: Vec<f32>,
    far: Vec<f32>,
}

impl Batch {
    fn new(seed: u64, spec: &NetSpec, batch: usize) -> Batch {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let dims = [batch, spec.mics, spec.in_channels, spec.bins, spec.frames];
        Batch {
            x: floats(&mut rng, &dims),
            e: floats(&mut rng, &dims),
            theta: (0..batch).map(|_| rng.random_range(0.0..6.28)).collect(),
            far: (0..batch).map(|i| (i % 2) as f32).collect(),
        }
    }
}

/// `steps` Adam steps from `net` on `device`, all on one batch of 2: the total loss before
/// each, then the validation-mode (sin, cos, far, presence) on a fresh batch.
fn run(net: Net, device: &Device, spec: &NetSpec, lr: f64, steps: usize) -> (Vec<f32>, Vec<f32>) {
    let mut net = net;
    let mut optim = AdamConfig::new().init();
    let cfg = LossConfig::default();
    let batch = 2;
    let mut totals = Vec::new();
    for _ in 0..steps {
        let b = Batch::new(100, spec, batch);
        let x = Tensor::<5>::from_data(b.x, device);
        let e = Tensor::<5>::from_data(b.e, device);
        let th = Tensor::<1>::from_floats(b.theta.as_slice(), device);
        let far = Tensor::<1>::from_floats(b.far.as_slice(), device);
        let person = Tensor::<1>::ones([batch], device);
        let out = net.forward(x, e);
        let l = loss::losses(&out, th, person, far, &cfg, 1.0);
        totals.extend(values(l.total.clone()));
        let g = GradientsParams::from_grads(l.total.backward(), &net);
        net = optim.step(lr, net, g);
    }
    let plain = device.clone().without_autodiff();
    let b = Batch::new(7, spec, batch);
    let out = net.valid().forward(
        Tensor::<5>::from_data(b.x, &plain),
        Tensor::<5>::from_data(b.e, &plain),
    );
    let mut pred = Vec::new();
    for t in [out.sin, out.cos, out.far, out.presence] {
        pred.extend(values(t));
    }
    (totals, pred)
}

/// `lr` small enough that one batch's steps stay smooth (see [`RTOL_TRAINED`]).
fn same_steps_on_both(spec: NetSpec, lr: f64) {
    let cpu = Device::flex().autodiff();
    let gpu = wgpu().autodiff();
    cpu.seed(1);
    let net = spec.init(&cpu);
    let on_gpu = sneak_train::run::to_device(net.clone(), &spec, &gpu).unwrap();
    let (loss_c, pred_c) = run(net, &cpu, &spec, lr, 3);
    let (loss_g, pred_g) = run(on_gpu, &gpu, &spec, lr, 3);
    let name = format!("{:?}", spec.model.kind);
    eprintln!("{name}: losses flex {loss_c:?} wgpu {loss_g:?}");
    close(
        &format!("{name} first loss"),
        &loss_c[..1],
        &loss_g[..1],
        RTOL_FORWARD,
    );
    close(
        &format!("{name} loss per step"),
        &loss_c,
        &loss_g,
        RTOL_TRAINED,
    );
    close(
        &format!("{name} predictions"),
        &pred_c,
        &pred_g,
        RTOL_TRAINED,
    );
    // Every step sees the same batch, so its loss falls: the equality is that of a network
    // that learns, not of two untrained copies.
    assert!(
        loss_c[2] < (1.0 - 2.0 * RTOL_TRAINED) * loss_c[0],
        "{name}: the loss did not fall over 3 steps: {loss_c:?}"
    );
}

#[test]
fn compact_steps_on_wgpu_equal_flex() {
    same_steps_on_both(
        NetSpec {
            model: ModelConfig {
                kind: ModelKind::Compact,
                compact_width: 64,
                dropout: 0.0, // dropout masks come from each backend's own generator
                ..Default::default()
            },
            mics: 7, // pairs of 4 mics, then a clip-level distance row
            in_channels: 1,
            bins: 33,  // lags
            frames: 8, // segments
            distance_rows: 1,
        },
        1e-3,
    );
}

#[test]
fn reduced_paper_steps_on_wgpu_equal_flex() {
    same_steps_on_both(
        NetSpec {
            model: ModelConfig {
                kind: ModelKind::Paper,
                spec_feat_nc: 16,
                aspp_width: 8,
                ..Default::default()
            },
            mics: 4,
            in_channels: 2,
            bins: 64,
            frames: 96,
            distance_rows: 0,
        },
        1e-4,
    );
}

fn eval_mae(run: &std::path::Path) -> f64 {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("eval.json")).unwrap()).unwrap();
    v["overall"]["mae_deg"].as_f64().unwrap()
}

#[test]
fn pretrain_with_device_wgpu_trains_and_evaluates_like_cpu() {
    let tmp = tempfile::tempdir().unwrap();
    let data = tmp.path().join("data");
    let d = data.to_str().unwrap();
    sneak_train(&[
        "fixture",
        "--out",
        d,
        "--per-bucket",
        "2",
        "--empty-per-robot",
        "2",
    ]);
    let info = sneak_train(&["--device", "wgpu", "info", "--model", "small"]);
    assert!(info.contains("device: wgpu: wgpu on"), "{info}");
    let mut maes = Vec::new();
    for device in ["cpu", "wgpu"] {
        let out = tmp.path().join(device);
        sneak_train(&[
            "--device",
            device,
            "pretrain",
            "--data",
            d,
            "--test-room",
            "room-c",
            "--model",
            "small",
            "--features",
            "logmag-ipd",
            "--epochs",
            "2",
            "--batch",
            "4",
            "--lr",
            "1e-3",
            "--subsample",
            "1",
            "--no-epoch-eval",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        maes.push(eval_mae(&out));
    }
    eprintln!("held-out MAE: cpu {:.3}°, wgpu {:.3}°", maes[0], maes[1]);
    assert!(
        (maes[0] - maes[1]).abs() <= 0.5,
        "cpu {} vs wgpu {}",
        maes[0],
        maes[1]
    );
}
