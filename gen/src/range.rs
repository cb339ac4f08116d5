//! Closed value ranges in configs, drawn uniformly from a seeded generator.

use crate::error::{GenError, Result};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// A closed range `[lo, hi]` written as a two-element array in TOML (`pnr_db = [0.0, 10.0]`).
///
/// `lo == hi` is allowed and means a fixed value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Span(pub [f64; 2]);

impl Span {
    /// A range from `lo` to `hi`.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Span([lo, hi])
    }

    /// The lower end.
    pub fn lo(&self) -> f64 {
        self.0[0]
    }

    /// The upper end.
    pub fn hi(&self) -> f64 {
        self.0[1]
    }

    /// Checks the range is finite and ordered; `field` names it in the error.
    pub fn validate(&self, field: &str) -> Result<()> {
        let [lo, hi] = self.0;
        if !lo.is_finite() || !hi.is_finite() || lo > hi {
            return Err(GenError::field(
                field,
                format!("[{lo}, {hi}]"),
                "must be two finite numbers [lo, hi] with lo <= hi",
            ));
        }
        Ok(())
    }

    /// Checks the range also lies inside `[min, max]`.
    pub fn validate_within(&self, field: &str, min: f64, max: f64) -> Result<()> {
        self.validate(field)?;
        if self.lo() < min || self.hi() > max {
            return Err(GenError::field(
                field,
                format!("[{}, {}]", self.lo(), self.hi()),
                format!("must lie within [{min}, {max}]"),
            ));
        }
        Ok(())
    }

    /// A uniform draw from the range (exactly `lo` when the range is a point).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let [lo, hi] = self.0;
        if hi > lo {
            lo + (hi - lo) * rng.random::<f64>()
        } else {
            lo
        }
    }
}
