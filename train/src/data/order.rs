//! The data side of the training loop's random streams ([`crate::seeds`]): the order of each
//! epoch ([`epoch_order`]) and the per-item augmentation seed ([`aug_seed`]).

use crate::seeds::{AUGMENT, EPOCH_ORDER};
use rand::RngExt;

/// The order of one epoch: a Fisher–Yates shuffle drawn from the stream [`EPOCH_ORDER`] at
/// `[epoch]` when `shuffle`.
pub fn epoch_order(n: usize, seed: u64, epoch: usize, shuffle: bool) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    if shuffle {
        let mut rng = sneak_seed::rng(seed, EPOCH_ORDER, &[epoch as u64]);
        for i in (1..n).rev() {
            let j = rng.random_range(0..=i);
            v.swap(i, j);
        }
    }
    v
}

/// Per-item augmentation seed: the stream [`AUGMENT`] at `[epoch, clip index]`; the item's
/// draws ([`EMPTY_MIX`](crate::seeds::EMPTY_MIX), [`SYMMETRY`](crate::seeds::SYMMETRY)) are
/// sub-streams of it.
pub fn aug_seed(seed: u64, epoch: usize, index: usize) -> u64 {
    sneak_seed::derive(seed, AUGMENT, &[epoch as u64, index as u64])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shuffle_is_deterministic() {
        assert_eq!(epoch_order(50, 3, 1, true), epoch_order(50, 3, 1, true));
        assert_ne!(epoch_order(50, 3, 1, true), epoch_order(50, 3, 2, true));
        assert_eq!(epoch_order(5, 3, 1, false), vec![0, 1, 2, 3, 4]);
    }
}
