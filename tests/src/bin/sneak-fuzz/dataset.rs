//! Fuzzes train's dataset loading (`read_csv`, `read_clip`, `AugBank::load`) with mutated
//! CSVs and clips.

use crate::mutate::{Rng, chance, mutate_text, pick};
use crate::report::{Calls, Res, err};
use crate::tokens::CSV_TOKENS;
use crate::wav::{WavSpec, check_channels, gen_valid_wav, gen_wav};
use rand::RngExt;
use std::fmt::Write as _;
use std::path::Path;

fn base_csv(rng: &mut Rng) -> (String, Vec<String>) {
    let mut s = String::from("path,person,centerpoint_x,depth,emptycond,classes\n");
    let mut paths = Vec::new();
    let room = *pick(rng, &["synth-00", "synth-01", "lab"]);
    for _ in 0..rng.random_range(1..7) {
        let robot = *pick(rng, &["static", "dynamic"]);
        let take = rng.random_range(0..3);
        let idx = rng.random_range(0..200);
        if chance(rng, 0.7) {
            let (style, class) = *pick(
                rng,
                &[("still", 1), ("sneaky", 2), ("normal", 3), ("loud", 4)],
            );
            let p = format!(
                "20240101_{room}_p{}_{style}_{robot}_{take}_{idx}",
                rng.random_range(0..3)
            );
            let _ = writeln!(
                s,
                "{p},1,{:.3},{:.3},20240101_{room}_empty_{robot},{class}",
                rng.random::<f64>() * 1440.0,
                0.3 + rng.random::<f64>() * 5.0
            );
            paths.push(p);
        } else {
            let p = format!("20240101_{room}_empty_{robot}_{take}_{idx}");
            let _ = writeln!(s, "{p},0,-1,-1,20240101_{room}_empty_{robot},0");
            paths.push(p);
        }
    }
    (s, paths)
}

fn clip_wav(rng: &mut Rng) -> Vec<u8> {
    if chance(rng, 0.3) {
        return gen_wav(rng).0;
    }
    let spec = WavSpec {
        channels: 4,
        rate: 44100,
        bits: 32,
        float: true,
        frames: rng.random_range(1..4000),
        extensible: false,
    };
    let special = chance(rng, 0.2);
    gen_valid_wav(rng, spec, special)
}

pub(crate) fn run_dataset(rng: &mut Rng, calls: &mut Calls, dir: &Path) {
    use sneak_train::data::{AugBank, CLIP_SAMPLES, read_clip, read_csv};
    let (csv, paths) = base_csv(rng);
    let bytes = if chance(rng, 0.05) {
        csv.clone().into_bytes()
    } else {
        mutate_text(rng, &csv, ',', CSV_TOKENS)
    };
    if calls.verbose {
        calls.desc = String::from_utf8_lossy(&bytes).into_owned();
        println!("---- data.csv ----\n{}\n----", calls.desc);
    }
    if std::fs::write(dir.join("data.csv"), &bytes).is_err() {
        return;
    }
    for p in paths.iter().take(2) {
        let d = dir.join(p);
        if std::fs::create_dir_all(&d).is_ok() {
            let _ = std::fs::write(d.join("audio.wav"), clip_wav(rng));
        }
    }
    let threshold = if chance(rng, 0.05) {
        *pick(rng, &[f32::NAN, f32::INFINITY, -1.0, 0.0])
    } else {
        1.5
    };
    let mut clips = Vec::new();
    calls.probe("sneak_train::data::read_csv", || {
        match read_csv(dir, threshold) {
            Ok(c) => {
                let bad = c.iter().enumerate().find_map(|(i, k)| {
                    [
                        ("theta", k.theta),
                        ("centerpoint_x", k.centerpoint_x),
                        ("depth", k.depth),
                        ("far", k.far),
                        ("class", k.class),
                    ]
                    .into_iter()
                    .find(|(_, v)| !v.is_finite())
                    .map(|(f, v)| format!("row {}: {f} = {v}", i + 1))
                });
                clips = c;
                match bad {
                    Some(b) => Res::NonFinite(format!("accepted clip: {b}")),
                    None => Res::Ok,
                }
            }
            Err(e) => err(&e),
        }
    });
    let mut to_read: Vec<String> = clips.iter().take(2).map(|c| c.path.clone()).collect();
    if to_read.is_empty() {
        to_read.push(paths[0].clone());
    }
    for p in to_read {
        calls.probe("sneak_train::data::read_clip", || {
            match read_clip(dir, &p) {
                Ok(a) => {
                    if a.channels.iter().any(|c| c.len() != CLIP_SAMPLES) {
                        return Res::Bad(format!(
                            "clip of {} frames, expected {CLIP_SAMPLES}",
                            a.len()
                        ));
                    }
                    check_channels(&a.channels)
                }
                Err(e) => err(&e),
            }
        });
    }
    if chance(rng, 0.1) {
        let empty = dir.join("empty");
        if std::fs::create_dir_all(&empty).is_err() {
            return;
        }
        let aug = "path,length\nroom_empty_static.wav,25.0\n";
        let aug = if chance(rng, 0.8) {
            mutate_text(rng, aug, ',', CSV_TOKENS)
        } else {
            aug.as_bytes().to_vec()
        };
        let _ = std::fs::write(empty.join("empty_aug.csv"), aug);
        let _ = std::fs::write(empty.join("room_empty_static.wav"), clip_wav(rng));
        let feat = sneak_train::featurizer::Featurizer::new(&Default::default(), 4, None)
            .expect("paper features need no layout");
        calls.probe("sneak_train::data::AugBank::load", || {
            match AugBank::load(&empty, &feat) {
                Ok(Some(b)) => {
                    for p in &b.profiles {
                        if let Some(k) = p.iter().position(|v| !v.is_finite()) {
                            return Res::NonFinite(format!("profile value {k} = {}", p[k]));
                        }
                    }
                    Res::Ok
                }
                Ok(None) => Res::Ok,
                Err(e) => err(&e),
            }
        });
    }
}
