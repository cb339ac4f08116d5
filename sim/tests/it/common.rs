//! Shared test helpers: the anchor scene, a tiny `.npy` reader and comparison metrics.
#![allow(dead_code)]

use sneak_sim::prelude::*;

/// Sabine absorption of the reference scene (T60 0.5 s).
pub const ALPHA: f64 = 0.2301626082126493;
pub const SOURCE: [f64; 3] = [1.5, 4.0, 1.2];
pub const MICS: [[f64; 3]; 4] = [
    [3.1, 2.6, 1.0],
    [2.9, 2.6, 1.0],
    [2.9, 2.4, 1.0],
    [3.1, 2.4, 1.0],
];
pub const AZIMUTH_DEG: [f64; 4] = [45.0, 135.0, 225.0, 315.0];

pub fn room() -> Room {
    Room::shoebox([6.0, 5.0, 3.0], ALPHA)
}

pub fn omni_mics() -> Vec<Mic> {
    MICS.iter().map(|&p| Mic::omni(p)).collect()
}

pub fn cardioid_mics() -> Vec<Mic> {
    MICS.iter()
        .zip(AZIMUTH_DEG)
        .map(|(&p, az)| Mic::new(p, Directivity::CARDIOID, az.to_radians(), 0.0))
        .collect()
}

/// Reads a little-endian float64 C-order `.npy` of shape (rows, cols) from the fixtures.
pub fn npy(name: &str) -> Vec<Vec<f64>> {
    let path = format!(
        "{}/../tests/fixtures/rirs/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let (hlen, start) = if bytes[6] == 1 {
        (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10)
    } else {
        (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        )
    };
    let header = std::str::from_utf8(&bytes[start..start + hlen]).unwrap();
    assert!(
        header.contains("'<f8'") && header.contains("'fortran_order': False"),
        "{header}"
    );
    let shape = &header[header.find("'shape': (").unwrap() + 10..];
    let shape: Vec<usize> = shape[..shape.find(')').unwrap()]
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let data: Vec<f64> = bytes[start + hlen..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    let cols = shape[1];
    data.chunks_exact(cols)
        .take(shape[0])
        .map(|r| r.to_vec())
        .collect()
}

/// Normalised cross-correlation at lag 0 over the common length.
pub fn ncc(a: &[f32], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let x = a[i] as f64;
        ab += x * b[i];
        aa += x * x;
        bb += b[i] * b[i];
    }
    ab / (aa * bb).sqrt()
}

/// Least-squares amplitude ratio `ours / reference`: argmin_k |ours − k ref|² = <o,r>/<r,r>.
pub fn ls_ratio(a: &[f32], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (mut ab, mut bb) = (0.0, 0.0);
    for i in 0..n {
        ab += a[i] as f64 * b[i];
        bb += b[i] * b[i];
    }
    ab / bb
}

/// Index of the largest |value| within the first `n` samples.
pub fn peak<T: Copy + Into<f64>>(x: &[T], n: usize) -> usize {
    let mut best = (0, 0.0);
    for (i, &v) in x.iter().take(n).enumerate() {
        let v: f64 = v.into();
        if v.abs() > best.1 {
            best = (i, v.abs());
        }
    }
    best.0
}

/// Relative L2 error of `a` against `b`.
pub fn rel_l2(a: &[f32], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (mut e, mut r) = (0.0, 0.0);
    for i in 0..n {
        e += (a[i] as f64 - b[i]).powi(2);
        r += b[i] * b[i];
    }
    (e / r).sqrt()
}
