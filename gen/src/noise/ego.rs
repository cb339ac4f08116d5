//! The Stretch RE-1's self-noise while it drives, as a mono source signal.
//!
//! Components (see the Stretch RE-1 hardware guide and TI SLVAES8 on stepper noise):
//! - **Stepper whine**: the drive wheels run 1.8° closed-loop steppers (50 pole pairs), so the
//!   electrical fundamental is `f0 = 50 · |ω_wheel| / 2π`, with `ω_wheel = (|v| + |ω|·b/2) / r`
//!   (linear speed v, yaw rate ω, track half-width b/2, wheel radius r); a few harmonics with
//!   drawn weights.
//! - **Rolling noise**: broadband noise, low-passed at 1.5 kHz, with amplitude ∝ speed.
//! - **Caster clicks**: a Poisson train of short decaying bursts at a rate per metre travelled.
//!
//! The output is scaled so that driving steadily at the reference speed gives unit RMS; the
//! mixer sets the level against the room noise. When the robot stands still the signal is zero
//! (the fans are part of the room's ambient noise in this model).

use crate::range::Span;
use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Ranges of the self-noise model, drawn once per room (one robot per room).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EgoConfig {
    /// Drive-wheel radius (m); Stretch RE-1: 4-inch wheels.
    pub wheel_radius_m: f64,
    /// Half the distance between the drive wheels (m).
    pub half_track_m: f64,
    /// Stepper pole pairs (50 for 1.8° hybrid steppers).
    pub pole_pairs: f64,
    /// Whine level re the rolling noise (dB).
    pub whine_db: Span,
    /// Caster clicks per metre travelled.
    pub clicks_per_m: Span,
    /// Click level re the rolling noise (dB, peak).
    pub click_db: Span,
    /// The speed at which the output has unit RMS (m/s).
    pub reference_speed_m_s: f64,
}

impl Default for EgoConfig {
    fn default() -> Self {
        EgoConfig {
            wheel_radius_m: 0.0508,
            half_track_m: 0.16,
            pole_pairs: 50.0,
            whine_db: Span::new(-6.0, 6.0),
            clicks_per_m: Span::new(2.0, 8.0),
            click_db: Span::new(0.0, 10.0),
            reference_speed_m_s: 0.25,
        }
    }
}

impl EgoConfig {
    /// Checks the values; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> crate::Result<()> {
        for (name, v) in [
            ("wheel_radius_m", self.wheel_radius_m),
            ("half_track_m", self.half_track_m),
            ("pole_pairs", self.pole_pairs),
            ("reference_speed_m_s", self.reference_speed_m_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(crate::GenError::field(
                    format!("{prefix}.{name}"),
                    v,
                    "must be positive and finite",
                ));
            }
        }
        self.whine_db
            .validate_within(&format!("{prefix}.whine_db"), -60.0, 40.0)?;
        self.clicks_per_m
            .validate_within(&format!("{prefix}.clicks_per_m"), 0.0, 100.0)?;
        self.click_db
            .validate_within(&format!("{prefix}.click_db"), -60.0, 40.0)
    }
}

/// One robot's drawn self-noise character.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EgoNoise {
    /// Model constants (copied from the config).
    pub wheel_radius_m: f64,
    /// Half track (m).
    pub half_track_m: f64,
    /// Pole pairs.
    pub pole_pairs: f64,
    /// Whine level re rolling noise (dB).
    pub whine_db: f64,
    /// Harmonic weights of the whine (fundamental first).
    pub harmonics: Vec<f64>,
    /// Clicks per metre.
    pub clicks_per_m: f64,
    /// Click level (dB).
    pub click_db: f64,
    /// Reference speed (m/s).
    pub reference_speed_m_s: f64,
}

impl EgoNoise {
    /// Draws a robot's noise character.
    pub fn draw<R: Rng + ?Sized>(cfg: &EgoConfig, rng: &mut R) -> Self {
        let harmonics = (0..5)
            .map(|h| rng.random_range(0.3..1.0) / (h + 1) as f64)
            .collect();
        EgoNoise {
            wheel_radius_m: cfg.wheel_radius_m,
            half_track_m: cfg.half_track_m,
            pole_pairs: cfg.pole_pairs,
            whine_db: cfg.whine_db.draw(rng),
            harmonics,
            clicks_per_m: cfg.clicks_per_m.draw(rng),
            click_db: cfg.click_db.draw(rng),
            reference_speed_m_s: cfg.reference_speed_m_s,
        }
    }

    /// Renders the self-noise for a speed profile: `speed[i] = (|v| m/s, |ω| rad/s)` at sample i.
    ///
    /// Allocates the output (same length as `speed`).
    pub fn render<R: Rng + ?Sized>(
        &self,
        speed: &[(f64, f64)],
        fs_hz: f64,
        rng: &mut R,
    ) -> Vec<f32> {
        let whine_amp = 10f64.powf(self.whine_db / 20.0);
        let click_amp = 10f64.powf(self.click_db / 20.0);
        let norm_h: f64 = self
            .harmonics
            .iter()
            .map(|h| h * h)
            .sum::<f64>()
            .sqrt()
            .max(1e-9);
        // One-pole low-pass at 1.5 kHz for the rolling noise.
        let a = (-std::f64::consts::TAU * 1500.0 / fs_hz).exp();
        let (mut lp, mut click_env, mut travelled_m) = (0.0f64, 0.0f64, 0.0f64);
        // The motor phase as a unit phasor, advanced by a rotation that is recomputed only
        // when the wheel speed changes (it is piecewise constant but for the ramps).
        let (mut z, mut rot, mut last_wheel) = ((1.0f64, 0.0f64), (1.0f64, 0.0f64), f64::NAN);
        let mut next_click_m = self.next_click(rng);
        // The rolling noise and the clicks' ringing: a Gaussian per sample, from the bulk stream.
        let mut bulk = sneak_seed::bulk(rng);
        let click_decay = (-1.0 / (0.002 * fs_hz)).exp();
        let whine_scale = whine_amp * std::f64::consts::SQRT_2 / norm_h;
        // Unit RMS in all: the rolling part's 1 plus the whine's power.
        let norm = (1.0 + whine_amp * whine_amp).sqrt();
        let mut out = Vec::with_capacity(speed.len());
        for (i, &(v, w)) in speed.iter().enumerate() {
            let wheel = (v.abs() + w.abs() * self.half_track_m) / self.wheel_radius_m;
            let drive = wheel * self.wheel_radius_m / self.reference_speed_m_s; // ≈ speed / ref
            let white: f64 = StandardNormal.sample(&mut bulk);
            lp = a * lp + (1.0 - a) * white;
            // The low-pass keeps ~ sqrt((1-a)/(1+a)) of unit white noise; undo that so the
            // rolling part has unit RMS at the reference speed.
            let rolling = lp / ((1.0 - a) / (1.0 + a)).sqrt() * drive;
            let f0 = self.pole_pairs * wheel / std::f64::consts::TAU;
            if wheel != last_wheel {
                let (s, c) = (std::f64::consts::TAU * f0 / fs_hz).sin_cos();
                rot = (c, s);
                last_wheel = wheel;
            }
            z = (z.0 * rot.0 - z.1 * rot.1, z.0 * rot.1 + z.1 * rot.0);
            if i % 4096 == 4095 {
                let r = z.0.hypot(z.1); // keep the phasor on the unit circle
                z = (z.0 / r, z.1 / r);
            }
            // sin(h·φ) for all harmonics from one sin/cos pair (Chebyshev recurrence).
            let (s1, c1) = (z.1, z.0);
            let (mut sh, mut ch) = (s1, c1);
            let mut whine = 0.0;
            for (h, amp) in self.harmonics.iter().enumerate() {
                if f0 * (h + 1) as f64 >= 0.45 * fs_hz {
                    break;
                }
                whine += amp * sh;
                (sh, ch) = (sh * c1 + ch * s1, ch * c1 - sh * s1);
            }
            whine *= whine_scale * drive.min(1.5);
            travelled_m += (v.abs() + w.abs() * self.half_track_m) / fs_hz;
            if travelled_m >= next_click_m {
                travelled_m = 0.0;
                next_click_m = self.next_click(rng);
                click_env = click_amp * rng.random_range(0.5..1.0);
            }
            // A click rings for ~2 ms; after 40 ms it is below 1e-8 of its peak and ends.
            let click = if click_env > 1e-8 * click_amp {
                let n: f64 = StandardNormal.sample(&mut bulk);
                let c = click_env * n;
                click_env *= click_decay;
                c
            } else {
                0.0
            };
            out.push(((rolling + whine + click) / norm) as f32);
        }
        out
    }

    /// Distance to the next caster click (m), exponential with the drawn rate.
    fn next_click<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        if self.clicks_per_m <= 0.0 {
            return f64::INFINITY;
        }
        let u: f64 = rng.random::<f64>().max(1e-12);
        -u.ln() / self.clicks_per_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn silent_when_parked_and_louder_when_faster() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let ego = EgoNoise::draw(&EgoConfig::default(), &mut rng);
        let fs = 44_100.0;
        let parked = ego.render(&vec![(0.0, 0.0); 4410], fs, &mut rng);
        assert!(parked.iter().all(|v| *v == 0.0));
        let rms = |x: &[f32]| {
            (x.iter().map(|v| (*v as f64).powi(2)).sum::<f64>() / x.len() as f64).sqrt()
        };
        let slow = rms(&ego.render(&vec![(0.1, 0.0); 44_100], fs, &mut rng));
        let fast = rms(&ego.render(&vec![(0.25, 0.0); 44_100], fs, &mut rng));
        assert!(fast > 1.8 * slow, "slow {slow} fast {fast}");
        assert!((0.5..2.0).contains(&fast), "reference-speed RMS {fast}");
    }
}
