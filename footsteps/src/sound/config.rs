//! [`SynthConfig`]: the per-style mix, levels and timing of the footstep synthesis.

use super::error::{Result, SoundError};
use crate::Style;
use serde::{Deserialize, Serialize};

/// How one walking style mixes the sub-events of a step, with their levels and timing.
///
/// Levels are dB SPL (re 20 µPa) at 1 m, free field, for the **reference pair: sneakers on
/// wood**; floors and shoes add their own offsets (see `docs/footsteps-sound.md`). Ranges
/// `[lo, hi]` are drawn uniformly per step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StyleMix {
    /// Peak of the first impact (heel strike; for sneaky/still gait the soft first contact of
    /// the forefoot's outer edge), dB SPL at 1 m. Typical 35–65.
    pub heel_peak_db: f32,
    /// Peak of the second impact (toe/flat-foot slap) relative to the first, dB. Typical −10…+3.
    pub toe_rel_db: f32,
    /// RMS of the scuff (tangential friction noise) over its own duration, dB SPL at 1 m.
    /// Typical 30–40; it changes little with style (Ekimov & Sabatier 2006).
    pub scuff_rms_db: f32,
    /// Delay from the first to the second impact, s. Reference: 0.05–0.15 for normal gait.
    pub heel_toe_gap_s: [f64; 2],
    /// Duration of the scuff, s. Typical 0.1–0.3.
    pub scuff_duration_s: [f64; 2],
    /// Multiplier on the shoe's contact (force-pulse) duration: > 1 is a softer, slower landing
    /// with less high-frequency impact energy. Typical 0.7–3.
    pub contact_scale: f64,
}

/// Everything [`FootstepSynth`](super::FootstepSynth) needs besides the sample rate.
///
/// `Default` gives the numbers of the reference notes (§1.3: heel-to-toe delay 50–150 ms,
/// per-step level jitter ±3 dB, loud impact ≈ +8 dB over normal, sneaky ≈ −16 dB, friction band
/// within a few dB across styles). Serialisable; unknown fields are rejected.
///
/// ```
/// use sneak_footsteps::sound::SynthConfig;
/// let cfg = SynthConfig::default();
/// assert!(cfg.loud.heel_peak_db > cfg.normal.heel_peak_db);
/// assert!(cfg.normal.heel_peak_db > cfg.sneaky.heel_peak_db);
/// cfg.validate().unwrap();
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SynthConfig {
    /// Standing, shifting weight, an occasional step: like sneaky, a little quieter.
    pub still: StyleMix,
    /// Quiet walking: little impact, long soft roll, the scuff remains.
    pub sneaky: StyleMix,
    /// Ordinary walking.
    pub normal: StyleMix,
    /// Stomping.
    pub loud: StyleMix,
    /// Silence before the first impact, s (timing jitter inside the clip). Default 0.002–0.01.
    pub onset_s: [f64; 2],
    /// Per-step level jitter applied to the whole step, ± dB (uniform). Default 3.
    pub step_jitter_db: f32,
    /// Extra independent jitter of each sub-event's level, ± dB (uniform). Default 2.
    pub component_jitter_db: f32,
    /// Relative jitter of every floor-mode frequency, ± fraction (uniform). Default 0.08.
    pub mode_jitter: f64,
    /// Relative jitter of the scuff band corners, ± fraction (uniform). Default 0.15.
    pub band_jitter: f64,
}

impl Default for SynthConfig {
    fn default() -> Self {
        SynthConfig {
            still: StyleMix {
                heel_peak_db: 36.0,
                toe_rel_db: 0.0,
                scuff_rms_db: 33.0,
                heel_toe_gap_s: [0.10, 0.22],
                scuff_duration_s: [0.15, 0.28],
                contact_scale: 3.0,
            },
            sneaky: StyleMix {
                heel_peak_db: 40.0,
                toe_rel_db: 2.0,
                scuff_rms_db: 35.0,
                heel_toe_gap_s: [0.12, 0.22],
                scuff_duration_s: [0.18, 0.28],
                contact_scale: 2.5,
            },
            normal: StyleMix {
                heel_peak_db: 58.0,
                toe_rel_db: -8.0,
                scuff_rms_db: 36.0,
                heel_toe_gap_s: [0.05, 0.15],
                scuff_duration_s: [0.12, 0.22],
                contact_scale: 1.0,
            },
            loud: StyleMix {
                heel_peak_db: 66.0,
                toe_rel_db: -6.0,
                scuff_rms_db: 37.0,
                heel_toe_gap_s: [0.04, 0.10],
                scuff_duration_s: [0.10, 0.18],
                contact_scale: 0.7,
            },
            onset_s: [0.002, 0.01],
            step_jitter_db: 3.0,
            component_jitter_db: 2.0,
            mode_jitter: 0.08,
            band_jitter: 0.15,
        }
    }
}

impl SynthConfig {
    /// The mix for one style.
    pub fn mix(&self, style: Style) -> &StyleMix {
        match style {
            Style::Still => &self.still,
            Style::Sneaky => &self.sneaky,
            Style::Normal => &self.normal,
            Style::Loud => &self.loud,
        }
    }

    /// Checks every field; the error names the first bad one.
    ///
    /// Levels must lie in −20…140 dB SPL, ranges must be ordered and non-negative, durations
    /// at most 0.5 s, jitters non-negative (mode/band jitter below 0.5).
    pub fn validate(&self) -> Result<()> {
        for style in Style::ALL {
            let m = self.mix(style);
            let f = |name: &str| format!("{}.{name}", style.name());
            check_db(&f("heel_peak_db"), m.heel_peak_db, -20.0, 140.0)?;
            check_db(&f("toe_rel_db"), m.toe_rel_db, -60.0, 20.0)?;
            check_db(&f("scuff_rms_db"), m.scuff_rms_db, -20.0, 140.0)?;
            check_range(&f("heel_toe_gap_s"), m.heel_toe_gap_s, 0.0, 0.5)?;
            check_range(&f("scuff_duration_s"), m.scuff_duration_s, 0.005, 0.5)?;
            if !(m.contact_scale.is_finite() && (0.1..=10.0).contains(&m.contact_scale)) {
                return Err(SoundError::config(
                    f("contact_scale"),
                    m.contact_scale,
                    "must lie in 0.1..=10",
                ));
            }
        }
        check_range("onset_s", self.onset_s, 0.0, 0.1)?;
        check_db("step_jitter_db", self.step_jitter_db, 0.0, 20.0)?;
        check_db("component_jitter_db", self.component_jitter_db, 0.0, 20.0)?;
        for (name, v) in [
            ("mode_jitter", self.mode_jitter),
            ("band_jitter", self.band_jitter),
        ] {
            if !(v.is_finite() && (0.0..0.5).contains(&v)) {
                return Err(SoundError::config(name, v, "must lie in 0..0.5"));
            }
        }
        Ok(())
    }
}

fn check_db(field: &str, v: f32, lo: f32, hi: f32) -> Result<()> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(SoundError::config(
            field,
            v,
            "dB value out of its range (levels −20..=140 dB SPL, jitters 0..=20 dB, relative −60..=20 dB)",
        ))
    }
}

fn check_range(field: &str, r: [f64; 2], lo: f64, hi: f64) -> Result<()> {
    if r.iter().all(|v| v.is_finite()) && lo <= r[0] && r[0] <= r[1] && r[1] <= hi {
        Ok(())
    } else {
        Err(SoundError::config(
            field,
            r,
            "range must be [lo, hi] with lo <= hi, inside the field's documented limits (s)",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::de::value::{Error as DeError, MapDeserializer};

    #[test]
    fn default_is_valid_and_bad_fields_are_named() {
        SynthConfig::default().validate().unwrap();
        let mut c = SynthConfig::default();
        c.sneaky.heel_toe_gap_s = [0.2, 0.1];
        let e = c.validate().unwrap_err().to_string();
        assert!(e.contains("sneaky.heel_toe_gap_s"), "{e}");
        let c = SynthConfig {
            mode_jitter: f64::NAN,
            ..SynthConfig::default()
        };
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .contains("mode_jitter")
        );
    }

    #[test]
    fn unknown_fields_are_rejected() {
        let ok = SynthConfig::deserialize(MapDeserializer::<_, DeError>::new(
            vec![("step_jitter_db", 1.5f32)].into_iter(),
        ))
        .unwrap();
        assert_eq!(ok.step_jitter_db, 1.5);
        assert_eq!(ok.loud, SynthConfig::default().loud);
        let err = SynthConfig::deserialize(MapDeserializer::<_, DeError>::new(
            vec![("step_jitter", 1.5f32)].into_iter(),
        ))
        .unwrap_err();
        assert!(err.to_string().contains("step_jitter"), "{err}");
    }
}
