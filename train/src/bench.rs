//! Throughput benchmark on random inputs of the real shape (as `bench/torch_paper_bench.py`):
//! training samples/s (Adam step, the original's losses) and batch-1 inference windows/s.

use crate::config::LossConfig;
use crate::data::CLIP_SAMPLES;
use crate::error::Result;
use crate::features::Stft;
use crate::featurizer::Featurizer;
use crate::loss;
use crate::model::{ModelConfig, ModelKind, NetSpec};
use burn::module::Module;
use burn::optim::decay::WeightDecayConfig;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Distribution, Tensor};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Benchmark figures.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchResult {
    /// Model.
    pub model: ModelKind,
    /// Mics.
    pub mics: usize,
    /// Training batch.
    pub batch: usize,
    /// Parameters.
    pub params: usize,
    /// Median seconds per training step.
    pub train_step_s: f64,
    /// Median seconds of its forward pass and losses.
    #[serde(default)]
    pub forward_s: f64,
    /// Median seconds of its backward pass (every weight's and input's gradient).
    #[serde(default)]
    pub backward_s: f64,
    /// Median seconds of its Adam update.
    #[serde(default)]
    pub optimizer_s: f64,
    /// Training samples per second.
    pub train_samples_per_s: f64,
    /// Median milliseconds per batch-1 forward pass.
    pub infer_ms: f64,
    /// Inference windows per second (network only).
    pub infer_windows_per_s: f64,
    /// Milliseconds to compute one clip's features (all mics, one thread).
    pub features_ms: f64,
    /// Rayon threads.
    pub threads: usize,
    /// The backend the network ran on (`cpu`, `wgpu`, `cuda`; features always on the CPU).
    #[serde(default)]
    pub device: String,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Times `steps` training steps (after one warm-up) at `batch`, and 3 batch-1 forwards, of the
/// network `model` over `featurizer`'s maps, on the selected device ([`crate::backend`]).
pub fn bench(
    model: ModelConfig,
    featurizer: &Featurizer,
    batch: usize,
    steps: usize,
) -> Result<BenchResult> {
    let kind = model.kind;
    let shape = featurizer.shape();
    let mics = featurizer.mics();
    let spec = NetSpec::for_featurizer(model, featurizer);
    spec.validate()?;
    let device = crate::backend::train_device();
    device.seed(0);
    let mut net = spec.init(&device);
    let params = crate::model::trainable_params(&net);
    let mut optim = AdamConfig::new()
        .with_weight_decay(Some(WeightDecayConfig::new(1e-3)))
        .init();
    let dims = |b: usize| [b, shape.mics, shape.channels, shape.bins, shape.frames];
    let cfg = LossConfig::default();
    // Each phase ends in a device sync, so a GPU's queued kernels count where they belong.
    let sync = crate::backend::sync;
    let mut phases: [Vec<f64>; 3] = Default::default();
    for i in 0..=steps.max(1) {
        let x = Tensor::<5>::random(dims(batch), Distribution::Normal(0.0, 1.0), &device);
        let e = Tensor::<5>::random(dims(batch), Distribution::Normal(0.0, 1.0), &device);
        let th = Tensor::<1>::random(
            [batch],
            Distribution::Uniform(0.0, std::f64::consts::TAU),
            &device,
        );
        let ones = Tensor::<1>::ones([batch], &device);
        sync(&device)?;
        let t0 = Instant::now();
        let out = net.forward(x, e);
        let l = loss::losses(&out, th, ones.clone(), ones, &cfg, 1.0);
        sync(&device)?;
        let t1 = Instant::now();
        let g = GradientsParams::from_grads(l.total.backward(), &net);
        sync(&device)?;
        let t2 = Instant::now();
        net = optim.step(1e-4, net, g);
        let _: f32 = l.angle_px.into_scalar();
        sync(&device)?;
        if i > 0 {
            let t3 = Instant::now();
            for (v, d) in phases.iter_mut().zip([t1 - t0, t2 - t1, t3 - t2]) {
                v.push(d.as_secs_f64());
            }
        }
    }
    let times: Vec<f64> = (0..phases[0].len())
        .map(|i| phases.iter().map(|p| p[i]).sum())
        .collect();
    let [forward_s, backward_s, optimizer_s] = phases.map(median);
    let train_step_s = median(times);
    let plain = crate::backend::device();
    let inet = net.valid();
    let mut it = Vec::new();
    for i in 0..4 {
        let x = Tensor::<5>::random(dims(1), Distribution::Normal(0.0, 1.0), &plain);
        let t0 = Instant::now();
        let o = inet.forward(x.clone(), x);
        let _: Vec<f32> = o
            .presence
            .into_data()
            .try_to_vec::<f32>()
            .unwrap_or_default();
        if i > 0 {
            it.push(t0.elapsed().as_secs_f64());
        }
    }
    let infer = median(it);
    let audio: Vec<Vec<f32>> = (0..mics)
        .map(|m| {
            (0..CLIP_SAMPLES)
                .map(|i| ((i * (m + 3)) % 97) as f32 / 97.0 - 0.5)
                .collect()
        })
        .collect();
    let mut stft = Stft::new();
    let t0 = Instant::now();
    for _ in 0..5 {
        let _ = featurizer.compute(&audio, &mut stft);
    }
    let features_ms = t0.elapsed().as_secs_f64() * 1000.0 / 5.0;
    Ok(BenchResult {
        model: kind,
        mics,
        batch,
        params,
        train_step_s,
        forward_s,
        backward_s,
        optimizer_s,
        train_samples_per_s: batch as f64 / train_step_s,
        infer_ms: infer * 1000.0,
        infer_windows_per_s: 1.0 / infer,
        features_ms,
        threads: rayon::current_num_threads(),
        device: crate::backend::selected().name().to_string(),
    })
}
