//! Label conversions and constants: the panorama column `centerpoint_x` ↔ azimuth, and the
//! azimuth of a person seen from the robot.
//!
//! Azimuth θ is counter-clockwise from the robot's forward axis toward its left, in `[0, 2π)`;
//! `centerpoint_x` is the pixel column of a 1440-px panorama: `1440 · θ / 2π`, in `[0, 1440)`
//! (4 px per degree).

use std::f64::consts::TAU;

/// Width of the panorama whose pixel column encodes the azimuth (px per 360°).
pub const PANORAMA_WIDTH_PX: f64 = 1440.0;
/// [`PANORAMA_WIDTH_PX`] as an `f32`, for readers that keep labels in `f32`.
pub const PANORAMA_WIDTH_PX_F32: f32 = 1440.0;
/// Panorama pixels per degree of azimuth (4).
pub const PX_PER_DEG: f64 = PANORAMA_WIDTH_PX / 360.0;
/// `centerpoint_x` (and `depth`) of an empty-room clip: no person, no position.
pub const NO_POSITION: f64 = -1.0;

/// The azimuth of `person_xy` seen from a robot at `robot_xy` heading `robot_yaw_rad`:
/// counter-clockwise from the robot's forward axis toward its left, in `[0, 2π)`.
pub fn robot_frame_azimuth(person_xy: [f64; 2], robot_xy: [f64; 2], robot_yaw_rad: f64) -> f64 {
    let dx = person_xy[0] - robot_xy[0];
    let dy = person_xy[1] - robot_xy[1];
    let world = dy.atan2(dx);
    (world - robot_yaw_rad).rem_euclid(TAU)
}

/// The `centerpoint_x` column of azimuth `theta_rad`: `1440 · θ / 2π`, in `[0, 1440)`.
pub fn centerpoint_x(theta_rad: f64) -> f64 {
    let x = PANORAMA_WIDTH_PX * theta_rad.rem_euclid(TAU) / TAU;
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if x >= PANORAMA_WIDTH_PX { 0.0 } else { x }
}

/// The azimuth (rad, `[0, 2π)`) of a panorama column `x` (any finite value; wraps around), in
/// `f32` as the trainer keeps it: `2π · x / 1440` wrapped.
pub fn azimuth_rad_f32(x: f32) -> f32 {
    use std::f32::consts::{PI, TAU as TAU32};
    let t = (2.0 * PI * x / PANORAMA_WIDTH_PX_F32).rem_euclid(2.0 * PI);
    if t.is_finite() {
        t
    } else {
        // A finite but huge x (beyond ~5e37) overflows 2πx to inf in f32, and the wrapped
        // angle to NaN: wrap in f64 instead.
        ((TAU * f64::from(x) / PANORAMA_WIDTH_PX).rem_euclid(TAU) as f32).min(TAU32.next_down())
    }
}

/// The azimuth in degrees (`x / 4`) of a panorama column `x`.
pub fn azimuth_deg(x: f64) -> f64 {
    x / PX_PER_DEG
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
        assert_eq!(azimuth_deg(720.0), 180.0);
    }

    #[test]
    fn columns_back_to_angles_wrap_and_stay_finite() {
        assert!((azimuth_rad_f32(360.0) - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
        assert!((azimuth_rad_f32(-360.0) - 3.0 * std::f32::consts::FRAC_PI_2).abs() < 1e-5);
        let t = azimuth_rad_f32(3.4e38);
        assert!(
            t.is_finite() && (0.0..std::f32::consts::TAU).contains(&t),
            "{t}"
        );
    }
}
