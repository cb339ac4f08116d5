//! The generator configs shipped under `train/configs/` load and validate, and the wide-noise
//! pretraining config is what it says: the pretrain preset's rooms with every noise level span
//! holding the default's and wider, the person-to-noise ratios untouched; the events config is
//! that one with room events on.

use sneak_gen::config::{GenConfig, NoiseConfig};
use sneak_gen::preset::Preset;
use std::path::{Path, PathBuf};

fn configs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs")
}

#[test]
fn every_shipped_generator_config_loads() {
    let mut n = 0;
    for e in std::fs::read_dir(configs_dir()).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if name.starts_with("gen-") && name.ends_with(".toml") {
            GenConfig::load(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            n += 1;
        }
    }
    assert!(n >= 2, "{n} generator configs found");
}

#[test]
fn the_wide_noise_config_widens_every_level_and_keeps_the_rest_of_the_preset() {
    let wide = GenConfig::load(&configs_dir().join("gen-pretrain-wide-noise.toml")).unwrap();
    let pre = Preset::Pretrain.config();
    let spans = |n: &NoiseConfig| {
        [
            ("ego_db", n.ego_db),
            ("powered_db", n.powered_db),
            ("ambient.tilt_db_per_octave", n.ambient.tilt_db_per_octave),
            ("ambient.hvac_bump_db", n.ambient.hvac_bump_db),
            ("ambient.hum_db", n.ambient.hum_db),
            ("sources.level_db", n.sources.level_db),
        ]
    };
    for ((key, d), (_, w)) in spans(&pre.noise).into_iter().zip(spans(&wide.noise)) {
        assert!(
            w.lo() <= d.lo() && w.hi() >= d.hi(),
            "{key}: {w:?} holds {d:?}"
        );
        assert!(
            w.hi() - w.lo() > d.hi() - d.lo(),
            "{key}: {w:?} wider than {d:?}"
        );
    }
    assert_eq!(wide.noise.pnr_db, pre.noise.pnr_db);
    // Everything but the noise levels is the pretrain preset's.
    let mut levelled = pre.clone();
    levelled.noise = wide.noise.clone();
    assert_eq!(wide, levelled);
}

/// The events config is the wide-noise config with room events switched on, nothing else.
#[test]
fn the_events_config_is_the_wide_one_with_room_events() {
    let wide = GenConfig::load(&configs_dir().join("gen-pretrain-wide-noise.toml")).unwrap();
    let events = GenConfig::load(&configs_dir().join("gen-pretrain-events.toml")).unwrap();
    assert!(!wide.noise.events.enabled() && events.noise.events.enabled());
    let mut expected = wide.clone();
    expected.noise.events = events.noise.events.clone();
    assert_eq!(events, expected);
}
