//! Mic geometry, for the GCC-PHAT / SRP-PHAT features and baselines and the layout's
//! symmetries: `sneak-format`'s layout schema ([`Layout`] = `LayoutFile`, [`Mic`] =
//! `LayoutMic`), the one definition of `meta/layout.json`.
//!
//! File format (JSON, or TOML with the same fields), positions in metres in the robot frame
//! (x forward, y left, z up; azimuth θ counter-clockwise from +x), mics in WAV channel order:
//!
//! ```json
//! { "name": "stretch-4", "mics": [ { "position": [0.1, 0.1, 1.0] }, { "position": [0.1, -0.1, 1.0] } ] }
//! ```
//!
//! `name`, and per mic `pattern`, `p` (omni weight of `p + (1 − p) cos θ`), `look_azimuth_deg`
//! and `look_elevation_deg` (as sneak-gen writes them; used to find the layout's symmetries,
//! [`crate::symmetry`]) are optional; other fields are ignored. Looked up by [`Layout::find`],
//! in order: the `--layout FILE` flag (`data.layout`), `DIR/meta/layout.json`,
//! `DIR/layout.json`, `DIR/layout.toml`. A run folder keeps its rig as `RUN/layout.json`.

pub use sneak_format::layout::{LayoutFile as Layout, LayoutMic as Mic};
