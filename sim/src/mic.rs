//! Receivers: first-order (cardioid-family) directivity and orientation.

use crate::band::{N_BANDS, OCTAVE_BANDS_HZ};
use crate::error::{Result, SimError, finite};

/// Largest accepted |[`Mic::gain`]|: 10⁶ (120 dB). Larger gains overflow the `f32` samples of
/// a RIR to ±inf (an arrival of amplitude up to 100 /m times the gain, summed over images).
pub const MAX_MIC_GAIN: f64 = 1e6;

/// First-order directivity pattern `g(θ) = p + (1 − p) cos θ`, **signed** (the rear lobe
/// of a figure-8 or hypercardioid is negative, as in rir-generator and pyroomacoustics).
///
/// θ is the angle between the look vector and the direction towards the (image) source.
/// `p = 1` is omnidirectional, `p = 0.5` a cardioid (null directly behind), `p = 0` a
/// figure-8. Any `p` in [0, 1] is accepted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Directivity {
    /// Omnidirectional weight p ∈ [0, 1].
    pub p: f64,
}

impl Directivity {
    /// p = 1.
    pub const OMNI: Directivity = Directivity { p: 1.0 };
    /// p = 0.75.
    pub const SUBCARDIOID: Directivity = Directivity { p: 0.75 };
    /// p = 0.5.
    pub const CARDIOID: Directivity = Directivity { p: 0.5 };
    /// p = 0.37 (≈ maximum front-to-back ratio).
    pub const SUPERCARDIOID: Directivity = Directivity { p: 0.37 };
    /// p = 0.25 (≈ maximum directivity factor).
    pub const HYPERCARDIOID: Directivity = Directivity { p: 0.25 };
    /// p = 0 (bidirectional).
    pub const FIGURE8: Directivity = Directivity { p: 0.0 };

    /// The named patterns, by the lowercase names layout and RIR files use (the one table of
    /// them: `sneak-scenes`' `Pattern` and `sneak-gen rir` read it).
    pub const NAMED: [(&'static str, Directivity); 6] = [
        ("omni", Directivity::OMNI),
        ("subcardioid", Directivity::SUBCARDIOID),
        ("cardioid", Directivity::CARDIOID),
        ("supercardioid", Directivity::SUPERCARDIOID),
        ("hypercardioid", Directivity::HYPERCARDIOID),
        ("figure8", Directivity::FIGURE8),
    ];

    /// The pattern called `name` in [`Directivity::NAMED`], if any.
    pub fn from_name(name: &str) -> Option<Directivity> {
        Self::NAMED
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, d)| *d)
    }

    /// Gain for `cos_theta` = cos of the angle between look vector and arrival direction.
    #[inline]
    pub fn gain(&self, cos_theta: f64) -> f64 {
        self.p + (1.0 - self.p) * cos_theta
    }

    /// Mean of g² over the sphere, `p² + (1 − p)²/3`: the diffuse-field energy gain.
    pub fn diffuse_energy_gain(&self) -> f64 {
        self.p * self.p + (1.0 - self.p) * (1.0 - self.p) / 3.0
    }

    /// Checks p ∈ [0, 1].
    pub fn validate(&self, field: &str) -> Result<()> {
        crate::error::unit(format!("{field}.p"), self.p)
    }
}

/// Unit look vector for `azimuth` (rad, from +x toward +y) and `elevation` (rad, from the
/// horizontal plane): `(cos el cos az, cos el sin az, sin el)`.
pub fn look_vector(azimuth: f64, elevation: f64) -> [f64; 3] {
    let (se, ce) = elevation.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    [ce * ca, ce * sa, se]
}

/// A real capsule's departure from its nominal pattern and flat response, per octave band of
/// [`OCTAVE_BANDS_HZ`]: band b hears `gain[b] · (p[b] + (1 − p[b]) cos θ)` in place of the
/// broadband `p + (1 − p) cos θ`. Pressure-gradient capsules turn towards omni in the bass
/// and narrow in the treble, and two capsules of one model differ by a dB or so per band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapsuleBands {
    /// Omnidirectional weight per band, each in [0, 1].
    pub p: [f64; N_BANDS],
    /// Linear gain per band (the frequency response; 1 = flat).
    pub gain: [f64; N_BANDS],
}

impl CapsuleBands {
    /// The nominal capsule of pattern `d`: `p` in every band, flat.
    pub fn nominal(d: Directivity) -> Self {
        CapsuleBands {
            p: [d.p; N_BANDS],
            gain: [1.0; N_BANDS],
        }
    }

    /// Checks every band's `p` ∈ [0, 1] and gain (finite, |g| ≤ [`MAX_MIC_GAIN`]).
    pub fn validate(&self, field: &str) -> Result<()> {
        for (b, hz) in OCTAVE_BANDS_HZ.iter().enumerate() {
            crate::error::unit(format!("{field}.p[{b}] ({hz} Hz)"), self.p[b])?;
            let g = format!("{field}.gain[{b}] ({hz} Hz)");
            finite(g.clone(), self.gain[b])?;
            if self.gain[b].abs() > MAX_MIC_GAIN {
                return Err(SimError::InvalidField {
                    field: g,
                    value: self.gain[b],
                    reason: "must be within ±MAX_MIC_GAIN = 1e6 (120 dB)",
                });
            }
        }
        Ok(())
    }
}

/// A microphone: position, pattern, orientation and linear gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mic {
    /// Position (m), inside the room and outside occluders.
    pub position_m: [f64; 3],
    /// Pattern `p + (1 − p) cos θ`.
    pub directivity: Directivity,
    /// Look azimuth (rad), from +x toward +y.
    pub azimuth_rad: f64,
    /// Look elevation (rad), from the horizontal plane (positive up).
    pub elevation_rad: f64,
    /// Linear gain applied to every arrival (1 = none).
    pub gain: f64,
    /// Per-band pattern and response replacing `directivity` band by band (`None`: the ideal
    /// capsule). Forces the per-band render.
    pub bands: Option<CapsuleBands>,
}

impl Mic {
    /// An omnidirectional mic of unit gain at `position` (m).
    pub fn omni(position: [f64; 3]) -> Self {
        Mic {
            position_m: position,
            directivity: Directivity::OMNI,
            azimuth_rad: 0.0,
            elevation_rad: 0.0,
            gain: 1.0,
            bands: None,
        }
    }

    /// A mic of pattern `directivity` looking at `azimuth`, `elevation` (rad).
    pub fn new(position: [f64; 3], directivity: Directivity, azimuth: f64, elevation: f64) -> Self {
        Mic {
            position_m: position,
            directivity,
            azimuth_rad: azimuth,
            elevation_rad: elevation,
            gain: 1.0,
            bands: None,
        }
    }

    /// Unit look vector (see [`look_vector`]).
    pub fn look(&self) -> [f64; 3] {
        look_vector(self.azimuth_rad, self.elevation_rad)
    }

    /// Checks the pattern, angles and gain (the position is checked against the room by
    /// [`crate::Room::check_point`]).
    pub fn validate(&self, field: &str) -> Result<()> {
        self.directivity.validate(&format!("{field}.directivity"))?;
        finite(format!("{field}.azimuth_rad"), self.azimuth_rad)?;
        finite(format!("{field}.elevation_rad"), self.elevation_rad)?;
        finite(format!("{field}.gain"), self.gain)?;
        if let Some(b) = &self.bands {
            b.validate(&format!("{field}.bands"))?;
        }
        if self.gain.abs() > MAX_MIC_GAIN {
            return Err(SimError::InvalidField {
                field: format!("{field}.gain"),
                value: self.gain,
                reason: "must be within ±MAX_MIC_GAIN = 1e6 (120 dB)",
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by sneak-fuzz (rir, seed 1, input 48): a finite but huge gain (−1.8e308) was
    /// accepted and overflowed the f32 RIR to −inf.
    #[test]
    fn a_huge_gain_is_refused_by_name() {
        let mut m = Mic::omni([1.0, 1.0, 1.0]);
        m.gain = -f64::MAX;
        let e = m.validate("mics[3]").unwrap_err().to_string();
        assert!(
            e.contains("mics[3].gain") && e.contains("MAX_MIC_GAIN"),
            "{e}"
        );
        m.gain = -MAX_MIC_GAIN;
        assert!(m.validate("mics[3]").is_ok());
        m.gain = 0.0;
        assert!(m.validate("mics[3]").is_ok());
    }
}
