//! `inspect`: what a dataset folder holds — clips per bucket, azimuth and distance histograms,
//! the distance median, each room's spread of directions ([`spread`]), person-to-noise ratios —
//! as text and as a PNG ([`Inspection::plot`]). Reads any Robot-Kidnapper-layout folder; the
//! richer `meta/clips.csv` is used when present (our datasets).

mod png;
pub mod spread;

use crate::error::Result;
use sneak_format::label::azimuth_deg;
use sneak_format::{ClipName, PANORAMA_WIDTH_PX, read_clips_csv, read_data_csv};
use spread::{RoomSpread, const_front_error_deg, median, room_spreads};
use std::collections::BTreeMap;
use std::fmt;
use std::path::Path;

/// Azimuth histogram bin width (degrees).
pub const THETA_BIN_DEG: f64 = 30.0;
/// Distance histogram bin width (m).
pub const R_BIN_M: f64 = 0.5;
/// Distance histogram range (m).
pub const R_MAX_M: f64 = 6.0;

/// Summary statistics of a dataset.
#[derive(Clone, Debug, Default)]
pub struct Inspection {
    /// Clips per bucket (`sneaky_static`, …, `empty_dynamic`, plus `still_*`).
    pub buckets: BTreeMap<String, usize>,
    /// Rooms and their clip counts.
    pub rooms: BTreeMap<String, usize>,
    /// Person clips per 30° azimuth bin (12 bins from 0°).
    pub theta_hist: Vec<usize>,
    /// Person clips per 0.5 m distance bin (0–6 m; the last bin takes everything beyond).
    pub r_hist: Vec<usize>,
    /// Person-to-noise ratios (dB) per style, one per recording (from `meta/clips.csv`).
    pub pnr_db: BTreeMap<String, Vec<f64>>,
    /// Person-clip azimuths per room (deg, counter-clockwise from the robot's front).
    pub room_theta_deg: BTreeMap<String, Vec<f64>>,
    /// Person-clip distances (m; clips with a depth only).
    pub depths_m: Vec<f64>,
    /// The same distances per room.
    pub room_depths_m: BTreeMap<String, Vec<f64>>,
    /// Constant-front oracle error per person bucket: (sum of errors deg, clips).
    pub bucket_const_front: BTreeMap<String, (f64, usize)>,
}

impl Inspection {
    /// Median person-clip distance (m; NaN without person clips).
    pub fn depth_median_m(&self) -> f64 {
        median(&self.depths_m)
    }

    /// Each room's spread of person-clip directions.
    pub fn room_spreads(&self) -> Vec<RoomSpread> {
        room_spreads(&self.room_theta_deg)
    }
}

/// Reads `dir/data.csv` (and `dir/meta/clips.csv` when present), through `sneak-format`'s
/// readers: every path must be a clip name, every person row's label a number.
pub fn inspect(dir: &Path) -> Result<Inspection> {
    let rows = read_data_csv::<f64>(&dir.join("data.csv"))?;
    let mut ins = Inspection {
        theta_hist: vec![0; (360.0 / THETA_BIN_DEG) as usize],
        r_hist: vec![0; (R_MAX_M / R_BIN_M) as usize],
        ..Default::default()
    };
    for row in rows {
        let bucket = row.name.bucket();
        *ins.buckets.entry(bucket.clone()).or_default() += 1;
        let room = row.name.room;
        *ins.rooms.entry(room.clone()).or_default() += 1;
        if row.person {
            let x = row.centerpoint_x;
            if (0.0..PANORAMA_WIDTH_PX).contains(&x) {
                let deg = azimuth_deg(x);
                let b = (deg / THETA_BIN_DEG) as usize;
                let last = ins.theta_hist.len() - 1;
                ins.theta_hist[b.min(last)] += 1;
                ins.room_theta_deg
                    .entry(room.clone())
                    .or_default()
                    .push(deg);
                let e = ins.bucket_const_front.entry(bucket).or_default();
                e.0 += const_front_error_deg(deg);
                e.1 += 1;
            }
            let d = row.depth;
            if d >= 0.0 {
                ins.depths_m.push(d);
                ins.room_depths_m.entry(room).or_default().push(d);
                let b = (d / R_BIN_M) as usize;
                let last = ins.r_hist.len() - 1;
                ins.r_hist[b.min(last)] += 1;
            }
        }
    }
    // Our datasets only: one person-to-noise ratio per recording.
    if let Ok(clips) = read_clips_csv(&dir.join("meta").join("clips.csv")) {
        let mut seen = std::collections::BTreeSet::new();
        for row in clips {
            let Some(pnr) = row.pnr_db else {
                continue;
            };
            if seen.insert(row.recording) {
                let style = row
                    .path
                    .parse::<ClipName>()
                    .map_or_else(|_| "?".to_string(), |n| n.movement().to_string());
                ins.pnr_db.entry(style).or_default().push(pnr);
            }
        }
    }
    Ok(ins)
}

fn bar(n: usize, max: usize, width: usize) -> String {
    "#".repeat(if max == 0 {
        0
    } else {
        (n * width).div_ceil(max)
    })
}

impl fmt::Display for Inspection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let total: usize = self.buckets.values().sum();
        writeln!(f, "{total} clips in {} rooms", self.rooms.len())?;
        for (b, n) in &self.buckets {
            writeln!(f, "  {b:16} {n:7}")?;
        }
        writeln!(
            f,
            "azimuth of person clips (counter-clockwise from the robot's front):"
        )?;
        let m = self.theta_hist.iter().copied().max().unwrap_or(0);
        for (i, n) in self.theta_hist.iter().enumerate() {
            let lo = i as f64 * THETA_BIN_DEG;
            writeln!(
                f,
                "  {lo:5.0}-{:3.0} deg {n:6} {}",
                lo + THETA_BIN_DEG,
                bar(*n, m, 40)
            )?;
        }
        writeln!(f, "distance of person clips (m; near < 1.7 m):")?;
        let m = self.r_hist.iter().copied().max().unwrap_or(0);
        for (i, n) in self.r_hist.iter().enumerate() {
            let lo = i as f64 * R_BIN_M;
            let hi = if i + 1 == self.r_hist.len() {
                "  +".to_string()
            } else {
                format!("{:3.1}", lo + R_BIN_M)
            };
            writeln!(f, "  {lo:3.1}-{hi} m {n:6} {}", bar(*n, m, 40))?;
        }
        writeln!(
            f,
            "distance median {:.2} m over {} person clips (recorded dataset: 1.7 m)",
            self.depth_median_m(),
            self.depths_m.len()
        )?;
        writeln!(
            f,
            "angle spread per room: clips per quadrant FL 0-90 / BL 90-180 / BR 180-270 / FR 270-360 deg, \
             largest empty arc, constant-front oracle (uniform directions: 45 deg)"
        )?;
        for r in self.room_spreads() {
            let [a, b, c, d] = r.quadrants;
            writeln!(
                f,
                "  {:12} {:6} clips  {a:5} / {b:5} / {c:5} / {d:5}  gap {:5.1} deg  const-front {:4.1} deg",
                r.room, r.clips, r.largest_gap_deg, r.const_front_deg
            )?;
        }
        if !self.bucket_const_front.is_empty() {
            writeln!(f, "constant-front oracle per bucket, all rooms (deg):")?;
            for (b, (sum, n)) in &self.bucket_const_front {
                writeln!(f, "  {b:16} {:5.1}  ({n} clips)", sum / *n as f64)?;
            }
        }
        if !self.pnr_db.is_empty() {
            writeln!(
                f,
                "person-to-noise ratio per recording (dB): min / median / max"
            )?;
            for (style, v) in &self.pnr_db {
                let mut v = v.clone();
                v.sort_by(f64::total_cmp);
                writeln!(
                    f,
                    "  {style:8} {:6.1} / {:6.1} / {:6.1}  ({} recordings)",
                    v[0],
                    v[v.len() / 2],
                    v[v.len() - 1],
                    v.len()
                )?;
            }
        }
        Ok(())
    }
}
