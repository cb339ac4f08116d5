//! Helpers of the plot tests: render into a buffer, count text pixels, write twice.

use crate::error::Result;
use crate::eval::{BucketMetrics, EvalReport};
use plotters::coord::Shift;
use plotters::prelude::*;
use sneak_plot::DrawResult;
use std::path::Path;

fn metrics(mae: f64) -> BucketMetrics {
    BucketMetrics {
        n: 20,
        n_person: 20,
        mae_deg: Some(mae),
        ..Default::default()
    }
}

/// A report over three person buckets (MAE `base`, +5°, +10°) and an empty one; overall
/// `base` + 7° over 80 clips.
pub fn report(name: &str, base: f64) -> EvalReport {
    let keys = [
        "loud_dynamic",
        "sneaky_static",
        "normal_static",
        "empty_static",
    ];
    let mut buckets: std::collections::BTreeMap<_, _> = keys
        .iter()
        .enumerate()
        .map(|(i, k)| (k.to_string(), metrics(base + 5.0 * i as f64)))
        .collect();
    buckets.get_mut("empty_static").unwrap().mae_deg = None;
    EvalReport {
        name: name.into(),
        test_rooms: vec!["room-c".into()],
        buckets,
        overall: BucketMetrics {
            n: 80,
            ..metrics(base + 7.0)
        },
        loss: None,
    }
}

/// Draws with `draw` into an RGB buffer of `size`.
pub fn render(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> DrawResult,
) -> Vec<u8> {
    sneak_plot::render_rgb(size, draw).unwrap()
}

pub use sneak_plot::dark_pixels as dark;

/// Writes with `write` twice into a fresh folder; checks both files are identical PNGs and
/// that nothing else (no partial file) is left. Returns the bytes.
pub fn written_twice(write: impl Fn(&Path) -> Result<()>) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    write(&a).unwrap();
    write(&b).unwrap();
    let bytes = std::fs::read(&a).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    assert_eq!(bytes, std::fs::read(&b).unwrap(), "same input, same bytes");
    let mut names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.png", "b.png"], "no temporary file left");
    bytes
}
