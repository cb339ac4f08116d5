//! [`HostBatch`]: clips of a set assembled into one batch in host memory ([`make_batch`]).

use super::{ClipSet, Item};
use crate::error::Result;
use crate::features::{FeatureShape, Stft};
use rayon::prelude::*;

/// A batch in host memory: `[B][mic][ch][bin][frame]` features and profiles plus labels.
#[derive(Clone, Debug)]
pub struct HostBatch {
    /// Batch size.
    pub b: usize,
    /// Per-item feature shape.
    pub shape: FeatureShape,
    /// Features, `b · shape.len()` floats.
    pub spec: Vec<f32>,
    /// Profiles, same layout.
    pub profile: Vec<f32>,
    /// Angle targets, radians.
    pub theta: Vec<f32>,
    /// Presence targets (0/1).
    pub person: Vec<f32>,
    /// Near/far targets (1 far, 0 near, −1 masked).
    pub far: Vec<f32>,
    /// Clip indices into the set.
    pub index: Vec<usize>,
}

/// Assembles clips `idx` of `set` into a batch, items prepared in parallel (rayon).
pub fn make_batch(set: &ClipSet, idx: &[usize], aug_seeds: Option<&[u64]>) -> Result<HostBatch> {
    let items: Vec<Item> = idx
        .par_iter()
        .enumerate()
        .map_init(Stft::new, |stft, (k, &i)| {
            set.item(i, aug_seeds.map(|s| s[k]), stft)
        })
        .collect::<Result<Vec<_>>>()?;
    let n = set.shape.len();
    let mut spec = Vec::with_capacity(n * idx.len());
    let mut profile = Vec::with_capacity(n * idx.len());
    for it in &items {
        spec.extend_from_slice(&it.spec);
        profile.extend_from_slice(&it.profile);
    }
    let c = |i: usize| &set.clips[i];
    Ok(HostBatch {
        b: idx.len(),
        shape: set.shape,
        spec,
        profile,
        theta: items.iter().map(|it| it.theta).collect(),
        person: idx
            .iter()
            .map(|&i| if c(i).person { 1.0 } else { 0.0 })
            .collect(),
        far: idx.iter().map(|&i| c(i).far).collect(),
        index: idx.to_vec(),
    })
}
