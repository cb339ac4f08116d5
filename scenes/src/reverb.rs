//! Furnishing absorption: what brings a room of hard surfaces to the reverberation time of a
//! lived-in room.
//!
//! The material table holds bare surfaces (plaster, concrete, tiles: α ≈ 0.02 at mid
//! frequencies), so a room drawn from it alone rings for 1–4 s, while furnished offices, labs
//! and homes sit near 0.3–0.8 s. What absorbs in them — upholstery, curtains, shelves of
//! books, clutter, people — is not a wall. An image-source model can only absorb at its six
//! surfaces, so the furnishings' equivalent absorption area is spread over them: every surface
//! keeps its material and also absorbs a fraction `f_b` of what it reflects,
//!
//! ```text
//! α'_b = α_b + f_b (1 − α_b)          (band b; two absorbers in series, so α' ≤ 1)
//! ```
//!
//! `f` has one spectral shape ([`FURNISHING_SHAPE`]) and one level, solved in closed form so
//! that the room's Sabine reverberation time at mid frequencies (the equivalent absorption
//! area averaged over the 500 Hz and 1 kHz octaves) is a drawn target:
//!
//! ```text
//! A* = 24 ln(10) V / (c T60*),   A = Σ_s S_s α_s,   f = (A* − A) / (S − A)
//! ```
//!
//! (Sabine, e.g. Kuttruff, *Room Acoustics*, 5th ed., eq. 5.9; the series rule is the usual
//! way of adding a lining to a surface.) A room already deader than the target is left as its
//! materials make it: furnishings only add absorption.

use crate::room::RoomSpec;
// The T60 target is a room property drawn before any simulation config exists, so it is met
// at the speed of sound every crate assumes: the simulator's default.
use sneak_sim::SPEED_OF_SOUND_M_S;

/// Octave bands (125 Hz … 8 kHz) whose mean defines the mid-frequency T60 (500 Hz, 1 kHz).
pub const MID_BANDS: [usize; 2] = [2, 3];

/// Relative spectrum of the furnishings' absorption per octave band (125 Hz … 8 kHz), 1 at
/// mid frequencies [est]: upholstered seating, curtains and clutter absorb little at 125 Hz
/// and most above 1 kHz (the shape of the upholstered-chair and audience rows of absorption
/// tables), so furnished rooms ring longest in the bass, as measured rooms do.
pub const FURNISHING_SHAPE: [f64; 7] = [0.35, 0.6, 0.9, 1.1, 1.15, 1.15, 1.15];

pub use crate::room::MAX_FURNISHING;

const K60: f64 = 24.0 * std::f64::consts::LN_10;

impl RoomSpec {
    /// Sabine reverberation time per octave band (125 Hz … 8 kHz), seconds, of the surfaces
    /// as the simulator sees them (materials plus furnishing), at `c_m_s`.
    pub fn sabine_rt60_s(&self, c_m_s: f64) -> [f64; 7] {
        sneak_sim::rt60::sabine(&self.to_sim(), c_m_s).0
    }

    /// Mid-frequency Sabine T60 (s): from the absorption area averaged over [`MID_BANDS`].
    pub fn sabine_rt60_mid_s(&self, c_m_s: f64) -> f64 {
        let room = self.to_sim();
        let a = absorption_area_m2(&room);
        let mid = MID_BANDS.iter().map(|&b| a[b]).sum::<f64>() / MID_BANDS.len() as f64;
        K60 * room.volume() / (c_m_s * mid)
    }

    /// The furnishing fractions (per band, [`FURNISHING_SHAPE`] scaled) that bring this room's
    /// mid-frequency Sabine T60 to `rt60_s` at [`SPEED_OF_SOUND_M_S`], ignoring any furnishing it has now;
    /// all zero when its materials alone are already at or below the target.
    pub fn furnishing_for_rt60(&self, rt60_s: f64) -> [f64; 7] {
        let bare = RoomSpec {
            furnishing: [0.0; 7],
            ..self.clone()
        }
        .to_sim();
        let area = bare.surface();
        let a_bare = absorption_area_m2(&bare);
        let mean = |v: &[f64; 7]| MID_BANDS.iter().map(|&b| v[b]).sum::<f64>() / 2.0;
        let target = K60 * bare.volume() / (SPEED_OF_SOUND_M_S * rt60_s);
        // The level of f at the mid bands, from the mean-area Sabine equation; the shape is
        // normalised to 1 there so that the solve is exact for the mean of the two bands
        // whenever the bare α is about equal in them.
        let shape_mid = mean(&FURNISHING_SHAPE);
        let f_mid = (target - mean(&a_bare)) / (area - mean(&a_bare));
        if !(f_mid > 0.0) {
            return [0.0; 7];
        }
        FURNISHING_SHAPE.map(|w| (f_mid * w / shape_mid).min(MAX_FURNISHING))
    }
}

/// Equivalent absorption area per band, m² (Σ_s S_s α_s over the simulator room's walls).
fn absorption_area_m2(room: &sneak_sim::Room) -> [f64; 7] {
    let areas = room.wall_areas();
    std::array::from_fn(|b| {
        areas
            .iter()
            .zip(&room.walls)
            .map(|(s, w)| s * w.bands().0[b])
            .sum()
    })
}

#[cfg(test)]
mod tests {
    use crate::material::Material;
    use crate::room::RoomSpec;
    use sneak_sim::SPEED_OF_SOUND_M_S;

    fn bare(size_m: [f64; 3], m: Material) -> RoomSpec {
        RoomSpec {
            size_m,
            floor: m,
            ceiling: m,
            walls: [m; 4],
            furniture: vec![],
            furnishing: [0.0; 7],
        }
    }

    #[test]
    fn furnishing_reaches_the_target_mid_t60() {
        for (size, t) in [
            ([6.0, 5.0, 3.0], 0.5),
            ([12.0, 10.0, 4.0], 1.0),
            ([3.5, 3.0, 2.4], 0.2),
        ] {
            let mut room = bare(size, Material::Plaster);
            let before = room.sabine_rt60_mid_s(SPEED_OF_SOUND_M_S);
            assert!(before > 2.0, "bare plaster rings long: {before}");
            room.furnishing = room.furnishing_for_rt60(t);
            let after = room.sabine_rt60_mid_s(SPEED_OF_SOUND_M_S);
            // Exact up to the two mid bands' differing bare α (plaster: 0.02 / 0.03).
            assert!(
                (after - t).abs() < 0.03 * t,
                "{size:?}: target {t}, got {after}"
            );
            // Bass rings longer than the mids, as in furnished rooms.
            let per_band = room.sabine_rt60_s(SPEED_OF_SOUND_M_S);
            assert!(per_band[0] > 1.5 * after, "{per_band:?}");
        }
    }

    #[test]
    fn furnishing_never_makes_a_room_livelier() {
        let room = bare([4.0, 4.0, 2.5], Material::AcousticTile);
        let t = room.sabine_rt60_mid_s(SPEED_OF_SOUND_M_S);
        assert!(t < 0.3, "{t}");
        assert_eq!(room.furnishing_for_rt60(0.8), [0.0; 7]);
        let f = bare([4.0, 4.0, 2.5], Material::Plaster).furnishing_for_rt60(0.3);
        assert!(
            f.iter().all(|v| (0.0..=super::MAX_FURNISHING).contains(v)),
            "{f:?}"
        );
    }
}
