//! A person's trajectory: piecewise-linear body positions that label any instant.

use serde::{Deserialize, Serialize};

/// One knot of a trajectory: the body (centre of mass, projected on the floor) at `t_s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathSample {
    /// Time, seconds.
    pub t_s: f64,
    /// Body position on the floor, world metres.
    pub position_m: [f64; 2],
    /// Facing direction from world +x toward +y, radians, for the interval that starts here.
    pub heading_rad: f64,
    /// Whether the body moves during the interval from this knot to the next.
    pub moving: bool,
}

/// A time-ordered list of knots; positions are linearly interpolated between them.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    /// Knots in strictly increasing time.
    pub samples: Vec<PathSample>,
}

impl Trajectory {
    /// Index of the interval containing `t_s` (clamped to the ends).
    fn interval(&self, t_s: f64) -> usize {
        let i = self.samples.partition_point(|s| s.t_s <= t_s);
        i.saturating_sub(1)
            .min(self.samples.len().saturating_sub(1))
    }

    /// Body position at `t_s`, metres (clamped to the first/last knot outside the span).
    pub fn position_at(&self, t_s: f64) -> [f64; 2] {
        let Some(first) = self.samples.first() else {
            return [0.0, 0.0];
        };
        if t_s <= first.t_s {
            return first.position_m;
        }
        let i = self.interval(t_s);
        let a = &self.samples[i];
        match self.samples.get(i + 1) {
            Some(b) => {
                let f = ((t_s - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0);
                [
                    a.position_m[0] + f * (b.position_m[0] - a.position_m[0]),
                    a.position_m[1] + f * (b.position_m[1] - a.position_m[1]),
                ]
            }
            None => a.position_m,
        }
    }

    /// Facing direction at `t_s`, radians.
    pub fn heading_at(&self, t_s: f64) -> f64 {
        self.samples
            .get(self.interval(t_s))
            .map_or(0.0, |s| s.heading_rad)
    }

    /// Whether the body is moving at `t_s` (false before the start and after the end).
    pub fn is_moving(&self, t_s: f64) -> bool {
        match (self.samples.first(), self.samples.last()) {
            (Some(f), Some(l)) if t_s >= f.t_s && t_s < l.t_s => {
                self.samples[self.interval(t_s)].moving
            }
            _ => false,
        }
    }

    /// Body speed at `t_s`, m/s.
    pub fn speed_at(&self, t_s: f64) -> f64 {
        let i = self.interval(t_s);
        match (self.samples.get(i), self.samples.get(i + 1)) {
            (Some(a), Some(b)) if a.moving && t_s >= a.t_s && t_s < b.t_s => {
                let d =
                    (b.position_m[0] - a.position_m[0]).hypot(b.position_m[1] - a.position_m[1]);
                d / (b.t_s - a.t_s)
            }
            _ => 0.0,
        }
    }

    /// Time of the last knot, seconds.
    pub fn end_s(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_knots() {
        let tr = Trajectory {
            samples: vec![
                PathSample {
                    t_s: 0.0,
                    position_m: [0.0, 0.0],
                    heading_rad: 0.0,
                    moving: true,
                },
                PathSample {
                    t_s: 1.0,
                    position_m: [1.0, 0.0],
                    heading_rad: 0.0,
                    moving: false,
                },
                PathSample {
                    t_s: 3.0,
                    position_m: [1.0, 0.0],
                    heading_rad: 1.0,
                    moving: false,
                },
            ],
        };
        assert_eq!(tr.position_at(0.5), [0.5, 0.0]);
        assert!(tr.is_moving(0.5) && !tr.is_moving(2.0) && !tr.is_moving(5.0));
        assert_eq!(tr.speed_at(0.5), 1.0);
        assert_eq!(tr.position_at(10.0), [1.0, 0.0]);
        assert_eq!(tr.heading_at(2.0), 0.0);
    }
}
