//! Clip labels exactly as the recorded dataset stores them.

use serde::{Deserialize, Serialize};

/// Width of the panorama whose pixel column encodes the azimuth (px per 360°).
pub const PANORAMA_WIDTH_PX: f64 = 1440.0;

/// The azimuth of `person_xy` seen from a robot at `robot_xy` heading `robot_yaw_rad`:
/// counter-clockwise from the robot's forward axis toward its left, in `[0, 2π)`.
pub fn robot_frame_azimuth(person_xy: [f64; 2], robot_xy: [f64; 2], robot_yaw_rad: f64) -> f64 {
    let dx = person_xy[0] - robot_xy[0];
    let dy = person_xy[1] - robot_xy[1];
    let world = dy.atan2(dx);
    (world - robot_yaw_rad).rem_euclid(std::f64::consts::TAU)
}

/// The `centerpoint_x` column: `1440 · θ / 2π`, in `[0, 1440)`.
pub fn centerpoint_x(theta_rad: f64) -> f64 {
    let x = PANORAMA_WIDTH_PX * theta_rad.rem_euclid(std::f64::consts::TAU) / std::f64::consts::TAU;
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if x >= PANORAMA_WIDTH_PX { 0.0 } else { x }
}

/// One row of `data.csv` (without the path).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipLabel {
    /// 1 when a person is in the room, 0 for empty clips.
    pub person: u8,
    /// Azimuth as a panorama column (px), or −1 for empty clips.
    pub centerpoint_x: f64,
    /// Horizontal distance robot centre → person (m), or −1 where undefined.
    pub depth: f64,
    /// The background-profile key (`…_emptycond`), resolved in `OUT/empty/<key>.wav`.
    pub emptycond: String,
    /// 0 empty, 1 still, 2 sneaky, 3 normal, 4 loud.
    pub classes: u8,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn azimuth_is_counter_clockwise_from_forward() {
        // Robot at the origin facing +y: a person at +y is ahead (0), at −x is to its left (π/2).
        let yaw = FRAC_PI_2;
        assert!(robot_frame_azimuth([0.0, 2.0], [0.0, 0.0], yaw).abs() < 1e-12);
        assert!((robot_frame_azimuth([-1.0, 0.0], [0.0, 0.0], yaw) - FRAC_PI_2).abs() < 1e-12);
        assert!((robot_frame_azimuth([1.0, 0.0], [0.0, 0.0], yaw) - 3.0 * FRAC_PI_2).abs() < 1e-12);
        assert!((centerpoint_x(PI) - 720.0).abs() < 1e-9);
        assert_eq!(centerpoint_x(-1e-18), 0.0);
        assert!(centerpoint_x(-1e-6) < 1440.0);
    }
}
