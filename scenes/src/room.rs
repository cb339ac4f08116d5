//! Shoebox rooms with a material per surface, and furniture as boxes.

use crate::error::{Result, SceneError, check_range};
use crate::geometry::{FloorPlan, Rect2};
use crate::material::Material;

use serde::{Deserialize, Serialize};

/// The largest furnishing fraction of any band ([`crate::reverb`]; a room would need more to
/// reach its target only if it were tiny and the target very short).
pub const MAX_FURNISHING: f64 = 0.9;

/// Kinds of furniture; each has a typical size range, an occluding part and a transmission.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FurnitureKind {
    /// Table on legs: people walk around it, sound passes under it (only the top occludes).
    Table,
    /// Desk: like a table, with a modesty panel (occludes down to 0.3 m).
    Desk,
    /// Bookshelf or cabinet: a full box, usually against a wall.
    Shelf,
    /// Sofa: a full, soft box.
    Sofa,
    /// Bed: a full, soft, low box.
    Bed,
}

impl FurnitureKind {
    /// Every kind.
    pub const ALL: [FurnitureKind; 5] = [
        FurnitureKind::Table,
        FurnitureKind::Desk,
        FurnitureKind::Shelf,
        FurnitureKind::Sofa,
        FurnitureKind::Bed,
    ];

    /// Size ranges (length x, depth y, height z), each `[min, max]`, metres.
    pub fn size_range_m(self) -> [[f64; 2]; 3] {
        match self {
            FurnitureKind::Table => [[0.8, 2.0], [0.6, 1.0], [0.7, 0.78]],
            FurnitureKind::Desk => [[1.0, 1.8], [0.6, 0.8], [0.72, 0.76]],
            FurnitureKind::Shelf => [[0.6, 2.0], [0.3, 0.45], [1.0, 2.2]],
            FurnitureKind::Sofa => [[1.5, 2.4], [0.8, 1.0], [0.75, 0.95]],
            FurnitureKind::Bed => [[1.9, 2.1], [0.9, 1.8], [0.45, 0.6]],
        }
    }

    /// Whether it is usually placed with its back against a wall.
    pub fn against_wall(self) -> bool {
        matches!(
            self,
            FurnitureKind::Shelf | FurnitureKind::Sofa | FurnitureKind::Bed
        )
    }

    /// Fraction of sound energy passing through the occluding part, per octave band
    /// (125 Hz … 8 kHz). Rough engineering estimates [est]: heavier and thicker items block
    /// more at high frequency; low frequencies diffract round everything of furniture size.
    pub fn transmission(self) -> [f64; 7] {
        match self {
            FurnitureKind::Table | FurnitureKind::Desk => [0.8, 0.6, 0.4, 0.25, 0.15, 0.1, 0.08],
            FurnitureKind::Shelf => [0.7, 0.5, 0.3, 0.15, 0.08, 0.05, 0.04],
            FurnitureKind::Sofa | FurnitureKind::Bed => [0.6, 0.4, 0.25, 0.12, 0.06, 0.04, 0.03],
        }
    }

    /// Lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            FurnitureKind::Table => "table",
            FurnitureKind::Desk => "desk",
            FurnitureKind::Shelf => "shelf",
            FurnitureKind::Sofa => "sofa",
            FurnitureKind::Bed => "bed",
        }
    }
}

/// One piece of furniture: a box standing on the floor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Furniture {
    /// What it is.
    pub kind: FurnitureKind,
    /// Centre of the footprint, world (x, y), metres.
    pub center_m: [f64; 2],
    /// Length (own x), depth (own y) and height, metres.
    pub size_m: [f64; 3],
    /// Rotation of its own x axis from world +x toward +y, radians.
    pub yaw_rad: f64,
}

/// An occluding box for the acoustic simulator, in world coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OccluderBox {
    /// Centre, metres.
    pub center_m: [f64; 3],
    /// Half extents along its own axes, metres.
    pub half_extents_m: [f64; 3],
    /// Rotation about the vertical axis, radians.
    pub yaw_rad: f64,
    /// Energy transmission per octave band (125 Hz … 8 kHz), 0..1.
    pub transmission: [f64; 7],
}

impl Furniture {
    /// The floor footprint, which people and the robot must walk around.
    pub fn footprint(&self) -> Rect2 {
        Rect2 {
            center_m: self.center_m,
            half_m: [self.size_m[0] / 2.0, self.size_m[1] / 2.0],
            yaw_rad: self.yaw_rad,
        }
    }

    /// The part that blocks sound: the top slab for tables (sound passes between the legs),
    /// down to 0.3 m for desks, the whole box otherwise.
    pub fn occluder(&self) -> OccluderBox {
        let h = self.size_m[2];
        let (z0, z1) = match self.kind {
            FurnitureKind::Table => ((h - 0.04).max(0.0), h),
            FurnitureKind::Desk => (0.3_f64.min(h), h),
            _ => (0.0, h),
        };
        OccluderBox {
            center_m: [self.center_m[0], self.center_m[1], (z0 + z1) / 2.0],
            half_extents_m: [self.size_m[0] / 2.0, self.size_m[1] / 2.0, (z1 - z0) / 2.0],
            yaw_rad: self.yaw_rad,
            transmission: self.kind.transmission(),
        }
    }
}

/// A shoebox room: size, one material per surface, and the furniture in it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoomSpec {
    /// Length (x), width (y), height (z), metres. The floor spans [0, x] × [0, y].
    pub size_m: [f64; 3],
    /// Floor material (also the surface the footsteps hit).
    pub floor: Material,
    /// Ceiling material.
    pub ceiling: Material,
    /// Wall materials in the order x = 0, x = length, y = 0, y = width.
    pub walls: [Material; 4],
    /// Furniture.
    #[serde(default)]
    pub furniture: Vec<Furniture>,
    /// Furnishing absorption per octave band (125 Hz … 8 kHz), 0..1: the fraction of what
    /// every surface reflects that the room's soft furnishings and clutter absorb
    /// (`α' = α + f (1 − α)`, see [`crate::reverb`]). Zero for bare surfaces.
    #[serde(default)]
    pub furnishing: [f64; 7],
}

impl RoomSpec {
    /// The floor plan with every furniture footprint as an obstacle.
    pub fn floor_plan(&self) -> FloorPlan {
        FloorPlan {
            size_m: [self.size_m[0], self.size_m[1]],
            obstacles: self.furniture.iter().map(Furniture::footprint).collect(),
        }
    }

    /// Energy absorption of the six surfaces per octave band, in `sneak_sim` order (x0, x1,
    /// y0, y1, floor, ceiling): each material's coefficients with the furnishing added.
    pub fn surface_absorption(&self) -> [[f64; 7]; 6] {
        let materials = [
            self.walls[0],
            self.walls[1],
            self.walls[2],
            self.walls[3],
            self.floor,
            self.ceiling,
        ];
        materials.map(|m| {
            let a = m.absorption();
            std::array::from_fn(|b| a[b] + self.furnishing[b] * (1.0 - a[b]))
        })
    }

    /// Checks sizes and furniture placement (each item inside the room and below the ceiling).
    pub fn validate(&self) -> Result<()> {
        for (k, v) in self.size_m.iter().enumerate() {
            let field = ["size_m[0]", "size_m[1]", "size_m[2]"][k];
            check_range("room", field, *v, 1.5, 100.0, "1.5..100 m")?;
        }
        for (b, f) in self.furnishing.iter().enumerate() {
            let field = [
                "furnishing[0]",
                "furnishing[1]",
                "furnishing[2]",
                "furnishing[3]",
                "furnishing[4]",
                "furnishing[5]",
                "furnishing[6]",
            ][b];
            check_range("room", field, *f, 0.0, MAX_FURNISHING, "0..0.9")?;
        }
        for (i, f) in self.furniture.iter().enumerate() {
            let ctx = format!("furniture {i} ({})", f.kind.name());
            for v in f.size_m {
                check_range(&ctx, "size_m", v, 0.05, 20.0, "0.05..20 m")?;
            }
            check_range(
                &ctx,
                "size_m[2]",
                f.size_m[2],
                0.05,
                self.size_m[2],
                "below the ceiling",
            )?;
            check_range(&ctx, "yaw_rad", f.yaw_rad, -100.0, 100.0, "finite")?;
            let inside = f.footprint().corners().iter().all(|c| {
                (0.0..=self.size_m[0]).contains(&c[0]) && (0.0..=self.size_m[1]).contains(&c[1])
            });
            if !inside || !f.center_m.iter().all(|v| v.is_finite()) {
                return Err(SceneError::InvalidValue(crate::error::InvalidValue {
                    context: ctx,
                    field: "center_m",
                    value: format!("{:?}", f.center_m),
                    expected: "footprint entirely inside the room",
                }));
            }
        }
        Ok(())
    }
}
