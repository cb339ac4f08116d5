//! sneak-scenes' integration tests, one test binary (one link of the crate and its dependencies).

mod scene_props;
mod scenes;
