//! 2-D free space on the floor plan: walls, furniture footprints and the robot's footprint,
//! with every collision query going through parry3d.
//!
//! Obstacles are vertical boxes (footprint rectangle × a fixed height band) so that a 3-D
//! parry query on the floor plane answers the 2-D question exactly. parry works in `f32`;
//! at room scale (≤ 20 m) that is a resolution of ~2 µm, far below any clearance we use.

use parry3d::math::{Pose, Vector};
use parry3d::query::{self, PointQuery};
use parry3d::shape::{Ball, Cuboid, Segment};
use serde::{Deserialize, Serialize};

/// Half height of the vertical boxes used for floor-plan queries, metres (any value > 0 works).
const SLAB_HALF_HEIGHT_M: f32 = 1.0;

/// An oriented rectangle on the floor plan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect2 {
    /// Centre, metres (world x, y).
    pub center_m: [f64; 2],
    /// Half extents along the rectangle's own x and y axes, metres.
    pub half_m: [f64; 2],
    /// Rotation of the rectangle's x axis from world +x toward +y, radians.
    pub yaw_rad: f64,
}

impl Rect2 {
    /// The parry pose and shape of this rectangle as a vertical box.
    pub fn parry(&self) -> (Pose, Cuboid) {
        let pose = Pose::new(
            Vector::new(self.center_m[0] as f32, self.center_m[1] as f32, 0.0),
            Vector::new(0.0, 0.0, self.yaw_rad as f32),
        );
        let shape = Cuboid::new(Vector::new(
            self.half_m[0] as f32,
            self.half_m[1] as f32,
            SLAB_HALF_HEIGHT_M,
        ));
        (pose, shape)
    }

    /// The four corners, counter-clockwise, metres.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (s, c) = self.yaw_rad.sin_cos();
        let [hx, hy] = self.half_m;
        [[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]].map(|[x, y]| {
            [
                self.center_m[0] + c * x - s * y,
                self.center_m[1] + s * x + c * y,
            ]
        })
    }

    /// Distance from a floor point to this rectangle (0 inside), metres.
    pub fn distance_to_point_m(&self, p: [f64; 2]) -> f64 {
        let (pose, shape) = self.parry();
        shape.distance_to_point(&pose, v3(p), true) as f64
    }

    /// Distance between a floor segment and this rectangle (0 if they touch), metres.
    pub fn distance_to_segment_m(&self, a: [f64; 2], b: [f64; 2]) -> f64 {
        let (pose, shape) = self.parry();
        let seg = Segment::new(v3(a), v3(b));
        // Segment vs cuboid is a convex pair, which parry always supports.
        query::distance(&Pose::IDENTITY, &seg, &pose, &shape)
            .map(|d| d.distance as f64)
            .unwrap_or(0.0)
    }

    /// Distance between two rectangles (0 if they overlap), metres.
    pub fn distance_to_rect_m(&self, other: &Rect2) -> f64 {
        let (p1, s1) = self.parry();
        let (p2, s2) = other.parry();
        query::distance(&p1, &s1, &p2, &s2)
            .map(|d| d.distance as f64)
            .unwrap_or(0.0)
    }

    /// Distance between a disc (a person seen from above) and this rectangle, metres.
    pub fn distance_to_disc_m(&self, center: [f64; 2], radius_m: f64) -> f64 {
        let (pose, shape) = self.parry();
        let ball = Ball::new(radius_m as f32);
        query::distance(&Pose::from_translation(v3(center)), &ball, &pose, &shape)
            .map(|d| d.distance as f64)
            .unwrap_or(0.0)
    }
}

fn v3(p: [f64; 2]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, 0.0)
}

/// The static floor plan: room walls plus obstacle footprints (furniture).
///
/// Answers "how far is this point/segment from the nearest wall or obstacle", which is what
/// both the robot planner and the walking planner need.
#[derive(Clone, Debug, PartialEq)]
pub struct FloorPlan {
    /// Room length (x) and width (y), metres; walls at x = 0, x = size, y = 0, y = size.
    pub size_m: [f64; 2],
    /// Obstacle footprints.
    pub obstacles: Vec<Rect2>,
}

impl FloorPlan {
    /// Distance from `p` to the nearest wall, metres (negative outside the room).
    pub fn wall_distance_m(&self, p: [f64; 2]) -> f64 {
        let [lx, ly] = self.size_m;
        p[0].min(lx - p[0]).min(p[1]).min(ly - p[1])
    }

    /// Distance from `p` to the nearest wall or obstacle, metres (≤ 0 when inside one).
    pub fn clearance_m(&self, p: [f64; 2]) -> f64 {
        let mut d = self.wall_distance_m(p);
        for o in &self.obstacles {
            if d <= 0.0 {
                break;
            }
            d = d.min(o.distance_to_point_m(p));
        }
        d
    }

    /// Whether a disc of radius `clearance_m` centred at `p` is free.
    pub fn point_free(&self, p: [f64; 2], clearance_m: f64) -> bool {
        self.wall_distance_m(p) >= clearance_m
            && self
                .obstacles
                .iter()
                .all(|o| o.distance_to_point_m(p) >= clearance_m)
    }

    /// Whether a disc of radius `clearance_m` swept from `a` to `b` is free.
    ///
    /// The room is convex, so both end points inside the inset room imply the segment is.
    pub fn segment_free(&self, a: [f64; 2], b: [f64; 2], clearance_m: f64) -> bool {
        self.wall_distance_m(a) >= clearance_m
            && self.wall_distance_m(b) >= clearance_m
            && self
                .obstacles
                .iter()
                .all(|o| o.distance_to_segment_m(a, b) >= clearance_m)
    }

    /// Cell centres of a `cell_m` grid whose disc of radius `clearance_m` is free.
    pub fn free_cells(&self, cell_m: f64, clearance_m: f64) -> Vec<[f64; 2]> {
        let nx = (self.size_m[0] / cell_m).floor().max(1.0) as usize;
        let ny = (self.size_m[1] / cell_m).floor().max(1.0) as usize;
        let (dx, dy) = (self.size_m[0] / nx as f64, self.size_m[1] / ny as f64);
        let mut out = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let p = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy];
                if self.point_free(p, clearance_m) {
                    out.push(p);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_queries_match_hand_geometry() {
        let r = Rect2 {
            center_m: [2.0, 2.0],
            half_m: [0.5, 0.25],
            yaw_rad: 0.0,
        };
        assert!((r.distance_to_point_m([3.0, 2.0]) - 0.5).abs() < 1e-5);
        assert_eq!(r.distance_to_point_m([2.0, 2.0]), 0.0);
        assert!((r.distance_to_segment_m([0.0, 3.0], [4.0, 3.0]) - 0.75).abs() < 1e-5);
        let rot = Rect2 {
            yaw_rad: std::f64::consts::FRAC_PI_2,
            ..r
        };
        assert!((rot.distance_to_point_m([3.0, 2.0]) - 0.75).abs() < 1e-5);
        assert!((r.distance_to_disc_m([4.0, 2.0], 0.5) - 1.0).abs() < 1e-5);
        let plan = FloorPlan {
            size_m: [4.0, 4.0],
            obstacles: vec![r],
        };
        assert!(plan.point_free([0.5, 0.5], 0.3));
        assert!(!plan.point_free([0.1, 0.5], 0.3));
        assert!(!plan.segment_free([0.5, 2.0], [3.5, 2.0], 0.1));
    }
}
