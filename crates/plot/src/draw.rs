//! What every drawing shares: the embedded font and the result type.

/// DejaVu Sans (see `assets/fonts/README.md` for its origin and licence).
static DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fonts/DejaVuSans.ttf"
));

/// Registers the embedded font as plotters' `sans-serif` once per process (thread-safe).
/// [`write_png`](crate::write_png) and [`render_rgb`](crate::render_rgb) call it; call it yourself before drawing elsewhere.
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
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

/// What drawing functions return: plotters' errors boxed (their types differ per backend).
pub type DrawResult<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;
