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

/// Mean feature map of consecutive 1-s chunks `[0, n_chunks)` of a recording, each RMS-normalised
/// (the chunks in parallel).
pub fn profile_of_recording(a: &Audio, n_chunks: usize, feat: &Featurizer) -> Vec<f32> {
    let chunks: Vec<Vec<f32>> = (0..n_chunks.max(1))
        .into_par_iter()
        .map_init(Stft::new, |stft, i| chunk_features(a, i, feat, stft))
        .collect();
    mean_of(&chunks)
}

/// [`profile_of_recording`] on the calling thread (the same numbers).
pub fn profile_of_recording_serial(
    a: &Audio,
    n_chunks: usize,
    feat: &Featurizer,
    stft: &mut Stft,
) -> Vec<f32> {
    let chunks: Vec<Vec<f32>> = (0..n_chunks.max(1))
        .map(|i| chunk_features(a, i, feat, stft))
        .collect();
    mean_of(&chunks)
}

fn chunk_features(a: &Audio, i: usize, feat: &Featurizer, stft: &mut Stft) -> Vec<f32> {
    feat.compute(&a.window(i * CLIP_SAMPLES, CLIP_SAMPLES).channels, stft)
}

/// The chunks' mean, summed in chunk order.
fn mean_of(chunks: &[Vec<f32>]) -> Vec<f32> {
    let mut acc = vec![0.0; chunks[0].len()];
    for c in chunks {
        mean_into(&mut acc, c, chunks.len());
    }
    acc
}
