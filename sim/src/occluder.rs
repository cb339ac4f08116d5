//! Convex obstacles (robot body, furniture) that attenuate the paths they block.

use crate::band::Bands;
use crate::error::{Result, finite, positive};
use parry3d::math::{Pose, Vector};
use parry3d::query::Ray;
use parry3d::shape::SharedShape;

/// A convex obstacle: a parry3d shape at a pose, with an energy transmission per band.
///
/// **Model.** A path segment (straight line between source, reflection points and mic)
/// that intersects the shape has its amplitude multiplied by `√τ_b` in band b for each
/// occluder it cuts, where τ is [`Occluder::transmission`] (energy). τ therefore lumps
/// transmission *and* diffraction around the object into one per-band floor: for a hard
/// box of ~0.5 m, τ ≈ 0.1 at 125 Hz falling to ≈ 0.01 at 8 kHz is a plausible
/// diffraction-dominated choice. The direct path and both legs of every first-order
/// reflection are tested exactly (reflection point found by unfolding the image);
/// higher-order paths are not tested (their images are many and their paths long, so one
/// obstacle changes little). The occluder does not reflect sound itself.
#[derive(Clone, Debug)]
pub struct Occluder {
    /// The convex shape, in its local frame (parry3d works in f32 metres).
    pub shape: SharedShape,
    /// The shape's pose in room coordinates (m, rad).
    pub pose: Pose,
    /// Energy transmission τ ∈ [0, 1] per octave band (1 = acoustically transparent).
    pub transmission: Bands,
}

impl Occluder {
    /// A box of `half_extents` (m) centred at `center` (m), rotated by `yaw_rad` about the
    /// vertical axis, with energy transmission `transmission` per band.
    pub fn cuboid(
        center: [f64; 3],
        half_extents: [f64; 3],
        yaw_rad: f64,
        transmission: Bands,
    ) -> Self {
        let he = half_extents.map(|v| v as f32);
        Occluder {
            shape: SharedShape::cuboid(he[0], he[1], he[2]),
            pose: Pose::new(to_vec(center), Vector::new(0.0, 0.0, yaw_rad as f32)),
            transmission,
        }
    }

    /// Any parry3d shape at `pose`.
    pub fn new(shape: SharedShape, pose: Pose, transmission: Bands) -> Self {
        Occluder {
            shape,
            pose,
            transmission,
        }
    }

    /// Whether the point `p` (m) is inside the shape (boundary counts as inside).
    pub fn contains(&self, p: [f64; 3]) -> bool {
        self.shape.contains_point(&self.pose, to_vec(p))
    }

    /// Whether the segment `a`–`b` (m) intersects the shape.
    pub fn blocks(&self, a: [f64; 3], b: [f64; 3]) -> bool {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let ray = Ray::new(to_vec(a), to_vec(d));
        // Time of impact 1 = the far end of the segment.
        self.shape.intersects_ray(&self.pose, &ray, 1.0)
    }

    /// Checks the transmission and the pose.
    pub fn validate(&self, field: &str) -> Result<()> {
        self.transmission
            .validate_unit(&format!("{field}.transmission"))?;
        let t = self.pose.translation;
        for (i, v) in [t.x, t.y, t.z].into_iter().enumerate() {
            finite(format!("{field}.pose.translation[{i}]"), v as f64)?;
        }
        if let Some(c) = self.shape.as_cuboid() {
            let he = c.half_extents;
            for (i, v) in [he.x, he.y, he.z].into_iter().enumerate() {
                positive(format!("{field}.half_extents[{i}]"), v as f64)?;
            }
        }
        let r = self.pose.rotation;
        for (i, v) in [r.x, r.y, r.z, r.w].into_iter().enumerate() {
            finite(format!("{field}.pose.rotation[{i}]"), v as f64)?;
        }
        let bs = self.shape.compute_local_bounding_sphere();
        positive(format!("{field}.shape.radius"), bs.radius() as f64)
    }
}

fn to_vec(p: [f64; 3]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)
}
