//! Fuzzes `GenConfig::from_toml_str`, `validate`, `plan` and `Scene::sample` with mutated TOML.

use crate::mutate::{Rng, chance, mutate_text};
use crate::report::{Calls, Res, err};
use crate::tokens::TOML_TOKENS;
use rand::RngExt;
use std::path::Path;
use std::sync::OnceLock;

/// The first non-finite float in a serialisable value, as a TOML path.
pub(crate) fn first_non_finite<T: serde::Serialize>(v: &T) -> Option<String> {
    fn walk(v: &serde_json::Value, path: &str) -> Option<String> {
        match v {
            serde_json::Value::Null => Some(path.to_string()),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => {
                o.iter().find_map(|(k, x)| walk(x, &format!("{path}.{k}")))
            }
            _ => None,
        }
    }
    // serde_json writes NaN and ±inf as null; Option::None is skipped or null as well, so
    // only report a null that is a float in the TOML form too.
    let j = serde_json::to_value(v).ok()?;
    let t = toml::Value::try_from(v).ok();
    fn toml_bad(v: &toml::Value, path: &str) -> Option<String> {
        match v {
            toml::Value::Float(f) if !f.is_finite() => Some(format!("{path} = {f}")),
            toml::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| toml_bad(x, &format!("{path}[{i}]"))),
            toml::Value::Table(t) => t
                .iter()
                .find_map(|(k, x)| toml_bad(x, &format!("{path}.{k}"))),
            _ => None,
        }
    }
    match t {
        Some(t) => toml_bad(&t, ""),
        None => walk(&j, "").map(|p| format!("{p} = null (NaN or inf?)")),
    }
}

pub(crate) fn run_config(rng: &mut Rng, calls: &mut Calls) {
    static BASE: OnceLock<String> = OnceLock::new();
    let base = BASE.get_or_init(sneak_gen::config::default_config_text);
    let bytes = if chance(rng, 0.03) {
        base.clone().into_bytes()
    } else if chance(rng, 0.05) {
        // A small file of a few random lines of the default.
        let lines: Vec<&str> = base.lines().collect();
        let mut s = String::new();
        for _ in 0..rng.random_range(1..6) {
            s.push_str(lines[rng.random_range(0..lines.len())]);
            s.push('\n');
        }
        mutate_text(rng, &s, '=', TOML_TOKENS)
    } else {
        mutate_text(rng, base, '=', TOML_TOKENS)
    };
    let text = String::from_utf8_lossy(&bytes).into_owned();
    if calls.verbose {
        calls.desc = text.clone();
        println!("---- config ----\n{text}\n----");
    }
    let mut accepted = None;
    calls.probe("sneak_gen::config::GenConfig::from_toml_str", || {
        match sneak_gen::config::GenConfig::from_toml_str(&text, Path::new("fuzz.toml")) {
            Ok(cfg) => {
                let r = match first_non_finite(&cfg) {
                    Some(p) => Res::NonFinite(format!("accepted config holds {p}")),
                    None => Res::Ok,
                };
                accepted = Some(cfg);
                r
            }
            Err(e) => err(&e),
        }
    });
    let Some(cfg) = accepted else { return };
    calls.probe("sneak_gen::config::GenConfig::validate", || {
        match cfg.validate() {
            Ok(()) => Res::Ok,
            Err(e) => Res::Bad(format!("from_toml_str accepted what validate refuses: {e}")),
        }
    });
    calls.probe("sneak_gen::plan::plan", || {
        let plan = sneak_gen::plan::plan(&cfg);
        match plan
            .iter()
            .find(|r| !r.length_s.is_finite() || r.length_s < 0.0)
        {
            Some(r) => Res::NonFinite(format!("recording {} has length_s {}", r.index, r.length_s)),
            None => Res::Ok,
        }
    });
    let seed = rng.random::<u64>();
    calls.probe(
        "sneak_scenes::Scene::sample",
        || match sneak_scenes::Scene::sample(&cfg.scene, seed) {
            Ok(scene) => match first_non_finite(&scene) {
                Some(p) => Res::NonFinite(format!("sampled scene holds {p}")),
                None => Res::Ok,
            },
            Err(e) => err(&e),
        },
    );
}
