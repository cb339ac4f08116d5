//! The symmetries of a mic layout, found from its geometry, for label-exact augmentation.
//!
//! A symmetry g is a rotation about the robot's vertical axis or a reflection through a
//! vertical plane through its origin that maps every mic onto a mic of the same pattern:
//! position `g(r_i) = r_π(i)` and look direction `g(u_i) = u_π(i)` (the look is ignored for an
//! omni). A source at x heard by mic i sounds, after g, the same at mic π(i) from g(x); so a
//! clip whose channel i moves to channel π(i) is a clip of a person at azimuth `g(θ)` in the
//! mirrored or rotated room — another room of the same kind, which is all a room-independent
//! model may assume. This is the channel-swap augmentation of the DCASE SELD work
//! (Wang et al. 2023, "Four-stage data augmentation…"), derived here for any layout instead of
//! tabulated for the tetrahedral array: stretch4 has 8 (the square's dihedral group D4),
//! line4 2 (identity and the left–right mirror), an asymmetric layout only the identity.
//!
//! Candidates come from pairs of mics (the rotation or mirror that takes mic 0's position or
//! look onto mic j's); each is kept if it maps the whole layout within [`POSITION_TOL_M`] and
//! [`LOOK_TOL_RAD`].

use crate::pairs::distance;
use crate::{Layout, Mic};
use std::f64::consts::{PI, TAU};

/// Positions must match within 1 mm.
pub const POSITION_TOL_M: f64 = 1e-3;
/// Look directions must match within 1°.
pub const LOOK_TOL_RAD: f64 = PI / 180.0;

/// How a symmetry acts on the horizontal plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transform {
    /// Rotation by `angle_rad` counter-clockwise about z: θ ↦ θ + angle.
    Rotation {
        /// Angle (rad) in [0, 2π).
        angle_rad: f64,
    },
    /// Reflection through the vertical plane at azimuth `axis_rad`: θ ↦ 2·axis − θ.
    Reflection {
        /// Azimuth (rad) of the mirror line in [0, π).
        axis_rad: f64,
    },
}

impl Transform {
    /// The image of azimuth `theta` (rad), wrapped to [0, 2π).
    pub fn map_azimuth(&self, theta: f64) -> f64 {
        let t = match *self {
            Transform::Rotation { angle_rad } => theta + angle_rad,
            Transform::Reflection { axis_rad } => 2.0 * axis_rad - theta,
        };
        t.rem_euclid(TAU)
    }

    /// The preimage of azimuth `theta` (rad): `map_azimuth(inverse_azimuth(θ)) = θ`.
    pub fn inverse_azimuth(&self, theta: f64) -> f64 {
        match *self {
            Transform::Rotation { angle_rad } => (theta - angle_rad).rem_euclid(TAU),
            Transform::Reflection { .. } => self.map_azimuth(theta),
        }
    }

    /// The image of a point or direction (x, y, z): z is unchanged.
    pub fn map_point(&self, p: [f64; 3]) -> [f64; 3] {
        let (x, y) = match *self {
            Transform::Rotation { angle_rad } => {
                let (s, c) = angle_rad.sin_cos();
                (c * p[0] - s * p[1], s * p[0] + c * p[1])
            }
            Transform::Reflection { axis_rad } => {
                let (s, c) = (2.0 * axis_rad).sin_cos();
                (c * p[0] + s * p[1], s * p[0] - c * p[1])
            }
        };
        [x, y, p[2]]
    }
}

/// One symmetry of a layout: its action on the plane and on the channels.
#[derive(Clone, Debug, PartialEq)]
pub struct Symmetry {
    /// The geometric transform.
    pub transform: Transform,
    /// Mic i is mapped onto mic `perm[i]`.
    pub perm: Vec<usize>,
}

impl Symmetry {
    /// The identity of an `mics`-mic layout.
    pub fn identity(mics: usize) -> Self {
        Symmetry {
            transform: Transform::Rotation { angle_rad: 0.0 },
            perm: (0..mics).collect(),
        }
    }

    /// Whether this is the identity.
    pub fn is_identity(&self) -> bool {
        self.perm.iter().enumerate().all(|(i, &p)| i == p)
            && matches!(self.transform, Transform::Rotation { angle_rad } if angle_rad == 0.0)
    }

    /// The augmented clip: input channel i becomes output channel `perm[i]`.
    pub fn permute<T: Clone>(&self, channels: &[T]) -> Vec<T> {
        let mut out = channels.to_vec();
        for (i, c) in channels.iter().enumerate() {
            out[self.perm[i]] = c.clone();
        }
        out
    }
}

/// Every symmetry of `layout` (the identity first), rotations by increasing angle, then
/// reflections by increasing axis.
pub fn find_symmetries(layout: &Layout) -> Vec<Symmetry> {
    let mut found: Vec<Symmetry> = Vec::new();
    let mut try_add = |t: Transform| {
        if let Some(perm) = matching(layout, &t)
            && !found
                .iter()
                .any(|s| s.perm == perm && same(&s.transform, &t))
        {
            found.push(Symmetry { transform: t, perm });
        }
    };
    try_add(Transform::Rotation { angle_rad: 0.0 });
    let Some(m0) = layout.mics.first() else {
        return found;
    };
    // Reference azimuths of mic 0: its position and (for a directional mic) its look.
    let refs = |m: &Mic| {
        let mut a = Vec::new();
        if m.position[0].hypot(m.position[1]) > POSITION_TOL_M {
            a.push(m.position[1].atan2(m.position[0]));
        }
        if let Some(u) = look(m).filter(|u| u[0].hypot(u[1]) > 1e-3) {
            a.push(u[1].atan2(u[0]));
        }
        a
    };
    let a0 = refs(m0);
    for mj in &layout.mics {
        for &aj in &refs(mj) {
            for &ai in &a0 {
                try_add(Transform::Rotation {
                    angle_rad: canonical((aj - ai).rem_euclid(TAU), TAU),
                });
                try_add(Transform::Reflection {
                    axis_rad: canonical((0.5 * (ai + aj)).rem_euclid(PI), PI),
                });
            }
        }
    }
    found.sort_by(|a, b| key(&a.transform).total_cmp(&key(&b.transform)));
    found
}

/// Snaps angles within 1e-9 of the period to 0, so the identity is found once.
fn canonical(a: f64, period: f64) -> f64 {
    if a < 1e-9 || period - a < 1e-9 {
        0.0
    } else {
        a
    }
}

fn key(t: &Transform) -> f64 {
    match *t {
        Transform::Rotation { angle_rad } => angle_rad,
        Transform::Reflection { axis_rad } => 10.0 + axis_rad,
    }
}

fn same(a: &Transform, b: &Transform) -> bool {
    match (*a, *b) {
        (Transform::Rotation { angle_rad: x }, Transform::Rotation { angle_rad: y })
        | (Transform::Reflection { axis_rad: x }, Transform::Reflection { axis_rad: y }) => {
            (x - y).abs() < 1e-6
        }
        _ => false,
    }
}

/// The unit look vector of a directional mic (`None` for omni or unknown look).
fn look(m: &Mic) -> Option<[f64; 3]> {
    let az = m.look_azimuth_deg?.to_radians();
    let el = m.look_elevation_deg.unwrap_or(0.0).to_radians();
    if m.p.is_some_and(|p| p >= 1.0) {
        return None;
    }
    Some([el.cos() * az.cos(), el.cos() * az.sin(), el.sin()])
}

/// The permutation under which `t` maps the layout onto itself, if it does.
fn matching(layout: &Layout, t: &Transform) -> Option<Vec<usize>> {
    let mut perm = Vec::with_capacity(layout.mics.len());
    for m in &layout.mics {
        let q = t.map_point(m.position);
        let lq = look(m).map(|u| t.map_point(u));
        let j = layout.mics.iter().position(|n| {
            distance(q, n.position) < POSITION_TOL_M
                && n.p.unwrap_or(0.5) == m.p.unwrap_or(0.5)
                && match (lq, look(n)) {
                    (None, None) => true,
                    (Some(a), Some(b)) => angle(a, b) < LOOK_TOL_RAD,
                    _ => false,
                }
        })?;
        if perm.contains(&j) {
            return None;
        }
        perm.push(j);
    }
    Some(perm)
}

fn angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]).clamp(-1.0, 1.0);
    d.acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Mic;

    fn mic(x: f64, y: f64, z: f64, look_deg: Option<f64>) -> Mic {
        Mic {
            position: [x, y, z],
            pattern: None,
            p: look_deg.map(|_| 0.5),
            look_azimuth_deg: look_deg,
            look_elevation_deg: look_deg.map(|_| 0.0),
        }
    }

    fn layout(mics: Vec<Mic>) -> Layout {
        Layout {
            name: None,
            frame: None,
            mics,
        }
    }

    fn stretch4() -> Layout {
        layout(vec![
            mic(0.12, 0.12, 0.95, Some(45.0)),
            mic(0.12, -0.12, 0.95, Some(-45.0)),
            mic(-0.12, 0.12, 0.95, Some(135.0)),
            mic(-0.12, -0.12, 0.95, Some(-135.0)),
        ])
    }

    #[test]
    fn stretch4_has_the_eight_symmetries_of_the_square() {
        let s = find_symmetries(&stretch4());
        assert_eq!(s.len(), 8, "{s:#?}");
        assert!(s[0].is_identity());
        let rot: Vec<f64> = s
            .iter()
            .filter_map(|x| match x.transform {
                Transform::Rotation { angle_rad } => Some(angle_rad.to_degrees().round()),
                _ => None,
            })
            .collect();
        assert_eq!(rot, vec![0.0, 90.0, 180.0, 270.0]);
        // A quarter turn counter-clockwise takes front-left to back-left, front-right to
        // front-left; a person in front (0°) appears at the left (90°).
        let q = &s[1];
        assert_eq!(q.perm, vec![2, 0, 3, 1]);
        assert!((q.transform.map_azimuth(0.0) - PI / 2.0).abs() < 1e-9);
        // The left-right mirror (axis 0°) swaps FL/FR and BL/BR and negates azimuths.
        let m = s
            .iter()
            .find(|x| matches!(x.transform, Transform::Reflection { axis_rad } if axis_rad == 0.0))
            .unwrap();
        assert_eq!(m.perm, vec![1, 0, 3, 2]);
        assert!((m.transform.map_azimuth(0.5) - (TAU - 0.5)).abs() < 1e-9);
        assert_eq!(
            m.permute(&["fl", "fr", "bl", "br"]),
            vec!["fr", "fl", "br", "bl"]
        );
    }

    #[test]
    fn line4_has_only_its_left_right_mirror() {
        let l = layout(
            [0.09, 0.03, -0.03, -0.09]
                .iter()
                .map(|&y| mic(0.2, y, 0.25, Some(0.0)))
                .collect(),
        );
        let s = find_symmetries(&l);
        assert_eq!(s.len(), 2, "{s:#?}");
        assert_eq!(s[1].perm, vec![3, 2, 1, 0]);
        assert!(matches!(s[1].transform, Transform::Reflection { axis_rad } if axis_rad == 0.0));
    }

    #[test]
    fn mono_keeps_its_own_radial_mirror_and_an_asymmetric_layout_only_the_identity() {
        let mono = layout(vec![mic(0.12, 0.12, 0.95, Some(45.0))]);
        let s = find_symmetries(&mono);
        assert_eq!(s.len(), 2, "{s:#?}");
        assert!(
            matches!(s[1].transform, Transform::Reflection { axis_rad } if (axis_rad - PI / 4.0).abs() < 1e-9)
        );
        // Looking 10° off its radial line: no mirror maps it onto itself.
        let off = layout(vec![mic(0.12, 0.12, 0.95, Some(55.0))]);
        assert_eq!(find_symmetries(&off).len(), 1);
        let asym = layout(vec![
            mic(0.12, 0.12, 0.95, Some(45.0)),
            mic(0.10, -0.13, 0.95, Some(-45.0)),
            mic(-0.12, 0.12, 1.10, Some(135.0)),
        ]);
        let s = find_symmetries(&asym);
        assert_eq!(s.len(), 1);
        assert!(s[0].is_identity());
    }

    #[test]
    fn omni_mics_ignore_the_look_and_patterns_must_match() {
        // Four omnis on a square: D4 again, whatever look fields say.
        let mut l = stretch4();
        for m in &mut l.mics {
            m.p = Some(1.0);
        }
        assert_eq!(find_symmetries(&l).len(), 8);
        // One supercardioid among cardioids breaks every symmetry that moves it.
        let mut l = stretch4();
        l.mics[0].p = Some(0.37);
        let s = find_symmetries(&l);
        assert!(s.iter().all(|x| x.perm[0] == 0), "{s:#?}");
        assert_eq!(s.len(), 2); // identity and the mirror through mic 0's diagonal
    }

    #[test]
    fn a_layout_without_look_fields_uses_positions_only() {
        let l = Layout::square4(0.1, 1.0);
        assert_eq!(find_symmetries(&l).len(), 8);
    }
}
