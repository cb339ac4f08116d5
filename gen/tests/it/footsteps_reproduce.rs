//! One seed scheme: `sneak-gen footsteps --seed S --walker W` renders exactly the dry steps of
//! recording W of a dataset generated with seed S (its style, and the floor and shoe its
//! `meta/recordings/NNNNN.json` records): every step's peak equals the recording's
//! `footsteps[i].dry_peak` to the bit.

use sneak_footsteps::Style;
use sneak_gen::plan::{RecordingKind, plan};
use sneak_gen::preset::Preset;
use sneak_gen::render::Renderer;
use std::process::Command;

#[test]
fn sneak_gen_footsteps_renders_a_datasets_dry_steps() {
    let mut cfg = Preset::Tiny.config();
    cfg.seed = 31;
    cfg.minutes = 0.3;
    let renderer = Renderer::new(&cfg).unwrap();
    let people: Vec<_> = plan(&cfg)
        .into_iter()
        // `still` takes shift their weight without steps.
        .filter(|r| matches!(r.kind, RecordingKind::Person { style, .. } if style != Style::Still))
        .take(2)
        .collect();
    assert_eq!(people.len(), 2);
    let tmp = tempfile::tempdir().unwrap();
    for rec in &people {
        let RecordingKind::Person { style, .. } = rec.kind else {
            unreachable!()
        };
        let info = renderer.render(rec).unwrap().info;
        let steps = &info.footsteps;
        assert!(
            steps.len() >= 3,
            "recording {} has {} steps",
            rec.index,
            steps.len()
        );
        let dir = tmp.path().join(format!("walker{}", rec.index));
        let floor = info
            .floor
            .expect("a person recording records its floor")
            .to_string();
        let shoe = info.shoe.expect("and its shoe").to_string();
        let run = |walker: usize| {
            let out = Command::new(env!("CARGO_BIN_EXE_sneak-gen"))
                .args([
                    "footsteps",
                    "--style",
                    &style.to_string(),
                    "--floor",
                    &floor,
                ])
                .args(["--shoe", &shoe, "--seed", &cfg.seed.to_string()])
                .args([
                    "--walker",
                    &walker.to_string(),
                    "-n",
                    &steps.len().to_string(),
                ])
                .arg("--out")
                .arg(dir.join(walker.to_string()))
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            (0..steps.len())
                .map(|i| {
                    let name = format!("{style}_{floor}_{shoe}_{i:04}.wav");
                    let w = sneak_format::read_wav(&dir.join(walker.to_string()).join(name));
                    w.unwrap().channels[0]
                        .iter()
                        .fold(0.0f32, |m, v| m.max(v.abs()))
                })
                .collect::<Vec<f32>>()
        };
        let dataset: Vec<f32> = steps.iter().map(|s| s.dry_peak).collect();
        assert_eq!(run(rec.index), dataset, "recording {}", rec.index);
        // Another walker is another person: different draws.
        assert_ne!(run(rec.index + 1000), dataset);
    }
}
