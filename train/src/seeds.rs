//! The trainer's random streams, in the workspace's one seed scheme ([`sneak_seed`]): under the
//! run's `seed`, the order of each epoch, each training item's augmentation draws, the chance
//! baseline's guesses and the fixture dataset. Model initialisation is burn's, seeded by the
//! same `seed` (`device.seed` in the training loop).

use sneak_seed::Tag;

/// The shuffle of one epoch. Path `[epoch]`.
pub const EPOCH_ORDER: Tag = Tag::new("train/epoch-order");
/// One training item's augmentation seed (what [`data::aug_seed`](crate::data::aug_seed)
/// returns). Path `[epoch, clip]`.
pub const AUGMENT: Tag = Tag::new("train/augment");
/// Under an item's augmentation seed: whether and how empty-room audio is mixed in. Path `[]`.
pub const EMPTY_MIX: Tag = Tag::new("train/empty-mix");
/// Under an item's augmentation seed: which label-exact channel permutation is applied. Path `[]`.
pub const SYMMETRY: Tag = Tag::new("train/symmetry");
/// The uniform-guess baseline's draw for one clip. Path `[clip]`.
pub const CHANCE: Tag = Tag::new("train/chance");
/// The order of one fine-tuning epoch's rehearsal batches (pretraining clips). Path `[epoch]`.
pub const REHEARSAL: Tag = Tag::new("train/rehearsal");
/// The one empty-room excerpt a rehearsal clip is heard against. Path `[clip]`.
pub const BACKGROUND: Tag = Tag::new("train/rehearsal-background");
/// The synthetic fixture dataset (`sneak-train fixture`). Path `[]`.
pub const FIXTURE: Tag = Tag::new("train/fixture");

/// Every tag of this crate (checked for clashes across the workspace).
pub const TAGS: &[Tag] = &[
    EPOCH_ORDER,
    AUGMENT,
    EMPTY_MIX,
    SYMMETRY,
    CHANCE,
    FIXTURE,
    REHEARSAL,
    BACKGROUND,
];
