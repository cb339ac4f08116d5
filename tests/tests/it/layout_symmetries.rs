//! The built-in mic layouts, as sneak-gen writes them into `meta/layout.json`, have the
//! symmetries their shapes promise (sneak-train's finder, on sneak-scenes' presets).

use sneak_scenes::{MicLayout, StretchGeometry};
use sneak_train::layout::{Layout, Mic};
use sneak_train::symmetry::find_symmetries;

fn preset(name: &str) -> Layout {
    let l = MicLayout::load(name, &StretchGeometry::RE1).expect(name);
    Layout {
        name: Some(l.name.clone()),
        frame: None,
        mics: l
            .mics
            .iter()
            .map(|m| Mic {
                position: m.position_m,
                pattern: None,
                p: Some(m.pattern.omni_weight()),
                look_azimuth_deg: Some(m.look_azimuth_deg),
                look_elevation_deg: Some(m.look_elevation_deg),
            })
            .collect(),
    }
}

#[test]
fn presets_have_the_symmetries_of_their_shapes() {
    // stretch4: the square's 8; line4 and front2: the left-right mirror; mono: the mirror
    // through its own radial line; circle8: the octagon's 16.
    for (name, n) in [
        ("stretch4", 8),
        ("line4", 2),
        ("front2", 2),
        ("mono", 2),
        ("circle8", 16),
    ] {
        let s = find_symmetries(&preset(name));
        assert_eq!(s.len(), n, "{name}: {s:#?}");
        assert!(s[0].is_identity());
    }
}
