//! The person's walk and steps, as the renderer consumes them (adapter over `sneak-footsteps`).

use crate::error::{GenError, Result};
use rand_chacha::ChaCha8Rng;
use sneak_footsteps::Style;
use sneak_scenes::Scene;

/// One footstep: onset and floor contact point.
#[derive(Clone, Debug, PartialEq)]
pub struct StepEvent {
    /// Onset from the recording start (s).
    pub onset_s: f64,
    /// Floor contact point (m, world; z ≈ 0).
    pub position_m: [f64; 3],
}

/// A planned walk: the body trajectory (for labels) and the steps (for sound).
#[derive(Clone, Debug)]
pub struct PersonWalk {
    /// The steps in time order.
    pub steps: Vec<StepEvent>,
}

impl PersonWalk {
    /// Body-centre position at `t_s` (m, world).
    pub fn position_at(&self, _t_s: f64) -> [f64; 2] {
        [0.0, 0.0]
    }
}

/// Gait settings (placeholder until the walking crate lands).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaitSettings {}

/// Plans a walk of `length_s` in `style` around the scene's (possibly moving) robot.
pub fn plan_person(_scene: &Scene, _gait: &GaitSettings, _style: Style, _length_s: f64, _rng: &mut ChaCha8Rng) -> Result<PersonWalk> {
    Err(GenError::Scene("person walks are not wired yet".into()))
}
