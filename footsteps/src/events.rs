//! Footstep events: where and when each foot hits the floor.

use crate::Style;
use serde::{Deserialize, Serialize};

/// Which foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Foot {
    /// Left foot (placed to the left of the direction of travel).
    Left,
    /// Right foot.
    Right,
}

impl Foot {
    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::Left => Foot::Right,
            Foot::Right => Foot::Left,
        }
    }

    /// +1 for left, −1 for right: the sign of the lateral offset from the path.
    pub fn side(self) -> f64 {
        match self {
            Foot::Left => 1.0,
            Foot::Right => -1.0,
        }
    }
}

/// One footstep: the sound event the generator renders at `position_m` from `onset_s`.
///
/// Convention: a step moves the body from one path sample to the next; its foot lands at the
/// end of that interval, beside the path (±step width / 2, left foot on the left), so the
/// foot position minus the lateral offset is the body position at the onset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Footstep {
    /// Index of the step within its walk (0, 1, 2, …); with the master seed and
    /// [`Footstep::walker`] it keys the step's sound RNG (`sound::step_rng`).
    pub index: u64,
    /// Which walker (person) took it.
    pub walker: u64,
    /// Time of floor contact (start of the sound), seconds from the start of the walk.
    pub onset_s: f64,
    /// Floor contact point, world metres; z = 0 (the sound comes from the floor contact).
    pub position_m: [f64; 3],
    /// Which foot.
    pub foot: Foot,
    /// The walking style (drives the sound's sub-event mix and level).
    pub style: Style,
    /// Heading of the step, radians from world +x toward +y.
    pub heading_rad: f64,
    /// Body speed over the step that ended at this contact, m/s.
    pub speed_m_s: f64,
    /// Length of that step, metres.
    pub step_length_m: f64,
}

/// The footstep synthesiser's floor type for a room's floor material (carpets → carpet,
/// wood → wood, linoleum → linoleum, tile/marble → tile, everything else → concrete).
pub fn sound_floor(material: sneak_scenes::Material) -> crate::sound::Floor {
    use crate::sound::Floor;
    use sneak_scenes::FloorClass;
    match material.floor_class() {
        FloorClass::Carpet => Floor::Carpet,
        FloorClass::Wood => Floor::Wood,
        FloorClass::Linoleum => Floor::Linoleum,
        FloorClass::Tile => Floor::Tile,
        FloorClass::Concrete => Floor::Concrete,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_floor_material_maps_to_a_sound_floor_of_the_same_name() {
        for m in sneak_scenes::Material::ALL {
            assert_eq!(sound_floor(m).name(), m.floor_class().name());
        }
    }
}
