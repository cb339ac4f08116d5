//! Azimuth arithmetic shared by the estimators and the metrics that score them.

use std::f64::consts::TAU;

/// The wrap-around distance between two azimuths (radians), in degrees: `min(d, 2π − d)` with
/// `d = (pred − true) mod 2π`, so in [0, 180].
///
/// ```
/// use sneak_doa::angle::wrap_deg;
/// assert!((wrap_deg(350f64.to_radians(), 10f64.to_radians()) - 20.0).abs() < 1e-9);
/// ```
pub fn wrap_deg(pred_rad: f64, true_rad: f64) -> f64 {
    let d = (pred_rad - true_rad).rem_euclid(TAU);
    d.min(TAU - d).to_degrees()
}
