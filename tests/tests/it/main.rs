//! The workspace's end-to-end tests, one test binary (one link of burn and every crate).

/// Serialises the tests that train in this process. burn's flex backend keeps one random
/// generator per process (seeded by each run's `optim.seed`, drawn by dropout and shuffles):
/// two trainings on parallel test threads would interleave its draws, and a test that compares
/// two seeded runs would see different numbers by timing alone. Hold the guard while training.
pub(crate) fn one_training_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static TRAINING: std::sync::Mutex<()> = std::sync::Mutex::new(());
    TRAINING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

mod dataset;
mod dependency_graph;
mod direction_cues;
mod layout_symmetries;
mod module_graph;
mod realism;
mod seed_scheme;
mod shipped_configs;
mod streaming;
mod train_on_generated;
mod transfer;
