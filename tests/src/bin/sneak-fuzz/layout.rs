//! Fuzzes `MicLayout::from_toml_str`, its TOML round trip and `world_mics` with mutated TOML.

use crate::config::first_non_finite;
use crate::mutate::{Rng, chance, mutate_text, pick};
use crate::report::{Calls, Res, err};
use crate::tokens::TOML_TOKENS;
use rand::RngExt;

pub(crate) fn run_layout(rng: &mut Rng, calls: &mut Calls) {
    use sneak_scenes::{MicLayout, MicPerturbation, RobotPose, StretchGeometry};
    let (_, base) = *pick(rng, &sneak_scenes::layout::PRESETS);
    let bytes = if chance(rng, 0.03) {
        base.as_bytes().to_vec()
    } else {
        mutate_text(rng, base, '=', TOML_TOKENS)
    };
    let text = String::from_utf8_lossy(&bytes).into_owned();
    if calls.verbose {
        calls.desc = text.clone();
        println!("---- layout ----\n{text}\n----");
    }
    let robot = StretchGeometry::RE1;
    let mut accepted = None;
    calls.probe(
        "sneak_scenes::MicLayout::from_toml_str",
        || match MicLayout::from_toml_str(&text, "fuzz.toml", &robot) {
            Ok(l) => {
                let r = match first_non_finite(&l) {
                    Some(p) => Res::NonFinite(format!("accepted layout holds {p}")),
                    None => Res::Ok,
                };
                accepted = Some(l);
                r
            }
            Err(e) => err(&e),
        },
    );
    let Some(layout) = accepted else { return };
    let pose = RobotPose {
        x_m: rng.random::<f64>() * 10.0,
        y_m: rng.random::<f64>() * 10.0,
        yaw_rad: rng.random::<f64>() * 7.0 - 3.5,
    };
    let n = layout.len();
    let jitter = MicPerturbation {
        gains_db: (0..n).map(|_| rng.random::<f64>() * 6.0 - 3.0).collect(),
        position_jitter_m: (0..n)
            .map(|_| std::array::from_fn(|_| rng.random::<f64>() * 0.01))
            .collect(),
        look_jitter_rad: (0..n)
            .map(|_| [rng.random::<f64>() * 0.1, rng.random::<f64>() * 0.1])
            .collect(),
        capsules: Vec::new(),
    };
    calls.probe("sneak_scenes::MicLayout::world_mics", || {
        let w = layout.world_mics(pose, &jitter);
        if w.len() != n {
            return Res::Bad(format!("{} world mics for {n} mics", w.len()));
        }
        match first_non_finite(&w) {
            Some(p) => Res::NonFinite(format!("world mics hold {p}")),
            None => Res::Ok,
        }
    });
    calls.probe(
        "sneak_scenes::MicLayout::to_toml_string (round trip)",
        || match layout.to_toml_string() {
            Ok(t) => match MicLayout::from_toml_str(&t, "round-trip.toml", &robot) {
                Ok(back) if back == layout => Res::Ok,
                Ok(_) => Res::Bad("the layout does not round-trip through TOML".into()),
                Err(e) => Res::Bad(format!("its own TOML is refused: {e}")),
            },
            Err(e) => err(&e),
        },
    );
}
