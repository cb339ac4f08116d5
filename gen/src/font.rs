//! The one font every plot uses, embedded so PNGs render identically without system fonts.

use std::sync::Once;

/// DejaVu Sans (see `assets/fonts/README.md` for its origin and licence).
static DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../assets/fonts/DejaVuSans.ttf"
));

/// Registers the embedded font as plotters' `sans-serif` (idempotent, thread-safe).
pub fn register() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType file, so registration cannot fail; a failure would
        // only mean text renders blank, never a panic.
        let _ = plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            DEJAVU_SANS,
        );
    });
}
