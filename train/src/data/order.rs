//! The training loop's seed scheme for data: the order of each epoch ([`epoch_order`]) and the
//! per-item augmentation seed ([`aug_seed`]).

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The order of one epoch: a ChaCha8 shuffle seeded by (seed, epoch) when `shuffle`.
pub fn epoch_order(n: usize, seed: u64, epoch: usize, shuffle: bool) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    if shuffle {
        let mut rng =
            ChaCha8Rng::seed_from_u64(seed ^ (epoch as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        for i in (1..n).rev() {
            let j = rng.random_range(0..=i);
            v.swap(i, j);
        }
    }
    v
}

/// Per-item augmentation seed: a mix of (seed, epoch, clip index).
pub fn aug_seed(seed: u64, epoch: usize, index: usize) -> u64 {
    let mut x = seed
        ^ 0xD1B5_4A32_D192_ED03u64.wrapping_mul(epoch as u64 + 1)
        ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^ (x >> 29)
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
