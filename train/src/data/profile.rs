//! Background profiles: the mean feature map of a recording's 1-s chunks.

use super::CLIP_SAMPLES;
use crate::audio::Audio;
use crate::features::Stft;
use crate::featurizer::Featurizer;
use rayon::prelude::*;

pub(super) fn mean_into(acc: &mut [f32], v: &[f32], n: usize) {
    let k = 1.0 / n as f32;
    for (a, b) in acc.iter_mut().zip(v) {
        *a += b * k;
    }
}

/// Mean feature map of consecutive 1-s chunks `[0, n_chunks)` of a recording, each RMS-normalised.
pub fn profile_of_recording(a: &Audio, n_chunks: usize, feat: &Featurizer) -> Vec<f32> {
    let n = n_chunks.max(1);
    let chunks: Vec<Vec<f32>> = (0..n)
        .into_par_iter()
        .map_init(Stft::new, |stft, i| {
            feat.compute(&a.window(i * CLIP_SAMPLES, CLIP_SAMPLES).channels, stft)
        })
        .collect();
    let mut acc = vec![0.0; chunks[0].len()];
    for c in &chunks {
        mean_into(&mut acc, c, n);
    }
    acc
}
