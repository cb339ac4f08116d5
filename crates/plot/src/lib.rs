//! What every sneak PNG shares, so that the generator's and the trainer's figures look alike:
//! the embedded DejaVu Sans (no system fonts, identical pixels everywhere), the text sizes, the
//! palette, the legend box, and [`write_png`], which writes a figure atomically.
//!
//! A leaf crate (plotters only): `sneak-gen` and `sneak-train` both use it without linking
//! each other.
//!
//! ```
//! use plotters::prelude::*;
//! let dir = tempfile::tempdir().unwrap();
//! let path = dir.path().join("hello.png");
//! sneak_plot::write_png(&path, (200, 60), |root| {
//!     root.fill(&WHITE)?;
//!     root.draw(&Text::new("hello", (10, 20), ("sans-serif", sneak_plot::TITLE_PX)))?;
//!     Ok(())
//! })
//! .unwrap();
//! assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));
//! ```
#![deny(missing_docs)]

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

mod draw;
mod pixels;
pub use draw::{DrawResult, register_font};
pub use pixels::{dark_pixels, render_rgb};

// Sizes are even: plotters 0.3.7 places each glyph at `trunc(size / 2 + top)`, which for an
// odd size rounds glyphs above and below the half-size line in opposite directions, so dots
// and commas float a pixel off the baseline.

/// Font size of panel titles (px).
pub const TITLE_PX: u32 = 20;
/// Font size of axis descriptions, tick labels and legends (px).
pub const LABEL_PX: u32 = 14;
/// Series colours, in order (Tableau 10: distinguishable, also in greyscale print).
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
/// Reference lines (chance, uniform): dashed in this grey.
pub const REFERENCE: RGBAColor = RGBAColor(0, 0, 0, 0.55);

/// Why a PNG was not written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Creating the folder or renaming the finished file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Drawing or encoding failed (no file is left behind).
    #[error("{path}: cannot draw the plot: {msg}")]
    Draw {
        /// The PNG that was to be written.
        path: PathBuf,
        /// plotters' message.
        msg: String,
    },
}

/// Draws a `size` PNG with `draw`, encodes it (best compression: figures committed to the
/// docs stay small) and writes it to `.{name}.partial` beside `path` (creating the folder),
/// then renames it to `path`: `path` appears only complete, and a failure leaves no file.
pub fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> Result<(), PlotError> {
    fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PlotError + '_ {
        move |source| PlotError::Io {
            path: path.into(),
            source,
        }
    }
    let failed = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.into(),
        msg: e.to_string(),
    };
    let rgb = render_rgb(size, draw).map_err(|e| failed(&e))?;
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut w = enc.write_header().map_err(|e| failed(&e))?;
        w.write_image_data(&rgb).map_err(|e| failed(&e))?;
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let name = path
        .file_name()
        .map_or("plot.png".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.partial"));
    if let Err(e) = std::fs::write(&tmp, &bytes) {
        // A full disk: leave no partial file behind.
        let _ = std::fs::remove_file(&tmp);
        return Err(io(&tmp)(e));
    }
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Draws the legend box every chart uses at `pos`.
pub fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    c: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    c.configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", LABEL_PX))
        .draw()?;
    Ok(())
}

/// A legend marker: a filled square of `colour`.
pub fn swatch<C: Color>(colour: C) -> impl Fn((i32, i32)) -> Rectangle<(i32, i32)> {
    let style = colour.filled();
    move |(x, y)| Rectangle::new([(x, y - 6), (x + 12, y + 6)], style)
}

/// A legend marker: a short line in `style`.
pub fn stroke(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_drawing_leaves_no_file_and_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.png");
        let e = write_png(&p, (50, 50), |_| Err("no data".into())).unwrap_err();
        assert!(
            e.to_string().contains("no data") && e.to_string().contains("x.png"),
            "{e}"
        );
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn text_is_drawn_with_the_embedded_font() {
        let draw = |text: &'static str| {
            move |root: &DrawingArea<BitMapBackend<'_>, Shift>| -> DrawResult {
                root.fill(&WHITE)?;
                root.draw(&Text::new(text, (5, 5), ("sans-serif", TITLE_PX)))?;
                Ok(())
            }
        };
        let a = render_rgb((120, 30), draw("sneak")).unwrap();
        assert!(dark_pixels(&a, 120, (0, 120), (0, 30)) > 60);
        let b = render_rgb((120, 30), draw("")).unwrap();
        assert_eq!(dark_pixels(&b, 120, (0, 120), (0, 30)), 0);
    }
}
