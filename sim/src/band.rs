//! Octave bands and per-band quantities (absorption, transmission, air attenuation).

use crate::error::{Result, unit};

/// Centre frequencies (Hz) of the seven octave bands used throughout the crate.
pub const OCTAVE_BANDS_HZ: [f64; 7] = [125., 250., 500., 1000., 2000., 4000., 8000.];

/// Number of octave bands.
pub const N_BANDS: usize = OCTAVE_BANDS_HZ.len();

/// One value per octave band of [`OCTAVE_BANDS_HZ`] (125 Hz … 8 kHz).
///
/// What the values mean depends on the field: energy absorption α, energy transmission τ,
/// air attenuation m (1/m)… Below 125 Hz the 125 Hz value applies, above 8 kHz the 8 kHz
/// value (see [`crate::details::crossover`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bands(pub [f64; N_BANDS]);

impl Bands {
    /// The same value in every band.
    pub const fn splat(v: f64) -> Self {
        Bands([v; N_BANDS])
    }

    /// Whether all bands hold the same value (so a broadband render is exact).
    pub fn is_flat(&self) -> bool {
        self.0.iter().all(|&v| v == self.0[0])
    }

    /// Applies `f` to every band.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> Self {
        Bands(self.0.map(f))
    }

    /// Arithmetic mean over the bands.
    pub fn mean(&self) -> f64 {
        self.0.iter().sum::<f64>() / N_BANDS as f64
    }

    /// Checks that every band lies in `[0, 1]`; `field` names the field in the error.
    pub fn validate_unit(&self, field: &str) -> Result<()> {
        for (b, &v) in self.0.iter().enumerate() {
            unit(format!("{field}[{b}]"), v)?;
        }
        Ok(())
    }
}

/// Energy absorption coefficient α ∈ [0, 1] of a surface, broadband or per octave band.
///
/// A wall reflects a fraction `1 − α` of the incident energy, so the pressure
/// reflection coefficient used for the image amplitudes is **β = √(1 − α)**
/// (Allen & Berkley 1979; the same rule as rir-generator and pyroomacoustics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Absorption {
    /// The same α in every band.
    Scalar(f64),
    /// One α per octave band of [`OCTAVE_BANDS_HZ`].
    Bands(Bands),
}

impl Absorption {
    /// α per band.
    pub fn bands(&self) -> Bands {
        match *self {
            Absorption::Scalar(a) => Bands::splat(a),
            Absorption::Bands(b) => b,
        }
    }

    /// Pressure reflection coefficient β = √(1 − α) per band.
    pub fn reflection(&self) -> Bands {
        self.bands().map(|a| (1.0 - a).max(0.0).sqrt())
    }

    /// Whether the absorption is the same in all bands.
    pub fn is_flat(&self) -> bool {
        self.bands().is_flat()
    }

    /// Checks α ∈ [0, 1] in every band.
    pub fn validate(&self, field: &str) -> Result<()> {
        match self {
            Absorption::Scalar(a) => unit(field, *a),
            Absorption::Bands(b) => b.validate_unit(field),
        }
    }
}

impl From<f64> for Absorption {
    fn from(a: f64) -> Self {
        Absorption::Scalar(a)
    }
}

/// Air attenuation (1/m, energy) at 20 °C and 30–50 % relative humidity per octave band,
/// pyroomacoustics' `20C_30-50%` table. A path of length d is attenuated in amplitude by
/// `exp(−m d / 2)`.
pub const AIR_ATTENUATION_20C: Bands =
    Bands([0.1e-3, 0.3e-3, 0.6e-3, 1.0e-3, 1.9e-3, 5.8e-3, 20.3e-3]);
