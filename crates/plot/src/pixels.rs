//! Drawing into memory and counting text pixels: how the plot tests check that a figure's
//! text (titles, labels, key numbers) was drawn where it belongs.

use crate::draw::{DrawResult, register_font};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Draws with `draw` into an RGB buffer of `size` (3 bytes a pixel, rows top to bottom).
pub fn render_rgb(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> DrawResult<Vec<u8>> {
    register_font();
    let mut buf = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
        draw(&root)?;
        root.present()?;
    }
    Ok(buf)
}

/// Dark (text-coloured: every channel below 100) pixels of an RGB buffer `width` wide in
/// `x0..x1` × `y0..y1`.
pub fn dark_pixels(buf: &[u8], width: u32, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
    (y0..y1)
        .flat_map(|y| (x0..x1).map(move |x| ((y * width + x) * 3) as usize))
        .filter(|&i| buf[i] < 100 && buf[i + 1] < 100 && buf[i + 2] < 100)
        .count()
}
