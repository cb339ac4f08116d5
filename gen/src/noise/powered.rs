//! The Stretch RE-1's self-noise while switched on: present in every recording, static too.
//!
//! The recorded static robot "was turned on but remained stationary" (Yang et al. 2024, §III-A):
//! its fans and electronics sound right beside the mics. Two sources on the robot's body
//! (positions in the robot frame, [est] from the hardware guide: the computer's intake vent in
//! the base, a small cooling fan in the pan/tilt head):
//! - **base fan** at the back of the base: broadband fan noise (a bump at `fan_peak_hz`, −4 dB
//!   per octave above it) plus the blade-pass tone at `fan_hz` and three harmonics, plus an
//!   electronics whine (PWM / coil whine) at `whine_hz`;
//! - **head fan**: a smaller, faster fan (its bump and blade pass at 2–3× the base fan's) at
//!   `head_fan_db` re the base fan.
//!
//! The character is drawn once per room (one robot); the level is set by the mixer.

use crate::noise::spectrum::Spectrum;
use crate::range::Span;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// Robot-frame position of the base fan's vent (m): rear face of the base, 10 cm up.
pub const BASE_FAN_M: [f64; 3] = [-0.17, 0.0, 0.10];
/// Robot-frame position of the head fan (m): the head's centre (`StretchGeometry::RE1`).
pub const HEAD_FAN_M: [f64; 3] = [-0.05, 0.09, 1.175];

/// Ranges of the powered-on self-noise, drawn once per room.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PoweredConfig {
    /// Whether the static robot makes any noise (the dynamic one always adds this too). Off
    /// whatever this says when recorded empty-room noise is given (`sources.noise_dir`): a
    /// recording made on the robot already carries its fans.
    pub enabled: bool,
    /// Blade-pass frequency of the base fan (Hz): blades × rev/s.
    pub fan_hz: Span,
    /// Centre of the base fan's broadband bump (Hz).
    pub fan_peak_hz: Span,
    /// Level of the blade-pass tone re the fan's broadband RMS (dB).
    pub fan_tone_db: Span,
    /// Head fan re the base fan (dB).
    pub head_fan_db: Span,
    /// Electronics whine frequency (Hz).
    pub whine_hz: Span,
    /// Whine level re the base fan's broadband RMS (dB).
    pub whine_db: Span,
}

impl Default for PoweredConfig {
    fn default() -> Self {
        PoweredConfig {
            enabled: true,
            fan_hz: Span::new(150.0, 400.0),
            fan_peak_hz: Span::new(400.0, 1500.0),
            fan_tone_db: Span::new(-12.0, -3.0),
            head_fan_db: Span::new(-10.0, 0.0),
            whine_hz: Span::new(2000.0, 12000.0),
            whine_db: Span::new(-30.0, -15.0),
        }
    }
}

impl PoweredConfig {
    /// Checks every range; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> crate::Result<()> {
        for (name, span, lo, hi) in [
            ("fan_hz", self.fan_hz, 20.0, 5000.0),
            ("fan_peak_hz", self.fan_peak_hz, 50.0, 10_000.0),
            ("fan_tone_db", self.fan_tone_db, -60.0, 20.0),
            ("head_fan_db", self.head_fan_db, -60.0, 20.0),
            ("whine_hz", self.whine_hz, 100.0, 20_000.0),
            ("whine_db", self.whine_db, -80.0, 20.0),
        ] {
            span.validate_within(&format!("{prefix}.{name}"), lo, hi)?;
        }
        Ok(())
    }
}

/// One robot's drawn powered-on noise: the dry spectra of its two sources.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoweredNoise {
    /// The base fan and electronics (at [`BASE_FAN_M`]).
    pub base: Spectrum,
    /// The head fan (at [`HEAD_FAN_M`]).
    pub head: Spectrum,
    /// Head fan re base fan (dB).
    pub head_db: f64,
}

impl PoweredNoise {
    /// Draws a robot's character from `cfg`.
    pub fn draw<R: Rng + ?Sized>(cfg: &PoweredConfig, rng: &mut R) -> Self {
        let fan_hz = cfg.fan_hz.draw(rng);
        let peak = cfg.fan_peak_hz.draw(rng);
        let tone_db = cfg.fan_tone_db.draw(rng);
        let whine = (cfg.whine_hz.draw(rng), cfg.whine_db.draw(rng));
        let ratio = rng.random_range(2.0..3.0);
        let fan = |f0: f64, peak: f64, tone_db: f64, extra: Option<(f64, f64)>| Spectrum {
            tilt_db_per_octave: -4.0,
            corner_hz: peak,
            bump_hz: peak,
            bump_db: 6.0,
            bump_width_oct: 1.0,
            tones: (1..=4)
                .map(|h| (f0 * h as f64, tone_db - 4.0 * (h - 1) as f64))
                .chain(extra)
                .collect(),
        };
        PoweredNoise {
            base: fan(fan_hz, peak, tone_db, Some(whine)),
            head: fan(fan_hz * ratio, peak * ratio, tone_db, None),
            head_db: cfg.head_fan_db.draw(rng),
        }
    }
}
