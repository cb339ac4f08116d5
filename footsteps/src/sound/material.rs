//! Floor materials and shoe types, and the acoustic parameters the synthesis takes from them.
//!
//! The parameter tables are engineering estimates (reference notes §1.3 "Floor/shoe
//! character": a hard heel on a hard floor gives a bright click with strong 1–8 kHz content;
//! sneakers on wood a dull thud below 1 kHz; carpet attenuates everything above about 1 kHz and
//! leaves mostly scuff). They are documented in `docs/footsteps-sound.md`.

use super::error::SoundError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The floor the person walks on.
///
/// Names (for [`FromStr`], [`Display`](fmt::Display) and serde) are lowercase: `carpet`,
/// `wood`, `concrete`, `linoleum`, `tile`.
///
/// ```
/// use sneak_footsteps::sound::Floor;
/// assert_eq!("Tile".parse::<Floor>().unwrap(), Floor::Tile);
/// assert_eq!(Floor::Carpet.to_string(), "carpet");
/// assert!("grass".parse::<Floor>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Floor {
    /// Carpet on a screed: heavily damped impact, high frequencies absorbed.
    Carpet,
    /// Suspended timber floor: low, ringing modes.
    Wood,
    /// Bare concrete slab: stiff, bright click, gritty scuff.
    Concrete,
    /// Linoleum/vinyl on a screed: softer surface, squeaky for sneakers.
    Linoleum,
    /// Ceramic tile on concrete: the brightest floor.
    Tile,
}

impl Floor {
    /// All floors.
    pub const ALL: [Floor; 5] = [
        Floor::Carpet,
        Floor::Wood,
        Floor::Concrete,
        Floor::Linoleum,
        Floor::Tile,
    ];

    /// The lowercase name.
    pub fn name(self) -> &'static str {
        match self {
            Floor::Carpet => "carpet",
            Floor::Wood => "wood",
            Floor::Concrete => "concrete",
            Floor::Linoleum => "linoleum",
            Floor::Tile => "tile",
        }
    }

    pub(crate) fn acoustics(self) -> &'static FloorAcoustics {
        match self {
            Floor::Carpet => &CARPET,
            Floor::Wood => &WOOD,
            Floor::Concrete => &CONCRETE,
            Floor::Linoleum => &LINOLEUM,
            Floor::Tile => &TILE,
        }
    }
}

impl fmt::Display for Floor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Floor {
    type Err = SoundError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Floor::ALL
            .into_iter()
            .find(|fl| fl.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| SoundError::UnknownFloor(s.to_string()))
    }
}

/// What the person wears on their feet.
///
/// Names are kebab-case: `hard-sole`, `sneaker`, `socks` (`hard_sole` is also accepted by
/// [`FromStr`]).
///
/// ```
/// use sneak_footsteps::sound::Shoe;
/// assert_eq!("hard-sole".parse::<Shoe>().unwrap(), Shoe::HardSole);
/// assert_eq!(Shoe::HardSole.to_string(), "hard-sole");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shoe {
    /// Leather or hard rubber heel: short contact, bright heel click.
    HardSole,
    /// Soft foam sole: longer contact, dull thud, occasional squeak on smooth floors.
    Sneaker,
    /// Socks or bare feet: the longest contact, quietest impact and scuff.
    Socks,
}

impl Shoe {
    /// All shoes.
    pub const ALL: [Shoe; 3] = [Shoe::HardSole, Shoe::Sneaker, Shoe::Socks];

    /// The kebab-case name.
    pub fn name(self) -> &'static str {
        match self {
            Shoe::HardSole => "hard-sole",
            Shoe::Sneaker => "sneaker",
            Shoe::Socks => "socks",
        }
    }

    pub(crate) fn acoustics(self) -> &'static ShoeAcoustics {
        match self {
            Shoe::HardSole => &HARD_SOLE,
            Shoe::Sneaker => &SNEAKER,
            Shoe::Socks => &SOCKS,
        }
    }
}

impl fmt::Display for Shoe {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Shoe {
    type Err = SoundError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim().replace('_', "-");
        Shoe::ALL
            .into_iter()
            .find(|sh| sh.name().eq_ignore_ascii_case(&t))
            .ok_or_else(|| SoundError::UnknownShoe(s.to_string()))
    }
}

/// One floor mode: frequency, 60 dB decay time, relative amplitude.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mode {
    pub freq_hz: f64,
    pub t60_s: f64,
    pub gain: f32,
}

const fn m(freq_hz: f64, t60_s: f64, gain: f32) -> Mode {
    Mode {
        freq_hz,
        t60_s,
        gain,
    }
}

/// What a floor does to a step.
#[derive(Clone, Debug)]
pub(crate) struct FloorAcoustics {
    /// Modes the heel/toe impacts excite.
    pub modes: &'static [Mode],
    /// Impact peak offset, dB, relative to the reference floor (wood).
    pub impact_gain_db: f32,
    /// How much of the shoe's heel click the floor lets through (0 soft … 1 rigid).
    pub hardness: f32,
    /// Scuff noise band: high-pass corner, Hz.
    pub scuff_hp_hz: f64,
    /// Scuff noise band: low-pass corner, Hz.
    pub scuff_lp_hz: f64,
    /// Scuff RMS offset, dB, relative to wood.
    pub scuff_gain_db: f32,
    /// Corner of a 4th-order low-pass over the whole step (surface absorption), Hz; `None` = none.
    pub hf_cut_hz: Option<f64>,
    /// Chance factor of a stick-slip squeak (multiplied by the shoe's).
    pub squeak: f32,
}

static CARPET: FloorAcoustics = FloorAcoustics {
    modes: &[
        m(50.0, 0.03, 1.0),
        m(150.0, 0.02, 0.6),
        m(400.0, 0.012, 0.3),
        m(900.0, 0.008, 0.1),
    ],
    impact_gain_db: -10.0,
    hardness: 0.05,
    scuff_hp_hz: 400.0,
    scuff_lp_hz: 1800.0,
    scuff_gain_db: -3.0,
    hf_cut_hz: Some(1200.0),
    squeak: 0.0,
};

static WOOD: FloorAcoustics = FloorAcoustics {
    modes: &[
        m(70.0, 0.12, 1.0),
        m(140.0, 0.09, 0.7),
        m(260.0, 0.07, 0.6),
        m(480.0, 0.05, 0.4),
        m(950.0, 0.03, 0.25),
        m(2100.0, 0.015, 0.12),
        m(4200.0, 0.008, 0.06),
    ],
    impact_gain_db: 0.0,
    hardness: 0.6,
    scuff_hp_hz: 600.0,
    scuff_lp_hz: 6000.0,
    scuff_gain_db: 0.0,
    hf_cut_hz: Some(12_000.0),
    squeak: 0.15,
};

static CONCRETE: FloorAcoustics = FloorAcoustics {
    modes: &[
        m(55.0, 0.05, 0.6),
        m(180.0, 0.03, 0.5),
        m(650.0, 0.02, 0.35),
        m(1700.0, 0.012, 0.3),
        m(3400.0, 0.008, 0.25),
        m(6200.0, 0.005, 0.2),
    ],
    impact_gain_db: 1.0,
    hardness: 1.0,
    scuff_hp_hz: 700.0,
    scuff_lp_hz: 10_000.0,
    scuff_gain_db: 1.0,
    hf_cut_hz: None,
    squeak: 0.03,
};

static LINOLEUM: FloorAcoustics = FloorAcoustics {
    modes: &[
        m(60.0, 0.04, 0.7),
        m(190.0, 0.03, 0.55),
        m(600.0, 0.02, 0.35),
        m(1500.0, 0.01, 0.15),
        m(3200.0, 0.006, 0.08),
    ],
    impact_gain_db: -2.0,
    hardness: 0.4,
    scuff_hp_hz: 600.0,
    scuff_lp_hz: 7000.0,
    scuff_gain_db: -1.0,
    hf_cut_hz: Some(9000.0),
    squeak: 0.3,
};

static TILE: FloorAcoustics = FloorAcoustics {
    modes: &[
        m(60.0, 0.05, 0.5),
        m(200.0, 0.03, 0.45),
        m(900.0, 0.02, 0.35),
        m(2600.0, 0.015, 0.35),
        m(4800.0, 0.01, 0.3),
        m(7800.0, 0.006, 0.25),
    ],
    impact_gain_db: 2.0,
    hardness: 1.0,
    scuff_hp_hz: 800.0,
    scuff_lp_hz: 10_000.0,
    scuff_gain_db: 0.0,
    hf_cut_hz: None,
    squeak: 0.15,
};

/// What a shoe does to a step.
#[derive(Clone, Debug)]
pub(crate) struct ShoeAcoustics {
    /// Heel contact (force-pulse) duration range, s, before the style's `contact_scale`.
    pub contact_s: [f64; 2],
    /// Impact peak offset, dB, relative to the reference shoe (sneaker).
    pub impact_gain_db: f32,
    /// Peak of the heel click relative to the modal impact peak, on a rigid floor.
    pub click_rel: f32,
    /// Scuff RMS offset, dB, relative to sneaker.
    pub scuff_gain_db: f32,
    /// Multiplier on the floor's scuff low-pass corner (soft fabric is duller).
    pub scuff_lp_scale: f64,
    /// Chance factor of a stick-slip squeak (multiplied by the floor's).
    pub squeak: f32,
}

static HARD_SOLE: ShoeAcoustics = ShoeAcoustics {
    contact_s: [0.0008, 0.0015],
    impact_gain_db: 5.0,
    click_rel: 0.5,
    scuff_gain_db: 1.0,
    scuff_lp_scale: 1.2,
    squeak: 0.2,
};

static SNEAKER: ShoeAcoustics = ShoeAcoustics {
    contact_s: [0.0025, 0.004],
    impact_gain_db: 0.0,
    click_rel: 0.08,
    scuff_gain_db: 0.0,
    scuff_lp_scale: 1.0,
    squeak: 1.0,
};

static SOCKS: ShoeAcoustics = ShoeAcoustics {
    contact_s: [0.005, 0.008],
    impact_gain_db: -8.0,
    click_rel: 0.0,
    scuff_gain_db: -5.0,
    scuff_lp_scale: 0.5,
    squeak: 0.0,
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for f in Floor::ALL {
            assert_eq!(f.name().parse::<Floor>().unwrap(), f);
        }
        for s in Shoe::ALL {
            assert_eq!(s.name().parse::<Shoe>().unwrap(), s);
        }
        assert_eq!("hard_sole".parse::<Shoe>().unwrap(), Shoe::HardSole);
        assert!(matches!("boots".parse::<Shoe>(), Err(SoundError::UnknownShoe(s)) if s == "boots"));
    }
}
