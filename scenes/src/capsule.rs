//! Capsules as they are: each mic's polar pattern and response per octave band, drawn per
//! scene, instead of the ideal first-order pattern at every frequency with a flat response.
//!
//! A pressure-gradient capsule's front-to-back difference needs a path difference that is
//! small against the wavelength, and its body diffracts: real cardioids turn towards omni
//! in the bass and narrow (or grow lobes) in the treble, and two capsules of one model differ
//! by a dB or so per band (manufacturers' polar plots; e.g. the RØDE NT2-A's cardioid at
//! 125 Hz is close to subcardioid). Per capsule and band b of the seven octave bands
//! 125 Hz … 8 kHz, with the nominal omni weight p:
//!
//! `p_b = clamp(p + δ + (1 − p) · β · 2^{−b} − p · ν · 2^{b − 6}, 0, 1)`,
//! `gain_b = ε_b` dB,
//!
//! with β ~ U(`bass_omni`) (towards omni at 125 Hz, half of it an octave up, …), ν ~
//! U(`treble_narrow`) (narrower at 8 kHz, half an octave down, …), δ ~ U(±`pattern_spread`) one
//! per capsule and ε_b ~ U(±`response_db`) per band. All from the scene's own `CAPSULES`
//! stream; off by default.

use crate::error::{Result, check_range, check_span};
use crate::seed::uniform;
use serde::{Deserialize, Serialize};
use sneak_sim::{CapsuleBands, N_BANDS};

/// Ranges of the capsules' departures from the ideal pattern, drawn per scene and mic.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CapsuleConfig {
    /// Draw real capsules (false: every mic is its layout's ideal pattern, flat).
    pub enabled: bool,
    /// Share of the way to omni at 125 Hz (halving per octave up), uniform range.
    pub bass_omni: [f64; 2],
    /// Share of the omni weight lost at 8 kHz (halving per octave down), uniform range.
    pub treble_narrow: [f64; 2],
    /// Per-capsule offset of the omni weight in every band: uniform in ± this.
    pub pattern_spread: f64,
    /// Per-capsule, per-band response: uniform in ± this many dB.
    pub response_db: f64,
}

impl Default for CapsuleConfig {
    fn default() -> Self {
        CapsuleConfig {
            enabled: false,
            bass_omni: [0.1, 0.4],
            treble_narrow: [0.0, 0.3],
            pattern_spread: 0.05,
            response_db: 1.5,
        }
    }
}

impl CapsuleConfig {
    /// Checks the ranges (errors name `capsules.<field>`).
    pub fn validate(&self) -> Result<()> {
        let c = "scene config";
        check_span(
            c,
            "capsules.bass_omni",
            self.bass_omni,
            0.0,
            1.0,
            "ordered [lo, hi] within [0, 1]",
        )?;
        check_span(
            c,
            "capsules.treble_narrow",
            self.treble_narrow,
            0.0,
            1.0,
            "ordered [lo, hi] within [0, 1]",
        )?;
        check_range(
            c,
            "capsules.pattern_spread",
            self.pattern_spread,
            0.0,
            0.5,
            "0..0.5",
        )?;
        check_range(
            c,
            "capsules.response_db",
            self.response_db,
            0.0,
            12.0,
            "0..12 dB",
        )?;
        Ok(())
    }

    /// One capsule of nominal omni weight `p`, drawn from `rng`.
    pub fn draw<R: rand::Rng + ?Sized>(&self, p: f64, rng: &mut R) -> CapsuleResponse {
        let beta = uniform(rng, self.bass_omni);
        let nu = uniform(rng, self.treble_narrow);
        let delta = uniform(rng, [-self.pattern_spread, self.pattern_spread]);
        let mut out = CapsuleResponse {
            p: [p; N_BANDS],
            gain_db: [0.0; N_BANDS],
        };
        for b in 0..N_BANDS {
            let bass = (1.0 - p) * beta * 0.5f64.powi(b as i32);
            let treble = p * nu * 0.5f64.powi((N_BANDS - 1 - b) as i32);
            out.p[b] = (p + delta + bass - treble).clamp(0.0, 1.0);
            out.gain_db[b] = uniform(rng, [-self.response_db, self.response_db]);
        }
        out
    }
}

/// One capsule's pattern and response per octave band (125 Hz … 8 kHz).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapsuleResponse {
    /// Omni weight per band.
    pub p: [f64; N_BANDS],
    /// Response per band (dB re flat).
    pub gain_db: [f64; N_BANDS],
}

impl CapsuleResponse {
    /// The simulator's per-band capsule.
    pub fn to_sim(&self) -> CapsuleBands {
        CapsuleBands {
            p: self.p,
            gain: self.gain_db.map(|g| 10f64.powf(g / 20.0)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// A drawn cardioid is closer to omni in its lowest band than in its highest, its bands
    /// stay patterns (p in [0, 1]) and its response within ± response_db.
    #[test]
    fn a_capsules_bass_is_closer_to_omni_than_its_treble() {
        let cfg = CapsuleConfig {
            enabled: true,
            ..CapsuleConfig::default()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200 {
            let c = cfg.draw(0.5, &mut rng);
            assert!(c.p[0] > c.p[N_BANDS - 1] + 0.04, "{c:?}");
            assert!(c.p.windows(2).all(|w| w[0] >= w[1]), "{c:?}");
            assert!(c.p.iter().all(|p| (0.0..=1.0).contains(p)));
            assert!(c.gain_db.iter().all(|g| g.abs() <= 1.5));
        }
        // Nothing to vary: the nominal pattern, flat.
        let ideal = CapsuleConfig {
            bass_omni: [0.0, 0.0],
            treble_narrow: [0.0, 0.0],
            pattern_spread: 0.0,
            response_db: 0.0,
            ..cfg
        };
        let c = ideal.draw(0.5, &mut rng);
        assert_eq!(c.p, [0.5; N_BANDS]);
        assert_eq!(c.to_sim().gain, [1.0; N_BANDS]);
    }

    #[test]
    fn bad_ranges_are_refused_by_name() {
        let bad = CapsuleConfig {
            bass_omni: [0.5, 0.2],
            ..CapsuleConfig::default()
        };
        assert!(
            bad.validate()
                .unwrap_err()
                .to_string()
                .contains("capsules.bass_omni")
        );
        let loud = CapsuleConfig {
            response_db: 40.0,
            ..CapsuleConfig::default()
        };
        assert!(
            loud.validate()
                .unwrap_err()
                .to_string()
                .contains("capsules.response_db")
        );
    }
}
