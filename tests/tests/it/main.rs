//! The workspace's end-to-end tests, one test binary (one link of burn and every crate).

mod dataset;
mod dependency_graph;
mod direction_cues;
mod layout_symmetries;
mod module_graph;
mod realism;
mod seed_scheme;
mod streaming;
mod train_on_generated;
mod transfer;
