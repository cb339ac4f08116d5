//! Built-in starting points for a config ([`Preset`]): what `sneak-gen generate --preset` and
//! `sneak-train pretrain --generate PRESET` start from.

use crate::config::{GenConfig, NoiseConfig};
use crate::range::Span;
use serde::{Deserialize, Serialize};

/// A named config.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// 4 rooms x 1 min of walking (+ empties), 853 MB: 3-4 s on 2 idle cores once built.
    Default,
    /// 2 rooms x 0.8 min: seconds; for smoke runs.
    Tiny,
    /// 8 rooms x 10 min: ~15 GB (every second is stored 4x by the overlapping clips;
    /// `--compact` stores it once).
    Large,
    /// 64 rooms x 0.4 min (+ a quarter of that empty), ~5 GB: many short recordings in
    /// widely drawn rooms, for pretraining (train/configs/transfer.toml). Room size, materials,
    /// furniture, participants and robot pose are drawn per room or recording as by default;
    /// the mid-frequency T60 over 0.2-1.2 s (default 0.2-1.0 s); every noise level drawn wider
    /// than by default and room events that are not footsteps (doors, chairs, keys, knocks) in
    /// empty and person recordings alike, so that presence means footsteps in rooms sneak did
    /// not make (docs/transfer.md).
    Pretrain,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Preset; 4] = [
        Preset::Default,
        Preset::Tiny,
        Preset::Large,
        Preset::Pretrain,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Default => "default",
            Preset::Tiny => "tiny",
            Preset::Large => "large",
            Preset::Pretrain => "pretrain",
        }
    }

    /// The preset by name.
    pub fn from_name(s: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == s)
    }

    /// The config it stands for.
    pub fn config(self) -> GenConfig {
        let mut c = GenConfig::default();
        match self {
            Preset::Default => {}
            Preset::Tiny => {
                c.rooms = 2;
                c.minutes = 0.8;
                c.empty_fraction = 0.25;
                c.emptycond_s = 23.0;
            }
            Preset::Large => {
                c.rooms = 8;
                c.minutes = 10.0;
                c.max_take_s = 60.0;
            }
            Preset::Pretrain => {
                c.rooms = 64;
                c.minutes = 0.4;
                c.empty_fraction = 0.25;
                c.emptycond_s = 23.0;
                c.scene.rt60_s = [0.2, 1.2];
                widen_noise(&mut c.noise);
                c.noise.events.rate_per_min = Span::new(0.0, 6.0);
                c.noise.events.level_db = Span::new(-10.0, 10.0);
            }
        }
        c
    }
}

/// The pretrain preset's noise levels (dB; the default's in brackets): the balance of the
/// diffuse field, the rooms' point sources and the robot's fans and wheels runs from a
/// diffuse-dominated room to one where a few point sources are all there is; the
/// person-to-noise ratios stay the recorded dataset's.
fn widen_noise(n: &mut NoiseConfig) {
    n.ego_db = Span::new(-8.0, 10.0); // [-3, 6]
    n.powered_db = Span::new(-6.0, 16.0); // [2, 10]
    n.ambient.tilt_db_per_octave = Span::new(-7.0, 0.0); // [-5, -2]
    n.ambient.hvac_bump_db = Span::new(0.0, 20.0); // [0, 15]
    n.ambient.hum_db = Span::new(-40.0, -10.0); // [-40, -20]
    n.sources.level_db = Span::new(-6.0, 20.0); // [0, 8]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_found_by_name() {
        for p in Preset::ALL {
            p.config().validate().unwrap();
            assert_eq!(Preset::from_name(p.name()), Some(p));
        }
        assert_eq!(Preset::from_name("huge"), None);
    }
}
