//! Where a walker heads next: uniformly over the free floor, or around the robot.
//!
//! [`Waypoints::Room`] is the original planner's rule: a waypoint anywhere on the free floor
//! within the distance band. In a room much larger than the band's inner part this puts most
//! of the walk far from the robot (the median distance grows with the room) and, with the
//! robot near a wall, on one side of it.
//!
//! [`Waypoints::Around`] draws each waypoint in polar coordinates about the robot's centre at
//! the time of choosing: a distance from a log-normal law (median `distance_median_m`,
//! standard deviation `distance_log_sd` of ln r, clamped to the walk's distance band) and a
//! bearing that steps `step_deg` further round the robot than the walker's own bearing, in
//! the walker's sense (kept unless the way is blocked). The walker's target distance is an
//! AR(1) process over its waypoints, `ln r' = μ + ρ (ln r − μ) + √(1 − ρ²) σ ε` with
//! μ = ln median, ρ = `distance_memory`, started at the walk's start distance: its stationary
//! law is the log-normal one while successive waypoints keep similar distances (a waypoint a
//! wall cuts short is moved closer, without pulling the target chain down). Successive waypoints so circle the robot
//! rather than cross it, and a walk of a few seconds covers a wide arc of directions — the recorded dataset's participants walked all
//! around the robot, at a median distance of 1.7 m (Yang et al. 2024, Fig. 3b).

use crate::error::{WalkError, check, check_span};
use crate::gait::normal;
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Parameters of [`Waypoints::Around`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AroundRobot {
    /// Median distance of a waypoint from the robot's centre, metres.
    pub distance_median_m: f64,
    /// Standard deviation of the natural log of the distance (0 = every waypoint at the median).
    pub distance_log_sd: f64,
    /// Correlation ρ of successive waypoints' log-distances (0 = independent draws).
    pub distance_memory: f64,
    /// How far round the robot each new waypoint lies from the walker's bearing, degrees
    /// (drawn uniformly; the sense is the walker's, reversed now and then).
    pub step_deg: [f64; 2],
    /// The sense in which the walker circles the robot: counter-clockwise (`Some(true)`),
    /// clockwise (`Some(false)`) or drawn per walk (`None`).
    #[serde(default)]
    pub counter_clockwise: Option<bool>,
    /// Where the walk starts: a range of azimuth in the robot frame at t = 0, degrees
    /// counter-clockwise from the robot's forward axis (`None`: anywhere). A generator can
    /// stratify starts over the recordings of a bucket with it.
    #[serde(default)]
    pub start_azimuth_deg: Option<[f64; 2]>,
}

impl Default for AroundRobot {
    /// Median 1.7 m, ln-sd 0.45, memory 0.7, steps of 60–120°.
    fn default() -> Self {
        AroundRobot {
            distance_median_m: 1.7,
            distance_log_sd: 0.45,
            distance_memory: 0.7,
            step_deg: [60.0, 120.0],
            counter_clockwise: None,
            start_azimuth_deg: None,
        }
    }
}

/// How waypoints are chosen (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum Waypoints {
    /// Uniformly over the free floor within the distance band.
    #[default]
    Room,
    /// Circling the robot at log-normally drawn distances.
    Around(AroundRobot),
}

impl Waypoints {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), WalkError> {
        if let Waypoints::Around(a) = self {
            let c = "waypoints (around the robot)";
            check(
                c,
                "distance_median_m",
                a.distance_median_m,
                0.1,
                50.0,
                "0.1..50 m",
            )?;
            check(c, "distance_log_sd", a.distance_log_sd, 0.0, 3.0, "0..3")?;
            check(
                c,
                "distance_memory",
                a.distance_memory,
                0.0,
                0.99,
                "0..0.99",
            )?;
            check_span(c, "step_deg", a.step_deg, 0.0, 180.0, "ordered, 0..180 deg")?;
            if let Some(s) = a.start_azimuth_deg {
                check_span(
                    c,
                    "start_azimuth_deg",
                    s,
                    -360.0,
                    720.0,
                    "ordered, -360..720 deg",
                )?;
            }
        }
        Ok(())
    }
}

impl AroundRobot {
    /// A distance draw from the stationary law, metres, clamped to `[lo, hi]`.
    pub fn draw_distance_m<R: rand::Rng + ?Sized>(&self, rng: &mut R, lo: f64, hi: f64) -> f64 {
        let r = self.distance_median_m * (self.distance_log_sd * normal(rng)).exp();
        r.clamp(lo, hi.max(lo))
    }

    /// The next waypoint's distance given the walker's current distance `r_m` (the AR(1)
    /// step of the module doc), metres, clamped to `[lo, hi]`.
    pub fn draw_next_distance_m<R: rand::Rng + ?Sized>(
        &self,
        rng: &mut R,
        r_m: f64,
        lo: f64,
        hi: f64,
    ) -> f64 {
        let mu = self.distance_median_m.ln();
        let rho = self.distance_memory;
        let x = mu
            + rho * (r_m.max(1e-3).ln() - mu)
            + (1.0 - rho * rho).sqrt() * self.distance_log_sd * normal(rng);
        x.exp().clamp(lo, hi.max(lo))
    }

    /// A start azimuth in the robot frame, radians: uniform in `start_azimuth_deg`, or in
    /// (−π, π] without it.
    pub fn draw_start_azimuth_rad<R: rand::Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let [a, b] = self.start_azimuth_deg.unwrap_or([-180.0, 180.0]);
        (a + (b - a) * rng.random::<f64>()).to_radians()
    }

    /// A bearing step, radians, with the sign of `sense` (±1).
    pub fn draw_step_rad<R: rand::Rng + ?Sized>(&self, rng: &mut R, sense: f64) -> f64 {
        let [a, b] = self.step_deg;
        sense * (a + (b - a) * rng.random::<f64>()).to_radians()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn distance_draws_have_the_configured_median() {
        let a = AroundRobot::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut d: Vec<f64> = (0..4001)
            .map(|_| a.draw_distance_m(&mut rng, 0.0, 100.0))
            .collect();
        d.sort_by(f64::total_cmp);
        assert!((d[2000] - 1.7).abs() < 0.05, "median {}", d[2000]);
        let clamped = a.draw_distance_m(&mut rng, 3.0, 3.5);
        assert!((3.0..=3.5).contains(&clamped));
        // The AR(1) chain keeps the same median and stays near its last value.
        let mut r = 1.7;
        let mut chain: Vec<f64> = (0..20001)
            .map(|_| {
                r = a.draw_next_distance_m(&mut rng, r, 0.0, 100.0);
                r
            })
            .collect();
        let lag1 = chain
            .windows(2)
            .map(|w| (w[1] / w[0]).ln().abs())
            .sum::<f64>()
            / 20000.0;
        chain.sort_by(f64::total_cmp);
        assert!(
            (chain[10000] - 1.7).abs() < 0.08,
            "chain median {}",
            chain[10000]
        );
        // Independent draws would change ln r by 2σ/√π ≈ 0.51 on average; ρ = 0.7 by ≈ 0.28.
        assert!(lag1 < 0.35, "mean |Δ ln r| {lag1}");
    }

    #[test]
    fn bad_parameters_are_named() {
        let w = Waypoints::Around(AroundRobot {
            step_deg: [90.0, 30.0],
            ..AroundRobot::default()
        });
        let e = w.validate().unwrap_err().to_string();
        assert!(e.contains("step_deg"), "{e}");
    }
}
