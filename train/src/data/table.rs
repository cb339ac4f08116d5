//! `DIR/data.csv`: one labelled [`Clip`] per row ([`read_csv`]), and the rooms it holds.

use super::{PANO_WIDTH, PathMeta, parse_path};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One labelled clip (a `data.csv` row).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Clip {
    /// The `path` column (folder under the dataset root).
    pub path: String,
    /// Parsed path fields.
    pub meta: PathMeta,
    /// Person present.
    pub person: bool,
    /// Azimuth, radians in [0, 2π), counter-clockwise from robot forward (0 for empties).
    pub theta: f32,
    /// Raw `centerpoint_x`, pixels of a 1440-px panorama.
    pub centerpoint_x: f32,
    /// Raw depth, metres, −1 = unknown.
    pub depth: f32,
    /// Near/far label: 1 far (depth ≥ threshold), 0 near, −1 masked.
    pub far: f32,
    /// The `emptycond` key.
    pub emptycond: String,
    /// The `classes` column.
    pub class: f32,
}

/// Reads `DIR/data.csv`.
pub fn read_csv(data_dir: &Path, depth_threshold: f32) -> Result<Vec<Clip>> {
    let path = data_dir.join("data.csv");
    let mut rdr = csv::Reader::from_path(&path).map_err(|source| Error::Csv {
        path: path.clone(),
        source,
    })?;
    let headers = rdr
        .headers()
        .map_err(|source| Error::Csv {
            path: path.clone(),
            source,
        })?
        .clone();
    let col = |name: &str| -> Result<usize> {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| Error::Field {
                path: path.clone(),
                row: 0,
                field: name.into(),
                value: String::new(),
                why: "column missing from the header".into(),
            })
    };
    let (cp, cperson, cx, cd, ce) = (
        col("path")?,
        col("person")?,
        col("centerpoint_x")?,
        col("depth")?,
        col("emptycond")?,
    );
    let cc = col("classes").ok();
    let mut out = Vec::new();
    for (r, rec) in rdr.records().enumerate() {
        let row = r + 1;
        let rec = rec.map_err(|source| Error::Csv {
            path: path.clone(),
            source,
        })?;
        let get = |c: usize| rec.get(c).unwrap_or("").trim().to_string();
        let bad = |field: &str, value: String, why: String| Error::Field {
            path: path.clone(),
            row,
            field: field.into(),
            value,
            why,
        };
        // A label must be a finite number: `nan`, `inf` and values beyond f32 (`1e39`) parse
        // as floats but would reach the losses as NaN.
        let num = |c: usize, field: &str| -> Result<f32> {
            let v = get(c);
            match v.parse::<f32>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(x) => Err(bad(field, v.clone(), format!("{x} is not a finite number"))),
                Err(e) => Err(bad(field, v.clone(), e.to_string())),
            }
        };
        let p = get(cp);
        let meta = parse_path(&p).map_err(|why| bad("path", p.clone(), why))?;
        let person = match num(cperson, "person")? {
            v if v == 0.0 => false,
            v if v == 1.0 => true,
            v => return Err(bad("person", v.to_string(), "must be 0 or 1".into())),
        };
        let x = if person {
            num(cx, "centerpoint_x")?
        } else {
            num(cx, "centerpoint_x").unwrap_or(1800.0)
        };
        let depth = if person {
            num(cd, "depth")?
        } else {
            num(cd, "depth").unwrap_or(-1.0)
        };
        let class = match cc {
            Some(c) if !get(c).is_empty() => num(c, "classes")?,
            _ => 0.0,
        };
        let theta = if person {
            let t = (2.0 * std::f32::consts::PI * x / PANO_WIDTH)
                .rem_euclid(2.0 * std::f32::consts::PI);
            if t.is_finite() {
                t
            } else {
                // A finite but huge x (beyond ~5e37) overflows 2πx to inf in f32, and the
                // wrapped angle to NaN: wrap in f64 instead.
                let tau = std::f64::consts::TAU;
                ((tau * f64::from(x) / f64::from(PANO_WIDTH)).rem_euclid(tau) as f32)
                    .min(std::f32::consts::TAU.next_down())
            }
        } else {
            0.0
        };
        let far = if !person || depth < 0.0 {
            -1.0
        } else if depth >= depth_threshold {
            1.0
        } else {
            0.0
        };
        out.push(Clip {
            path: p,
            meta,
            person,
            theta,
            centerpoint_x: x,
            depth,
            far,
            emptycond: get(ce),
            class,
        });
    }
    if out.is_empty() {
        return Err(Error::Empty(format!("{}: no data rows", path.display())));
    }
    Ok(out)
}

/// Rooms present, sorted.
pub fn rooms(clips: &[Clip]) -> Vec<String> {
    let mut r: Vec<String> = clips.iter().map(|c| c.meta.room.clone()).collect();
    r.sort();
    r.dedup();
    r
}
