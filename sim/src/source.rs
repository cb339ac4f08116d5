//! The sound source.

use crate::error::{Result, SimError, finite};
use crate::mic::Directivity;

/// A point source, omnidirectional unless `directivity` is set.
///
/// A directive source radiates with gain `p + (1 − p) cos φ`, φ the angle between its
/// look vector and the emission direction. For an image source the emission direction is
/// the image→mic direction mirrored back through the walls (each odd reflection count on
/// an axis flips that component), as in pyroomacoustics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Source {
    /// Position (m), inside the room and outside occluders.
    pub position_m: [f64; 3],
    /// Optional pattern and look vector (normalised internally; must be non-zero).
    pub directivity: Option<(Directivity, [f64; 3])>,
}

impl Source {
    /// An omnidirectional source at `position` (m).
    pub fn omni(position: [f64; 3]) -> Self {
        Source {
            position_m: position,
            directivity: None,
        }
    }

    /// Checks the pattern and the look vector.
    pub fn validate(&self) -> Result<()> {
        if let Some((d, look)) = &self.directivity {
            d.validate("source.directivity")?;
            for (i, &v) in look.iter().enumerate() {
                finite(format!("source.look[{i}]"), v)?;
            }
            let n = (look[0] * look[0] + look[1] * look[1] + look[2] * look[2]).sqrt();
            if !(n > 1e-12) || !n.is_finite() {
                return Err(SimError::InvalidField {
                    field: "source.look".into(),
                    value: n,
                    reason: "must be a non-zero vector",
                });
            }
        }
        Ok(())
    }

    /// The pattern and unit look vector, if directive.
    pub(crate) fn unit_look(&self) -> Option<(Directivity, [f64; 3])> {
        self.directivity.map(|(d, l)| {
            let n = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
            (d, [l[0] / n, l[1] / n, l[2] / n])
        })
    }
}
