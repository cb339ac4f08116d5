//! Surface materials and their octave-band absorption coefficients.
//!
//! # Source of the figures
//!
//! Every coefficient below is the random-incidence energy absorption coefficient α of the
//! material at the octave bands 125, 250, 500, 1000, 2000, 4000 and 8000 Hz, taken from the
//! annex of M. Vorländer, *Auralization: Fundamentals of Acoustics, Modelling, Simulation,
//! Algorithms and Acoustic Virtual Reality*, Springer, 1st ed. 2008, as transcribed in
//! pyroomacoustics' `pyroomacoustics/data/materials.json` (entry names given per material).
//! Where the annex stops at 4 kHz (six values), the 4 kHz value is repeated at 8 kHz; those
//! entries are marked "(8 kHz = 4 kHz)" in [`Material::description`].

use crate::error::SceneError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Octave-band centre frequencies of every absorption table in this crate, Hz.
pub const BAND_CENTRES_HZ: [f64; 7] = [125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0];

/// Where in a room a material may plausibly be used; drives domain randomisation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Surface {
    /// The floor (also what the footsteps hit).
    Floor,
    /// The four side walls.
    Wall,
    /// The ceiling.
    Ceiling,
}

/// A surface material from the built-in table (see the module docs for the source).
///
/// Serialised in `snake_case` (`carpet_thin`, `painted_brick`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Material {
    /// Hard surfaces average: brick, plaster, hard floors (`hard_surface`).
    HardSurface,
    /// Rendered brickwork / plaster on brick (`brickwork`).
    Plaster,
    /// Smooth painted brickwork, flush pointing (`smooth_brickwork_flush_pointing`).
    PaintedBrick,
    /// Rough concrete (`rough_concrete`).
    RoughConcrete,
    /// Smooth unpainted concrete (`unpainted_concrete`).
    SmoothConcrete,
    /// Concrete floor (`concrete_floor`).
    ConcreteFloor,
    /// Marble floor (`marble_floor`).
    MarbleFloor,
    /// Smooth ceramic tiles (`ceramic_tiles`).
    CeramicTiles,
    /// Painted double plasterboard / drywall on a steel frame (`plasterboard`).
    Drywall,
    /// 12 mm wooden lining on a frame (`wooden_lining`).
    WoodPanelling,
    /// Single 3 mm glass pane (`glass_3mm`).
    Glass,
    /// Double glazing, > 30 mm gap (`double_glazing_30mm`).
    DoubleGlazing,
    /// Wood floor, 16 mm on 40 mm studs (`wood_16mm`).
    WoodFloor,
    /// Stage floor, two layers of 27 mm wood over air (`stage_floor`).
    StageFloor,
    /// Linoleum, rubber or cork tile on concrete (`linoleum_on_concrete`).
    Linoleum,
    /// Thin carpet cemented to concrete (`carpet_thin`).
    CarpetThin,
    /// 6 mm pile carpet on closed-cell foam (`carpet_6mm_closed_cell_foam`).
    Carpet,
    /// 9 mm tufted pile carpet on felt underlay (`carpet_tufted_9m`).
    CarpetThick,
    /// Cotton curtains, 0.5 kg/m², draped, 130 mm from the wall (`curtains_cotton_0.5`).
    Curtains,
    /// Tight velvet curtains (`curtains_velvet`).
    VelvetCurtains,
    /// Fissured mineral ceiling tile (`ceiling_fissured_tile`).
    AcousticTile,
    /// Perforated gypsum board ceiling, 300 mm plenum (`ceiling_perforated_gypsum_board`).
    PerforatedGypsumCeiling,
    /// Plasterboard ceiling on battens (`ceiling_plasterboard`).
    PlasterboardCeiling,
}

impl Material {
    /// Every material, in table order.
    pub const ALL: [Material; 23] = [
        Material::HardSurface,
        Material::Plaster,
        Material::PaintedBrick,
        Material::RoughConcrete,
        Material::SmoothConcrete,
        Material::ConcreteFloor,
        Material::MarbleFloor,
        Material::CeramicTiles,
        Material::Drywall,
        Material::WoodPanelling,
        Material::Glass,
        Material::DoubleGlazing,
        Material::WoodFloor,
        Material::StageFloor,
        Material::Linoleum,
        Material::CarpetThin,
        Material::Carpet,
        Material::CarpetThick,
        Material::Curtains,
        Material::VelvetCurtains,
        Material::AcousticTile,
        Material::PerforatedGypsumCeiling,
        Material::PlasterboardCeiling,
    ];

    /// Energy absorption coefficient per octave band ([`BAND_CENTRES_HZ`]), 0..1.
    pub fn absorption(self) -> [f64; 7] {
        use Material::*;
        match self {
            HardSurface => [0.02, 0.02, 0.03, 0.03, 0.04, 0.05, 0.05],
            Plaster => [0.01, 0.02, 0.02, 0.03, 0.03, 0.04, 0.04],
            PaintedBrick => [0.01, 0.01, 0.02, 0.02, 0.02, 0.02, 0.02],
            RoughConcrete => [0.02, 0.03, 0.03, 0.03, 0.04, 0.07, 0.07],
            SmoothConcrete => [0.01, 0.01, 0.02, 0.02, 0.02, 0.05, 0.05],
            ConcreteFloor => [0.01, 0.03, 0.05, 0.02, 0.02, 0.02, 0.02],
            MarbleFloor => [0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.02],
            CeramicTiles => [0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.02],
            Drywall => [0.15, 0.10, 0.06, 0.04, 0.04, 0.05, 0.05],
            WoodPanelling => [0.27, 0.23, 0.22, 0.15, 0.10, 0.07, 0.06],
            Glass => [0.08, 0.04, 0.03, 0.03, 0.02, 0.02, 0.02],
            DoubleGlazing => [0.15, 0.05, 0.03, 0.03, 0.02, 0.02, 0.02],
            WoodFloor => [0.18, 0.12, 0.10, 0.09, 0.08, 0.07, 0.07],
            StageFloor => [0.10, 0.07, 0.06, 0.06, 0.06, 0.06, 0.06],
            Linoleum => [0.02, 0.03, 0.03, 0.03, 0.03, 0.02, 0.02],
            CarpetThin => [0.02, 0.04, 0.08, 0.20, 0.35, 0.40, 0.40],
            Carpet => [0.03, 0.09, 0.25, 0.31, 0.33, 0.44, 0.44],
            CarpetThick => [0.08, 0.08, 0.30, 0.60, 0.75, 0.80, 0.80],
            Curtains => [0.30, 0.45, 0.65, 0.56, 0.59, 0.71, 0.71],
            VelvetCurtains => [0.05, 0.12, 0.35, 0.45, 0.38, 0.36, 0.36],
            AcousticTile => [0.49, 0.53, 0.53, 0.75, 0.92, 0.99, 0.99],
            PerforatedGypsumCeiling => [0.45, 0.55, 0.60, 0.90, 0.86, 0.75, 0.75],
            PlasterboardCeiling => [0.20, 0.15, 0.10, 0.08, 0.04, 0.02, 0.02],
        }
    }

    /// The `snake_case` name used in TOML/JSON and on the command line.
    pub fn name(self) -> &'static str {
        use Material::*;
        match self {
            HardSurface => "hard_surface",
            Plaster => "plaster",
            PaintedBrick => "painted_brick",
            RoughConcrete => "rough_concrete",
            SmoothConcrete => "smooth_concrete",
            ConcreteFloor => "concrete_floor",
            MarbleFloor => "marble_floor",
            CeramicTiles => "ceramic_tiles",
            Drywall => "drywall",
            WoodPanelling => "wood_panelling",
            Glass => "glass",
            DoubleGlazing => "double_glazing",
            WoodFloor => "wood_floor",
            StageFloor => "stage_floor",
            Linoleum => "linoleum",
            CarpetThin => "carpet_thin",
            Carpet => "carpet",
            CarpetThick => "carpet_thick",
            Curtains => "curtains",
            VelvetCurtains => "velvet_curtains",
            AcousticTile => "acoustic_tile",
            PerforatedGypsumCeiling => "perforated_gypsum_ceiling",
            PlasterboardCeiling => "plasterboard_ceiling",
        }
    }

    /// What the material is, and its entry in the source table.
    pub fn description(self) -> &'static str {
        use Material::*;
        match self {
            HardSurface => "walls/hard surfaces average (Vorländer: hard_surface)",
            Plaster => "rendered brickwork, plaster on brick (Vorländer: brickwork)",
            PaintedBrick => "smooth painted brickwork, flush pointing (Vorländer)",
            RoughConcrete => "rough concrete (Vorländer)",
            SmoothConcrete => "smooth unpainted concrete (Vorländer)",
            ConcreteFloor => "concrete floor (Vorländer)",
            MarbleFloor => "marble floor (Vorländer)",
            CeramicTiles => "ceramic tiles, smooth surface (Vorländer)",
            Drywall => "2 x 13 mm plasterboard on steel frame, painted (Vorländer: plasterboard)",
            WoodPanelling => "wooden lining, 12 mm on frame (Vorländer)",
            Glass => "single pane of glass, 3 mm (Vorländer)",
            DoubleGlazing => "double glazing, > 30 mm gap (Vorländer)",
            WoodFloor => "16 mm wood on 40 mm studs (Vorländer: wood_16mm)",
            StageFloor => "wood stage floor, 2 x 27 mm over air (Vorländer) (8 kHz = 4 kHz)",
            Linoleum => "linoleum/rubber/cork tile on concrete (Vorländer) (8 kHz = 4 kHz)",
            CarpetThin => "thin carpet cemented to concrete (Vorländer) (8 kHz = 4 kHz)",
            Carpet => "6 mm pile carpet on closed-cell foam (Vorländer)",
            CarpetThick => "9 mm tufted pile carpet on felt underlay (Vorländer)",
            Curtains => "cotton curtains 0.5 kg/m2 draped, 130 mm from wall (Vorländer)",
            VelvetCurtains => "tight velvet curtains (Vorländer)",
            AcousticTile => "fissured ceiling tile (Vorländer) (8 kHz = 4 kHz)",
            PerforatedGypsumCeiling => {
                "perforated 27 mm gypsum board, 300 mm plenum (Vorländer) (8 kHz = 4 kHz)"
            }
            PlasterboardCeiling => {
                "plasterboard ceiling on battens, large air space (Vorländer) (8 kHz = 4 kHz)"
            }
        }
    }

    /// Whether the material may be drawn for `surface` during randomisation.
    pub fn suits(self, surface: Surface) -> bool {
        use Material::*;
        match surface {
            Surface::Floor => matches!(
                self,
                ConcreteFloor
                    | MarbleFloor
                    | CeramicTiles
                    | WoodFloor
                    | StageFloor
                    | Linoleum
                    | CarpetThin
                    | Carpet
                    | CarpetThick
                    | SmoothConcrete
            ),
            Surface::Wall => matches!(
                self,
                HardSurface
                    | Plaster
                    | PaintedBrick
                    | RoughConcrete
                    | SmoothConcrete
                    | CeramicTiles
                    | Drywall
                    | WoodPanelling
                    | Glass
                    | DoubleGlazing
                    | Curtains
                    | VelvetCurtains
            ),
            Surface::Ceiling => matches!(
                self,
                HardSurface
                    | Plaster
                    | RoughConcrete
                    | SmoothConcrete
                    | Drywall
                    | AcousticTile
                    | PerforatedGypsumCeiling
                    | PlasterboardCeiling
                    | WoodPanelling
            ),
        }
    }

    /// All materials that suit `surface`, in table order.
    pub fn for_surface(surface: Surface) -> Vec<Material> {
        Material::ALL
            .into_iter()
            .filter(|m| m.suits(surface))
            .collect()
    }

    /// The coarse floor class a footstep synthesiser cares about.
    pub fn floor_class(self) -> FloorClass {
        use Material::*;
        match self {
            CarpetThin | Carpet | CarpetThick => FloorClass::Carpet,
            WoodFloor | StageFloor | WoodPanelling => FloorClass::Wood,
            Linoleum => FloorClass::Linoleum,
            CeramicTiles | MarbleFloor => FloorClass::Tile,
            _ => FloorClass::Concrete,
        }
    }
}

/// A coarse floor type for footstep synthesis (the sound side maps it to its own model).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FloorClass {
    /// Any carpet: soft impact, strong HF damping.
    Carpet,
    /// Wooden floors: resonant thud.
    Wood,
    /// Linoleum, vinyl, rubber: hard but damped.
    Linoleum,
    /// Ceramic tile, marble: hard and bright.
    Tile,
    /// Concrete and other massive hard floors.
    Concrete,
}

impl FloorClass {
    /// The `snake_case` name.
    pub fn name(self) -> &'static str {
        match self {
            FloorClass::Carpet => "carpet",
            FloorClass::Wood => "wood",
            FloorClass::Linoleum => "linoleum",
            FloorClass::Tile => "tile",
            FloorClass::Concrete => "concrete",
        }
    }
}

impl fmt::Display for Material {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Material {
    type Err = SceneError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Material::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| SceneError::UnknownMaterial(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_physical_and_names_round_trip() {
        for m in Material::ALL {
            assert!(
                m.absorption().iter().all(|a| (0.0..=1.0).contains(a)),
                "{m}"
            );
            assert_eq!(m.name().parse::<Material>().unwrap(), m);
            let json = serde_json::to_string(&m).unwrap();
            assert_eq!(json, format!("\"{}\"", m.name()));
        }
        for s in [Surface::Floor, Surface::Wall, Surface::Ceiling] {
            assert!(Material::for_surface(s).len() >= 5);
        }
        assert!("lava".parse::<Material>().is_err());
    }
}
