//! The generator configs shipped under `train/configs/` load and validate; the pretrain preset
//! widens every noise level of the default and adds room events, the wide-noise config is that
//! preset without the events.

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

/// What the pretrain preset widens: every noise level span holds the default's and is wider,
/// the person-to-noise ratios are the default's, room events are on (off by default).
#[test]
fn the_pretrain_preset_widens_every_noise_level_and_adds_room_events() {
    let (pre, def) = (Preset::Pretrain.config(), GenConfig::default());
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
    for ((key, d), (_, w)) in spans(&def.noise).into_iter().zip(spans(&pre.noise)) {
        assert!(
            w.lo() <= d.lo() && w.hi() >= d.hi(),
            "{key}: {w:?} holds {d:?}"
        );
        assert!(
            w.hi() - w.lo() > d.hi() - d.lo(),
            "{key}: {w:?} wider than {d:?}"
        );
    }
    assert_eq!(pre.noise.pnr_db, def.noise.pnr_db);
    assert!(pre.noise.events.enabled() && !def.noise.events.enabled());
}

/// The shipped ablation config is the pretrain preset without its room events, nothing else.
#[test]
fn the_wide_noise_config_is_the_pretrain_preset_without_room_events() {
    let wide = GenConfig::load(&configs_dir().join("gen-pretrain-wide-noise.toml")).unwrap();
    let pre = Preset::Pretrain.config();
    assert!(!wide.noise.events.enabled());
    let mut expected = pre.clone();
    expected.noise.events = wide.noise.events.clone();
    assert_eq!(wide, expected);
}
