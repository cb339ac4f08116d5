//! The Stretch RE-1 robot: body dimensions (in one place), body parts as parry shapes, and
//! its pose on the floor.
//!
//! Robot frame: origin on the floor under the centre of the wheeled base, x forward (the
//! driving direction), y to the left, z up. Dimensions are approximations of the Hello Robot
//! Stretch RE-1 hardware guide (base about 0.34 × 0.33 × 0.19 m, mast up to about 1.1 m, pan/
//! tilt head on top); the arm and gripper are left out because they are thin and their pose
//! changes.

use crate::geometry::Rect2;
use parry3d::math::{Pose, Vector};
use parry3d::query::PointQuery;
use parry3d::shape::Cuboid;
use serde::{Deserialize, Serialize};

/// Where the robot stands: position on the floor and heading.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct RobotPose {
    /// World x of the base centre, metres.
    pub x_m: f64,
    /// World y of the base centre, metres.
    pub y_m: f64,
    /// Heading: the robot's forward (+x) axis measured from world +x toward +y, radians.
    pub yaw_rad: f64,
}

impl RobotPose {
    /// Maps a point from the robot frame to the world frame (metres).
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw_rad.sin_cos();
        [
            self.x_m + c * p[0] - s * p[1],
            self.y_m + s * p[0] + c * p[1],
            p[2],
        ]
    }

    /// Maps a world point into the robot frame (metres).
    pub fn to_robot(&self, p: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.yaw_rad.sin_cos();
        let (dx, dy) = (p[0] - self.x_m, p[1] - self.y_m);
        [c * dx + s * dy, -s * dx + c * dy, p[2]]
    }

    /// Azimuth of a world floor point as seen from the robot, radians in (−π, π], measured
    /// counter-clockwise from the robot's forward axis (the dataset's θ convention).
    pub fn azimuth_of(&self, p: [f64; 2]) -> f64 {
        let r = self.to_robot([p[0], p[1], 0.0]);
        r[1].atan2(r[0])
    }

    /// Horizontal distance from the base centre to a world floor point, metres.
    pub fn distance_to(&self, p: [f64; 2]) -> f64 {
        (p[0] - self.x_m).hypot(p[1] - self.y_m)
    }
}

/// One rigid, robot-frame-aligned box of the robot's body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPart {
    /// `base`, `mast` or `head`.
    pub name: &'static str,
    /// Centre in the robot frame, metres.
    pub center_m: [f64; 3],
    /// Half extents along the robot's x, y, z, metres.
    pub half_extents_m: [f64; 3],
}

/// Dimensions of the robot, metres. [`StretchGeometry::RE1`] is the one documented place for
/// the Stretch RE-1 numbers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StretchGeometry {
    /// Wheeled base length (x), width (y), height (z), metres.
    pub base_size_m: [f64; 3],
    /// Mast cross-section (x, y), metres; it rises from the top of the base.
    pub mast_section_m: [f64; 2],
    /// Mast centre in the robot frame (x, y), metres.
    pub mast_offset_m: [f64; 2],
    /// Height of the mast top above the floor, metres.
    pub mast_top_m: f64,
    /// Head box (x, y, z), metres, sitting on the mast top, centred on the mast axis.
    pub head_size_m: [f64; 3],
}

impl StretchGeometry {
    /// Stretch RE-1: base 0.34 × 0.33 × 0.19 m; a 0.07 × 0.10 m mast at the rear-left of the
    /// base centre to 1.10 m; a 0.14 × 0.20 × 0.15 m pan/tilt head on top (top at 1.25 m).
    pub const RE1: StretchGeometry = StretchGeometry {
        base_size_m: [0.34, 0.33, 0.19],
        mast_section_m: [0.07, 0.10],
        mast_offset_m: [-0.05, 0.09],
        mast_top_m: 1.10,
        head_size_m: [0.14, 0.20, 0.15],
    };

    /// The three body boxes in the robot frame.
    pub fn parts(&self) -> [BodyPart; 3] {
        let [bx, by, bz] = self.base_size_m;
        let [mx, my] = self.mast_section_m;
        let [ox, oy] = self.mast_offset_m;
        let mast_h = (self.mast_top_m - bz).max(0.0);
        let [hx, hy, hz] = self.head_size_m;
        [
            BodyPart {
                name: "base",
                center_m: [0.0, 0.0, bz / 2.0],
                half_extents_m: [bx / 2.0, by / 2.0, bz / 2.0],
            },
            BodyPart {
                name: "mast",
                center_m: [ox, oy, bz + mast_h / 2.0],
                half_extents_m: [mx / 2.0, my / 2.0, mast_h / 2.0],
            },
            BodyPart {
                name: "head",
                center_m: [ox, oy, self.mast_top_m + hz / 2.0],
                half_extents_m: [hx / 2.0, hy / 2.0, hz / 2.0],
            },
        ]
    }

    /// The body part containing a robot-frame point (surface included), if any.
    pub fn part_containing(&self, p_robot: [f64; 3]) -> Option<&'static str> {
        let pt = Vector::new(p_robot[0] as f32, p_robot[1] as f32, p_robot[2] as f32);
        self.parts().into_iter().find_map(|part| {
            let c = part.center_m;
            let h = part.half_extents_m;
            let pose = Pose::from_translation(Vector::new(c[0] as f32, c[1] as f32, c[2] as f32));
            let shape = Cuboid::new(Vector::new(h[0] as f32, h[1] as f32, h[2] as f32));
            (shape.distance_to_point(&pose, pt, true) <= 0.0).then_some(part.name)
        })
    }

    /// The robot's floor footprint at `pose` (the base; the mast and head lie inside it).
    pub fn footprint(&self, pose: RobotPose) -> Rect2 {
        Rect2 {
            center_m: [pose.x_m, pose.y_m],
            half_m: [self.base_size_m[0] / 2.0, self.base_size_m[1] / 2.0],
            yaw_rad: pose.yaw_rad,
        }
    }

    /// Radius of the circle around the base centre that contains the footprint at any
    /// heading (half the base diagonal), metres. Turning in place sweeps exactly this disc.
    pub fn turning_radius_m(&self) -> f64 {
        (self.base_size_m[0] / 2.0).hypot(self.base_size_m[1] / 2.0)
    }

    /// Top of the head above the floor, metres.
    pub fn height_m(&self) -> f64 {
        self.mast_top_m + self.head_size_m[2]
    }
}

impl Default for StretchGeometry {
    fn default() -> Self {
        StretchGeometry::RE1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_round_trip_and_azimuth_is_ccw_from_forward() {
        let pose = RobotPose {
            x_m: 1.0,
            y_m: 2.0,
            yaw_rad: 0.7,
        };
        let p = [0.3, -0.2, 0.5];
        let back = pose.to_robot(pose.to_world(p));
        for k in 0..3 {
            assert!((back[k] - p[k]).abs() < 1e-12);
        }
        let straight = RobotPose {
            x_m: 0.0,
            y_m: 0.0,
            yaw_rad: std::f64::consts::FRAC_PI_2,
        };
        // Robot faces +y; a point at -x is on its left: +90°.
        assert!((straight.azimuth_of([-1.0, 0.0]) - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn body_parts_contain_their_centres() {
        let g = StretchGeometry::RE1;
        assert_eq!(g.part_containing([0.0, 0.0, 0.1]), Some("base"));
        assert_eq!(g.part_containing([-0.05, 0.09, 0.8]), Some("mast"));
        assert_eq!(g.part_containing([-0.05, 0.09, 1.2]), Some("head"));
        assert_eq!(g.part_containing([0.3, 0.0, 0.1]), None);
        assert!((g.height_m() - 1.25).abs() < 1e-12);
    }
}
