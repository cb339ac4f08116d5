//! What every sneak-gen PNG shares: the embedded font (so PNGs render identically without
//! system fonts), the text sizes and colours, and the atomic PNG writer. sneak-train's
//! `plot` module draws with the same font, sizes and palette.

use crate::error::{GenError, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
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

// Sizes are even: plotters 0.3.7 places each glyph at `trunc(size / 2 + top)`, which for an
// odd size rounds glyphs above and below the half-size line in opposite directions, so dots
// and commas float a pixel off the baseline.

/// Font size of panel titles (px).
pub const TITLE_PX: u32 = 20;
/// Font size of axis descriptions, tick labels and legends (px).
pub const LABEL_PX: u32 = 14;
/// Series colours, in order (Tableau 10).
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// What drawing functions return: plotters' errors boxed.
pub type DrawResult<T = ()> = std::result::Result<T, Box<dyn std::error::Error>>;

/// Draws a `size` PNG with `draw` into `.{name}.partial.png` beside `path` (creating the
/// folder), then renames it to `path`: `path` appears only complete, and a failed drawing
/// leaves no file behind. Errors name `path`.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> Result<()> {
    register();
    let name = path
        .file_name()
        .map_or_else(|| "plot.png".into(), |n| n.to_string_lossy().into_owned());
    // The temporary name keeps the .png extension: the bitmap encoder picks the format by it.
    let tmp: PathBuf = path.with_file_name(format!(".{name}.partial.png"));
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| GenError::io(parent, e))?;
    }
    let drawn = {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        draw(&root).and_then(|()| Ok(root.present()?))
    };
    if let Err(e) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(GenError::Invalid(format!("plot {}: {e}", path.display())));
    }
    std::fs::rename(&tmp, path).map_err(|e| GenError::io(path, e))
}
