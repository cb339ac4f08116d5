//! [`Loader`]: batches prepared on a background thread while the caller trains.

use super::{ClipSet, HostBatch, aug_seed, make_batch};
use crate::error::Result;
use std::sync::Arc;

/// A background loader: batches are prepared on another thread (items in parallel with rayon)
/// while the caller trains; two batches are kept in flight.
pub struct Loader {
    rx: Option<std::sync::mpsc::Receiver<Result<HostBatch>>>,
    handle: Option<std::thread::JoinHandle<()>>,
    /// Number of batches this loader yields.
    pub n_batches: usize,
}

impl Loader {
    /// Batches of `batch` clips in `order`; `drop_last` drops a partial tail (the original's
    /// `drop_last=True`). `augment` = Some((seed, epoch)) enables augmentation.
    pub fn new(
        set: Arc<ClipSet>,
        order: Vec<usize>,
        batch: usize,
        drop_last: bool,
        augment: Option<(u64, usize)>,
        max_batches: Option<usize>,
    ) -> Loader {
        let mut chunks: Vec<Vec<usize>> =
            order.chunks(batch.max(1)).map(<[usize]>::to_vec).collect();
        if drop_last && chunks.last().is_some_and(|c| c.len() < batch) {
            chunks.pop();
        }
        if let Some(m) = max_batches {
            chunks.truncate(m);
        }
        let n_batches = chunks.len();
        let (tx, rx) = std::sync::mpsc::sync_channel(2);
        let handle = std::thread::spawn(move || {
            for idx in chunks {
                let seeds: Option<Vec<u64>> =
                    augment.map(|(s, e)| idx.iter().map(|&i| aug_seed(s, e, i)).collect());
                let b = make_batch(&set, &idx, seeds.as_deref());
                if tx.send(b).is_err() {
                    return;
                }
            }
        });
        Loader {
            rx: Some(rx),
            handle: Some(handle),
            n_batches,
        }
    }
}

impl Iterator for Loader {
    type Item = Result<HostBatch>;
    fn next(&mut self) -> Option<Self::Item> {
        self.rx.as_ref()?.recv().ok()
    }
}

impl Drop for Loader {
    fn drop(&mut self) {
        // Dropping the receiver makes the producer's next send fail, so it exits.
        drop(self.rx.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
