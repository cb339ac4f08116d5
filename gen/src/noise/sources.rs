//! Directional room noise: stationary point sources beside the diffuse field.
//!
//! Real rooms have noise that comes from somewhere — a ceiling HVAC diffuser, a computer or a
//! fridge on the floor — and a classical localiser points at it whenever the person is quiet.
//! Each room gets `count` such sources (drawn per room), each with a kind, a position, its own
//! spectrum and a level: the power it adds at the mics re the diffuse field (dB). The renderer
//! radiates each through the room's RIRs (furniture and the robot's body occlude) to every mic.
//!
//! | kind | where | spectrum [est] |
//! |---|---|---|
//! | `hvac` | ceiling, 5 cm below it, ≥ 0.5 m from the walls | airflow: flat to 200–500 Hz, −5 dB/oct above, a 40–120 Hz rumble bump |
//! | `computer` | floor, 0.25 m up, 0.1 m from a wall | fan: bump at 0.6–2 kHz, blade pass 100–300 Hz and harmonics |
//! | `fridge` | floor (its compressor at the back), 0.3 m up, 0.1 m from a wall | compressor: twice the mains frequency and harmonics, broadband below ~300 Hz |

use crate::noise::spectrum::Spectrum;
use crate::range::Span;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// What a point source is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SourceKind {
    /// A ceiling air diffuser.
    Hvac,
    /// A desktop computer on the floor.
    Computer,
    /// A fridge against a wall.
    Fridge,
}

/// Ranges of the directional sources, drawn per room.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PointSourcesConfig {
    /// How many sources a room has, inclusive range (`[0, 0]` = none).
    pub count: [u32; 2],
    /// Each source's power at the mics re the diffuse field (dB).
    pub level_db: Span,
    /// Kinds to draw from (uniformly).
    pub kinds: Vec<SourceKind>,
}

impl Default for PointSourcesConfig {
    fn default() -> Self {
        PointSourcesConfig {
            count: [0, 3],
            level_db: Span::new(0.0, 8.0),
            kinds: vec![SourceKind::Hvac, SourceKind::Computer, SourceKind::Fridge],
        }
    }
}

impl PointSourcesConfig {
    /// Checks the values; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> crate::Result<()> {
        let [lo, hi] = self.count;
        if lo > hi || hi > 8 {
            return Err(crate::GenError::field(
                format!("{prefix}.count"),
                format!("{:?}", self.count),
                "must be ordered [lo, hi] with hi <= 8",
            ));
        }
        if hi > 0 && self.kinds.is_empty() {
            return Err(crate::GenError::field(
                format!("{prefix}.kinds"),
                "[]",
                "must list at least one of hvac, computer, fridge when count allows sources",
            ));
        }
        self.level_db
            .validate_within(&format!("{prefix}.level_db"), -60.0, 30.0)
    }
}

/// One drawn source of a room.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointSource {
    /// Its kind.
    pub kind: SourceKind,
    /// World position (m).
    pub position_m: [f64; 3],
    /// Power at the mics re the diffuse field (dB).
    pub level_db: f64,
    /// Its dry spectrum.
    pub spectrum: Spectrum,
}

/// Draws a room's sources; `size_m` is the room's (length, width, height), `mains_hz` its
/// mains frequency and `free(x, y)` whether a floor point is clear of furniture (floor
/// sources take up to 20 tries to land on one).
pub fn draw_sources<R: Rng + ?Sized>(
    cfg: &PointSourcesConfig,
    size_m: [f64; 3],
    mains_hz: f64,
    free: &dyn Fn([f64; 2]) -> bool,
    rng: &mut R,
) -> Vec<PointSource> {
    let [lo, hi] = cfg.count;
    if hi == 0 || cfg.kinds.is_empty() {
        return Vec::new();
    }
    let n = rng.random_range(lo..=hi);
    (0..n)
        .map(|_| {
            let kind = cfg.kinds[rng.random_range(0..cfg.kinds.len())];
            let mut position_m = [0.0; 3];
            for _ in 0..20 {
                position_m = match kind {
                    SourceKind::Hvac => [
                        uniform(rng, 0.5, size_m[0] - 0.5),
                        uniform(rng, 0.5, size_m[1] - 0.5),
                        size_m[2] - 0.05,
                    ],
                    SourceKind::Computer => against_wall(rng, size_m, 0.1, 0.25),
                    SourceKind::Fridge => against_wall(rng, size_m, 0.1, 0.3),
                };
                // The ceiling is above every piece of furniture.
                if kind == SourceKind::Hvac || free([position_m[0], position_m[1]]) {
                    break;
                }
            }
            PointSource {
                kind,
                position_m,
                level_db: cfg.level_db.draw(rng),
                spectrum: spectrum(kind, mains_hz, rng),
            }
        })
        .collect()
}

/// Uniform in `[lo, hi)`; the midpoint when the range is empty (a room too small for it).
pub(crate) fn uniform<R: Rng + ?Sized>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        lo + (hi - lo) * rng.random::<f64>()
    } else {
        0.5 * (lo + hi)
    }
}

/// A point `gap_m` in front of a random wall, `z_m` up, ≥ 0.3 m from the corners.
pub(crate) fn against_wall<R: Rng + ?Sized>(
    rng: &mut R,
    size_m: [f64; 3],
    gap_m: f64,
    z_m: f64,
) -> [f64; 3] {
    let [lx, ly, _] = size_m;
    match rng.random_range(0..4u32) {
        0 => [gap_m, uniform(rng, 0.3, ly - 0.3), z_m],
        1 => [lx - gap_m, uniform(rng, 0.3, ly - 0.3), z_m],
        2 => [uniform(rng, 0.3, lx - 0.3), gap_m, z_m],
        _ => [uniform(rng, 0.3, lx - 0.3), ly - gap_m, z_m],
    }
}

/// The dry spectrum of a kind (see the module table).
fn spectrum<R: Rng + ?Sized>(kind: SourceKind, mains_hz: f64, rng: &mut R) -> Spectrum {
    match kind {
        SourceKind::Hvac => Spectrum {
            tilt_db_per_octave: -5.0,
            corner_hz: uniform(rng, 200.0, 500.0),
            bump_hz: uniform(rng, 40.0, 120.0),
            bump_db: uniform(rng, 3.0, 12.0),
            bump_width_oct: 0.7,
            tones: Vec::new(),
        },
        SourceKind::Computer => {
            let f0 = uniform(rng, 100.0, 300.0);
            let tone = uniform(rng, -12.0, -3.0);
            Spectrum {
                tilt_db_per_octave: -4.0,
                corner_hz: uniform(rng, 600.0, 2000.0),
                bump_hz: uniform(rng, 600.0, 2000.0),
                bump_db: 6.0,
                bump_width_oct: 1.0,
                tones: (1..=4)
                    .map(|h| (f0 * h as f64, tone - 4.0 * (h - 1) as f64))
                    .collect(),
            }
        }
        SourceKind::Fridge => {
            let tone = uniform(rng, -6.0, 3.0);
            Spectrum {
                tilt_db_per_octave: -8.0,
                corner_hz: uniform(rng, 150.0, 300.0),
                bump_hz: 2.0 * mains_hz,
                bump_db: 0.0,
                bump_width_oct: 1.0,
                tones: (1..=5)
                    .map(|h| (2.0 * mains_hz * h as f64, tone - 3.0 * (h - 1) as f64))
                    .collect(),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn sources_lie_inside_the_room_and_counts_follow_the_range() {
        let cfg = PointSourcesConfig::default();
        let size = [4.0, 3.0, 2.6];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0usize; 4];
        for _ in 0..200 {
            let s = draw_sources(&cfg, size, 50.0, &|_| true, &mut rng);
            counts[s.len()] += 1;
            for p in &s {
                let [x, y, z] = p.position_m;
                assert!(x > 0.0 && x < size[0] && y > 0.0 && y < size[1] && z > 0.0 && z < size[2]);
                assert!((0.0..=8.0).contains(&p.level_db));
            }
        }
        assert!(counts.iter().all(|&c| c > 20), "{counts:?}");
        let none = PointSourcesConfig {
            count: [0, 0],
            ..PointSourcesConfig::default()
        };
        assert!(draw_sources(&none, size, 50.0, &|_| true, &mut rng).is_empty());
    }
}
