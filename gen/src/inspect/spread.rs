//! How the person clips of each room spread around the robot.
//!
//! Per room: the clips in each quadrant of azimuth (counter-clockwise from the robot's front:
//! front-left 0–90°, back-left 90–180°, back-right 180–270°, front-right 270–360°), the largest
//! arc of azimuth without any clip, and the mean error of the paper's *constant front* oracle
//! (the front or back mic pair, whichever faces the person, guessing its facing direction):
//! `min(|θ|, 180° − |θ|)` for θ in (−180°, 180°]. Directions spread uniformly give 45°; one
//! room seen only from the side gives up to 90°, only from the front or back down to 0°.

use std::collections::BTreeMap;

/// The spread of one room's person clips.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomSpread {
    /// Room name.
    pub room: String,
    /// Person clips.
    pub clips: usize,
    /// Clips per quadrant (front-left, back-left, back-right, front-right).
    pub quadrants: [usize; 4],
    /// Largest arc of azimuth holding no clip (deg).
    pub largest_gap_deg: f64,
    /// Mean constant-front oracle error (deg).
    pub const_front_deg: f64,
}

/// The constant-front oracle error of an azimuth `theta_deg` (any range), degrees in [0, 90].
pub fn const_front_error_deg(theta_deg: f64) -> f64 {
    let t = theta_deg.rem_euclid(360.0);
    let t = if t > 180.0 { 360.0 - t } else { t }; // |θ| in [0, 180]
    t.min(180.0 - t)
}

/// The largest empty arc (deg) among azimuths `deg` (360 when there are none).
pub fn largest_gap_deg(deg: &[f64]) -> f64 {
    let mut v: Vec<f64> = deg.iter().map(|d| d.rem_euclid(360.0)).collect();
    if v.is_empty() {
        return 360.0;
    }
    v.sort_by(f64::total_cmp);
    let wrap = v[0] + 360.0 - v[v.len() - 1];
    v.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max)
}

/// The spread of every room, from person-clip azimuths (deg) per room.
pub fn room_spreads(theta_deg: &BTreeMap<String, Vec<f64>>) -> Vec<RoomSpread> {
    theta_deg
        .iter()
        .map(|(room, th)| {
            let mut quadrants = [0usize; 4];
            for t in th {
                quadrants[((t.rem_euclid(360.0) / 90.0) as usize).min(3)] += 1;
            }
            RoomSpread {
                room: room.clone(),
                clips: th.len(),
                quadrants,
                largest_gap_deg: largest_gap_deg(th),
                const_front_deg: mean(th.iter().map(|t| const_front_error_deg(*t))),
            }
        })
        .collect()
}

/// Mean of an iterator (NaN when empty).
pub fn mean(x: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = x.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { f64::NAN } else { s / n as f64 }
}

/// The median (NaN when empty).
pub fn median(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oracle_error_gaps_and_medians() {
        assert_eq!(const_front_error_deg(0.0), 0.0);
        assert_eq!(const_front_error_deg(180.0), 0.0);
        assert_eq!(const_front_error_deg(90.0), 90.0);
        assert_eq!(const_front_error_deg(-30.0), 30.0);
        assert_eq!(const_front_error_deg(200.0), 20.0);
        assert_eq!(largest_gap_deg(&[10.0, 100.0, 350.0]), 250.0);
        assert_eq!(largest_gap_deg(&[0.0, 90.0, 180.0, 270.0]), 90.0);
        assert_eq!(median(&[3.0, 1.0, 2.0, 10.0]), 2.5);
        let uniform: Vec<f64> = (0..360).map(|d| d as f64 + 0.5).collect();
        let s = &room_spreads(&BTreeMap::from([("r".to_string(), uniform)]))[0];
        assert_eq!(s.quadrants, [90; 4]);
        assert!((s.const_front_deg - 45.0).abs() < 0.01);
    }
}
