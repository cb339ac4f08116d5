//! Sliding-window inference over a multichannel recording: a 1-s window every `hop_s`
//! (0.25 s, the dataset's 4 Hz grid), printing θ, near/far and presence per window.
//!
//! Background profile: the mean feature map of the 1-s chunks of `--empty FILE` (an empty-room
//! recording, as `emptycond`), or else of the recording's own first (up to) 20 s.

use crate::audio;
use crate::data::{CLIP_SAMPLES, profile_of_recording};
use crate::error::{Error, Result};
use crate::features::Stft;
use burn::module::Module;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options.
#[derive(Clone, Debug)]
pub struct PredictOptions {
    /// Hop between windows, seconds.
    pub hop_s: f64,
    /// Empty-room recording for the background profile.
    pub empty: Option<PathBuf>,
    /// Windows per network call.
    pub batch: usize,
    /// Run the whole inference this many times (benchmark).
    pub repeat: usize,
}

impl Default for PredictOptions {
    fn default() -> Self {
        PredictOptions {
            hop_s: 0.25,
            empty: None,
            batch: 8,
            repeat: 1,
        }
    }
}

/// One window's prediction.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct WindowPrediction {
    /// Window start, seconds.
    pub start_s: f64,
    /// Azimuth, degrees in [0, 360), counter-clockwise from robot forward.
    pub theta_deg: f64,
    /// P(far), sigmoid of the near/far logit.
    pub far_prob: f64,
    /// P(person present).
    pub presence_prob: f64,
}

/// Predictions plus throughput.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PredictResult {
    /// Per window.
    pub windows: Vec<WindowPrediction>,
    /// Windows per second over all repeats (features + network), wall clock.
    pub windows_per_s: f64,
}

/// The logistic function of a head's logit, as a probability.
pub(crate) fn sigmoid(x: f32) -> f64 {
    1.0 / (1.0 + (-(x as f64)).exp())
}

/// Runs a saved run over `wav`.
pub fn predict_file(run: &Path, wav: &Path, opts: &PredictOptions) -> Result<PredictResult> {
    let device = crate::backend::device();
    let loaded = crate::run::load_run(run, &device)?;
    let net = loaded.net.valid();
    let feat = loaded.featurizer()?;
    let a = audio::read_wav(wav)?;
    if a.n_channels() != loaded.rig_mics() {
        return Err(Error::WavShape {
            path: wav.into(),
            what: format!(
                "{} channels, the run was trained on {} mics",
                a.n_channels(),
                loaded.rig_mics()
            ),
        });
    }
    let profile = match &opts.empty {
        Some(p) => {
            let e = audio::read_wav(p)?;
            if e.n_channels() != a.n_channels() {
                return Err(Error::WavShape {
                    path: p.clone(),
                    what: format!(
                        "{} channels, the recording has {}",
                        e.n_channels(),
                        a.n_channels()
                    ),
                });
            }
            profile_of_recording(&e, (e.len() / CLIP_SAMPLES).max(1), &feat)
        }
        None => profile_of_recording(&a, (a.len() / CLIP_SAMPLES).clamp(1, 20), &feat),
    };
    let hop = ((opts.hop_s * a.sample_rate as f64).round() as usize).max(1);
    let n_win = if a.len() <= CLIP_SAMPLES {
        1
    } else {
        1 + (a.len() - CLIP_SAMPLES) / hop
    };
    let shape = feat.shape();
    let tta = crate::featurizer::tta(&loaded.config.model, &feat, loaded.layout.as_ref());
    let t0 = Instant::now();
    let mut windows = Vec::new();
    for _ in 0..opts.repeat.max(1) {
        windows.clear();
        for start in (0..n_win).step_by(opts.batch.max(1)) {
            let idx: Vec<usize> = (start..(start + opts.batch.max(1)).min(n_win)).collect();
            let feats: Vec<Vec<f32>> = idx
                .par_iter()
                .map_init(Stft::new, |s, &w| {
                    feat.compute(&a.window(w * hop, CLIP_SAMPLES).channels, s)
                })
                .collect();
            let b = idx.len();
            let spec: Vec<f32> = feats.concat();
            let prof: Vec<f32> = (0..b).flat_map(|_| profile.iter().copied()).collect();
            let (th, far, pr) =
                crate::eval::forward_symmetrized(&net, &feat, &tta, spec, prof, shape, &device)?;
            for (k, &w) in idx.iter().enumerate() {
                windows.push(WindowPrediction {
                    start_s: (w * hop) as f64 / a.sample_rate as f64,
                    theta_deg: (th[k] as f64).to_degrees().rem_euclid(360.0),
                    far_prob: sigmoid(far[k]),
                    presence_prob: sigmoid(pr[k]),
                });
            }
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    Ok(PredictResult {
        windows_per_s: (n_win * opts.repeat.max(1)) as f64 / secs,
        windows,
    })
}
