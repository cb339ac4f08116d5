//! The shoebox room: size, per-wall absorption, occluders.

use crate::band::Absorption;
use crate::error::{Result, SimError, positive};
use crate::occluder::Occluder;

/// Names of the six walls, in the order of [`Room::walls`].
pub const WALL_NAMES: [&str; 6] = [
    "x=0",
    "x=Lx",
    "y=0",
    "y=Ly",
    "z=0 (floor)",
    "z=Lz (ceiling)",
];

/// Smallest accepted room dimension (m). Below it a box is not a room: the first reflections
/// arrive within 0.3 ms of the direct sound, and subnormal sizes make the image count and the
/// diffuse tail's 1/V level overflow.
pub const MIN_ROOM_SIZE_M: f64 = 0.1;
/// Largest accepted room dimension (m).
pub const MAX_ROOM_SIZE_M: f64 = 1.0e4;

/// An axis-aligned shoebox room `[0, Lx] × [0, Ly] × [0, Lz]` (m).
///
/// The walls are the planes x = 0, x = Lx, y = 0, y = Ly, z = 0 (floor) and z = Lz
/// (ceiling), in that order in [`Room::walls`]. Each wall has an energy absorption α
/// (broadband or per octave band); its image-source amplitude factor is β = √(1 − α).
/// Occluders are convex obstacles inside the room that attenuate the paths they cut
/// (see [`Occluder`]).
#[derive(Debug, Clone)]
pub struct Room {
    /// Size `[Lx, Ly, Lz]` (m), each in `[MIN_ROOM_SIZE_M, MAX_ROOM_SIZE_M]`.
    pub size_m: [f64; 3],
    /// Energy absorption of the walls x=0, x=Lx, y=0, y=Ly, z=0 (floor), z=Lz (ceiling).
    pub walls: [Absorption; 6],
    /// Convex obstacles (furniture, the robot body).
    pub occluders: Vec<Occluder>,
}

impl Room {
    /// A shoebox with the same absorption on all six walls and no occluders.
    pub fn shoebox(size: [f64; 3], absorption: impl Into<Absorption>) -> Self {
        Room {
            size_m: size,
            walls: [absorption.into(); 6],
            occluders: Vec::new(),
        }
    }

    /// Volume V = Lx Ly Lz (m³).
    pub fn volume(&self) -> f64 {
        self.size_m[0] * self.size_m[1] * self.size_m[2]
    }

    /// Area (m²) of each wall, in the order of [`Room::walls`].
    pub fn wall_areas(&self) -> [f64; 6] {
        let [x, y, z] = self.size_m;
        [y * z, y * z, x * z, x * z, x * y, x * y]
    }

    /// Total surface S = 2 (Lx Ly + Lx Lz + Ly Lz) (m²).
    pub fn surface(&self) -> f64 {
        self.wall_areas().iter().sum()
    }

    /// Whether any wall's absorption varies across bands.
    pub fn is_frequency_dependent(&self) -> bool {
        self.walls.iter().any(|w| !w.is_flat())
            || self.occluders.iter().any(|o| !o.transmission.is_flat())
    }

    /// Checks size, absorption and occluders.
    pub fn validate(&self) -> Result<()> {
        for (i, &l) in self.size_m.iter().enumerate() {
            positive(format!("room.size_m[{i}]"), l)?;
            if l < MIN_ROOM_SIZE_M {
                return Err(SimError::InvalidField {
                    field: format!("room.size_m[{i}]"),
                    value: l,
                    reason: "must be at least MIN_ROOM_SIZE_M = 0.1 m",
                });
            }
            if l > MAX_ROOM_SIZE_M {
                return Err(SimError::TooLarge {
                    field: format!("room.size_m[{i}]"),
                    value: l,
                    limit: MAX_ROOM_SIZE_M,
                });
            }
        }
        for (i, w) in self.walls.iter().enumerate() {
            w.validate(&format!("room.walls[{i}]"))?;
        }
        for (i, o) in self.occluders.iter().enumerate() {
            o.validate(&format!("room.occluders[{i}]"))?;
        }
        Ok(())
    }

    /// Checks that `p` lies inside the room (boundary included) and outside every occluder.
    pub fn check_point(&self, field: &str, p: [f64; 3]) -> Result<()> {
        for (i, &v) in p.iter().enumerate() {
            crate::error::finite(format!("{field}[{i}]"), v)?;
        }
        if (0..3).any(|i| p[i] < 0.0 || p[i] > self.size_m[i]) {
            return Err(SimError::OutsideRoom {
                field: field.into(),
                position: p,
                size: self.size_m,
            });
        }
        for (i, o) in self.occluders.iter().enumerate() {
            if o.contains(p) {
                return Err(SimError::InsideOccluder {
                    field: field.into(),
                    position: p,
                    occluder: i,
                });
            }
        }
        Ok(())
    }
}
