//! Gait parameters per walking style: speed, cadence, step length and width, pauses.
//!
//! Defaults follow the reference notes (footsteps-and-noise.md §1.3–1.4): normal walking at
//! 1.2–1.4 m/s preferred speed, 1.7–2.0 steps/s, 0.65–0.75 m steps; sneaking at 0.3–0.8 m/s,
//! 0.8–1.4 steps/s, 0.3–0.5 m steps with pauses; step width 0.05–0.15 m; stride-time
//! variability 2–4 % CV. `loud` is a stomping normal walk (slightly faster cadence), `still`
//! stands about 5 s, then takes one or two slow short steps.

use crate::Style;
use crate::error::{WalkError, check, check_span};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// The gait of one style. Every per-step draw stays inside these ranges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaitConfig {
    /// Walking speed range (step length × cadence), m/s.
    pub speed_m_s: [f64; 2],
    /// Cadence range, steps per second, Hz.
    pub cadence_hz: [f64; 2],
    /// Step length range (distance the body moves per step), metres.
    pub step_length_m: [f64; 2],
    /// Step width range (lateral distance between the left and right foot lines), metres.
    pub step_width_m: [f64; 2],
    /// Step-to-step variability of cadence and step length around the walk's nominal
    /// values, as a coefficient of variation (fraction).
    pub step_cv: f64,
    /// Largest heading change per step in smooth walking, radians (sharper turns happen
    /// only to dodge an obstacle or the robot).
    pub max_turn_per_step_rad: f64,
    /// Probability of pausing on reaching a waypoint.
    pub pause_probability: f64,
    /// Pause duration range, seconds.
    pub pause_s: [f64; 2],
    /// Standing time between bouts of steps, seconds; `[0, 0]` for continuous walking.
    pub stand_s: [f64; 2],
    /// Steps per bout (inclusive range) when `stand_s` is non-zero.
    pub steps_per_bout: [u32; 2],
}

impl GaitConfig {
    /// The reference defaults for `style`.
    pub fn for_style(style: Style) -> GaitConfig {
        let base = GaitConfig {
            speed_m_s: [0.9, 1.5],
            cadence_hz: [1.6, 2.0],
            step_length_m: [0.55, 0.8],
            step_width_m: [0.06, 0.14],
            step_cv: 0.03,
            max_turn_per_step_rad: 0.5,
            pause_probability: 0.15,
            pause_s: [0.5, 2.0],
            stand_s: [0.0, 0.0],
            steps_per_bout: [0, 0],
        };
        match style {
            Style::Normal => base,
            Style::Loud => GaitConfig {
                speed_m_s: [1.0, 1.6],
                cadence_hz: [1.7, 2.2],
                step_length_m: [0.6, 0.8],
                ..base
            },
            Style::Sneaky => GaitConfig {
                speed_m_s: [0.3, 0.8],
                cadence_hz: [0.8, 1.4],
                step_length_m: [0.3, 0.55],
                step_cv: 0.04,
                max_turn_per_step_rad: 0.6,
                pause_probability: 0.35,
                pause_s: [0.5, 3.0],
                ..base
            },
            Style::Still => GaitConfig {
                speed_m_s: [0.2, 0.7],
                cadence_hz: [0.8, 1.5],
                step_length_m: [0.2, 0.5],
                step_cv: 0.04,
                max_turn_per_step_rad: 1.2,
                pause_probability: 0.0,
                pause_s: [0.0, 0.0],
                stand_s: [3.0, 7.0],
                steps_per_bout: [1, 2],
                ..base
            },
        }
    }

    /// Checks ranges, and that speed = cadence × step length can meet the speed range.
    pub fn validate(&self, context: &str) -> Result<(), WalkError> {
        check_span(
            context,
            "speed_m_s",
            self.speed_m_s,
            0.01,
            5.0,
            "ordered, 0.01..5 m/s",
        )?;
        check_span(
            context,
            "cadence_hz",
            self.cadence_hz,
            0.1,
            5.0,
            "ordered, 0.1..5 Hz",
        )?;
        check_span(
            context,
            "step_length_m",
            self.step_length_m,
            0.05,
            1.5,
            "ordered, 0.05..1.5 m",
        )?;
        check_span(
            context,
            "step_width_m",
            self.step_width_m,
            0.0,
            0.4,
            "ordered, 0..0.4 m",
        )?;
        check(context, "step_cv", self.step_cv, 0.0, 0.5, "0..0.5")?;
        check(
            context,
            "max_turn_per_step_rad",
            self.max_turn_per_step_rad,
            0.01,
            3.2,
            "0.01..pi",
        )?;
        check(
            context,
            "pause_probability",
            self.pause_probability,
            0.0,
            1.0,
            "0..1",
        )?;
        check_span(
            context,
            "pause_s",
            self.pause_s,
            0.0,
            60.0,
            "ordered, 0..60 s",
        )?;
        check_span(
            context,
            "stand_s",
            self.stand_s,
            0.0,
            60.0,
            "ordered, 0..60 s",
        )?;
        let [c0, c1] = self.cadence_hz;
        let [l0, l1] = self.step_length_m;
        if c0 * l0 > self.speed_m_s[1] || c1 * l1 < self.speed_m_s[0] {
            return Err(WalkError::InvalidValue(crate::error::InvalidValue {
                context: context.into(),
                field: "speed_m_s",
                value: format!("{:?}", self.speed_m_s),
                expected: "reachable as cadence_hz x step_length_m",
            }));
        }
        if self.stand_s[1] > 0.0
            && (self.steps_per_bout[0] == 0 || self.steps_per_bout[0] > self.steps_per_bout[1])
        {
            return Err(WalkError::InvalidValue(crate::error::InvalidValue {
                context: context.into(),
                field: "steps_per_bout",
                value: format!("{:?}", self.steps_per_bout),
                expected: "ordered, at least 1 when stand_s > 0",
            }));
        }
        Ok(())
    }

    /// Whether this gait stands between short bouts (the `still` style).
    pub fn is_bouted(&self) -> bool {
        self.stand_s[1] > 0.0
    }
}

/// The gait of every style; part of the walk config.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaitTable {
    /// `still`.
    pub still: GaitConfig,
    /// `sneaky`.
    pub sneaky: GaitConfig,
    /// `normal`.
    pub normal: GaitConfig,
    /// `loud`.
    pub loud: GaitConfig,
}

impl Default for GaitTable {
    fn default() -> Self {
        GaitTable {
            still: GaitConfig::for_style(Style::Still),
            sneaky: GaitConfig::for_style(Style::Sneaky),
            normal: GaitConfig::for_style(Style::Normal),
            loud: GaitConfig::for_style(Style::Loud),
        }
    }
}

impl GaitTable {
    /// The gait of `style`.
    pub fn get(&self, style: Style) -> &GaitConfig {
        match style {
            Style::Still => &self.still,
            Style::Sneaky => &self.sneaky,
            Style::Normal => &self.normal,
            Style::Loud => &self.loud,
        }
    }
}

/// One step's timing and size, drawn by [`StepSampler`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepDraw {
    /// Step period (1 / cadence), seconds.
    pub period_s: f64,
    /// Step length, metres.
    pub length_m: f64,
}

/// Draws steps around a walk's nominal cadence and length, always inside the gait's ranges.
#[derive(Clone, Debug)]
pub struct StepSampler {
    gait: GaitConfig,
    /// The walk's nominal cadence, Hz.
    pub cadence_hz: f64,
    /// The walk's nominal step length, metres.
    pub length_m: f64,
    /// The walk's step width, metres.
    pub width_m: f64,
}

impl StepSampler {
    /// Draws the nominal values of one walk.
    pub fn new<R: rand::Rng>(gait: &GaitConfig, rng: &mut R) -> StepSampler {
        let (mut c, mut l) = (
            uniform(rng, gait.cadence_hz),
            uniform(rng, gait.step_length_m),
        );
        for _ in 0..32 {
            if (gait.speed_m_s[0]..=gait.speed_m_s[1]).contains(&(c * l)) {
                break;
            }
            c = uniform(rng, gait.cadence_hz);
            l = uniform(rng, gait.step_length_m);
        }
        let (c, l) = fit(gait, c, l);
        StepSampler {
            gait: gait.clone(),
            cadence_hz: c,
            length_m: l,
            width_m: uniform(rng, gait.step_width_m),
        }
    }

    /// The next step: nominal values with `step_cv` jitter, clamped into the gait's ranges.
    pub fn draw<R: rand::Rng>(&self, rng: &mut R) -> StepDraw {
        let cv = self.gait.step_cv;
        let c = self.cadence_hz * (1.0 + cv * normal(rng));
        let l = self.length_m * (1.0 + cv * normal(rng));
        let (c, l) = fit(&self.gait, c, l);
        StepDraw {
            period_s: 1.0 / c,
            length_m: l,
        }
    }
}

/// Clamps (cadence, length) into their ranges and their product into the speed range,
/// adjusting length first and cadence only if length alone cannot do it.
fn fit(g: &GaitConfig, c: f64, l: f64) -> (f64, f64) {
    let clamp = |v: f64, r: [f64; 2]| v.clamp(r[0], r[1]);
    let mut c = clamp(c, g.cadence_hz);
    let mut l = clamp(l, g.step_length_m);
    let s = clamp(c * l, g.speed_m_s);
    if (c * l - s).abs() > 0.0 {
        l = clamp(s / c, g.step_length_m);
        if !(g.speed_m_s[0]..=g.speed_m_s[1]).contains(&(c * l)) {
            c = clamp(s / l, g.cadence_hz);
        }
    }
    (c, l)
}

/// Uniform draw in `[lo, hi]` (a degenerate span gives `lo`).
pub(crate) fn uniform<R: rand::Rng + ?Sized>(rng: &mut R, s: [f64; 2]) -> f64 {
    s[0] + (s[1] - s[0]) * rng.random::<f64>()
}

/// Standard normal draw (Box–Muller), clipped to ±3 so jitter never explodes.
pub(crate) fn normal<R: rand::Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1 = rng.random::<f64>().max(1e-300);
    let u2 = rng.random::<f64>();
    ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()).clamp(-3.0, 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn defaults_are_valid_and_draws_stay_in_range() {
        let table = GaitTable::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for style in Style::ALL {
            let g = table.get(style);
            g.validate(style.name()).unwrap();
            for _ in 0..200 {
                let s = StepSampler::new(g, &mut rng);
                for _ in 0..20 {
                    let d = s.draw(&mut rng);
                    let (c, v) = (1.0 / d.period_s, d.length_m / d.period_s);
                    let eps = 1e-9;
                    assert!(
                        c >= g.cadence_hz[0] - eps && c <= g.cadence_hz[1] + eps,
                        "{style} {c}"
                    );
                    assert!(
                        d.length_m >= g.step_length_m[0] - eps
                            && d.length_m <= g.step_length_m[1] + eps
                    );
                    assert!(
                        v >= g.speed_m_s[0] - eps && v <= g.speed_m_s[1] + eps,
                        "{style} {v}"
                    );
                }
            }
        }
    }
}
