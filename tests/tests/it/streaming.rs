//! Rooms streamed from the generator are the clips `sneak-gen generate` writes,
//! sample for sample; the compact form holds the same samples in under 30 % of the bytes and
//! trains from the same features; a fixed streamed pool trains exactly as its written
//! dataset does (same losses, same weights); and a room that cannot be rendered ends a
//! streamed run with an error naming it.

use sneak_format::Storage;
use sneak_gen::config::GenConfig;
use sneak_gen::generate::generate;
use sneak_gen::preset::Preset;
use sneak_train::config::ExperimentConfig;
use sneak_train::data::{ClipSet, ClipStore, read_csv};
use sneak_train::features::Stft;
use sneak_train::stream::{GenerateConfig, Generator, Pool};
use sneak_train::training::{self, TrainOptions};
use std::collections::HashMap;
use std::path::Path;

/// Two small rooms (the tiny preset, shorter).
fn rooms() -> GenConfig {
    let mut c = Preset::Tiny.config();
    c.minutes = 0.3;
    c.seed = 5;
    c
}

fn bytes_under(dir: &Path) -> u64 {
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let m = e.metadata().unwrap();
        n += if m.is_dir() {
            bytes_under(&e.path())
        } else {
            m.len()
        };
    }
    n
}

#[test]
fn streamed_clips_equal_the_written_ones_sample_for_sample() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = rooms();
    let dir = tmp.path().join("written");
    generate(&cfg, &sneak_tests::opts(&dir)).unwrap();
    let written: HashMap<String, _> = read_csv(&dir, 1.7)
        .unwrap()
        .into_iter()
        .map(|c| (c.path.clone(), c))
        .collect();
    let g = Generator::new(cfg.clone()).unwrap();
    let mut n = 0;
    for k in 0..g.rooms() {
        let room = g.render_room(k, 1.7).unwrap();
        for (clip, audio) in &room.clips {
            let w = sneak_format::read_wav(&dir.join(&clip.path).join("audio.wav")).unwrap();
            assert_eq!(&w.channels, audio, "clip {}", clip.path);
            assert_eq!(
                Some(clip),
                written.get(&clip.path),
                "label of {}",
                clip.path
            );
            n += 1;
        }
        assert_eq!(room.emptycond.len(), cfg.robot_states.len());
        for (key, a) in &room.emptycond {
            let w = sneak_format::read_wav(&dir.join("empty").join(format!("{key}.wav"))).unwrap();
            assert_eq!(&w, a, "background {key}");
        }
    }
    assert_eq!(n, written.len(), "every written clip was streamed");
}

#[test]
fn the_compact_form_holds_the_same_samples_and_features_in_under_30_percent() {
    let tmp = tempfile::tempdir().unwrap();
    // One room of the default preset (the yardstick: its 4 rooms measure 23 %).
    let mut cfg = GenConfig {
        rooms: 1,
        ..Default::default()
    };
    let clips_dir = tmp.path().join("clips");
    generate(&cfg, &sneak_tests::opts(&clips_dir)).unwrap();
    cfg.storage = Storage::Compact;
    let compact_dir = tmp.path().join("compact");
    generate(&cfg, &sneak_tests::opts(&compact_dir)).unwrap();
    assert!(matches!(
        ClipStore::open(&compact_dir).unwrap(),
        ClipStore::Compact(_)
    ));
    assert_eq!(
        std::fs::read(clips_dir.join("data.csv")).unwrap(),
        std::fs::read(compact_dir.join("data.csv")).unwrap()
    );
    let (a, b) = (bytes_under(&clips_dir), bytes_under(&compact_dir));
    eprintln!(
        "clip folders {a} bytes, compact {b} bytes ({:.1} %)",
        100.0 * b as f64 / a as f64
    );
    assert!(b * 10 <= a * 3, "compact {b} bytes vs clip folders {a}");

    // What training reads: every clip's features and background profile, from either form.
    let mut exp = ExperimentConfig::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml"),
    )
    .unwrap();
    exp.data.data_dir = clips_dir.clone();
    let clips = read_csv(&clips_dir, 1.7).unwrap();
    let layout = sneak_train::layout::Layout::find(&clips_dir, None)
        .unwrap()
        .map(|l| l.0);
    let (feat, _, _) =
        sneak_train::featurizer::for_data(&exp.features, &exp.data, 4, layout).unwrap();
    let from_clips = ClipSet::new(&exp.data, clips.clone(), &feat, Vec::new(), false).unwrap();
    exp.data.data_dir = compact_dir.clone();
    let from_compact = ClipSet::new(&exp.data, clips, &feat, Vec::new(), false).unwrap();
    let mut stft = Stft::new();
    for i in 0..from_clips.len() {
        let (x, y) = (
            from_clips.item(i, None, &mut stft).unwrap(),
            from_compact.item(i, None, &mut stft).unwrap(),
        );
        assert_eq!(x.spec, y.spec, "features of clip {i}");
        assert_eq!(x.profile, y.profile, "profile of clip {i}");
    }
}

#[test]
fn a_fixed_streamed_pool_trains_exactly_as_its_written_dataset() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = rooms();
    let dir = tmp.path().join("written");
    generate(&cfg, &sneak_tests::opts(&dir)).unwrap();
    let gen_toml = tmp.path().join("rooms.toml");
    std::fs::write(&gen_toml, toml::to_string(&cfg).unwrap()).unwrap();

    let mut exp = ExperimentConfig::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml"),
    )
    .unwrap();
    exp.model.compact_width = 32;
    exp.optim.epochs = 2;
    exp.optim.batch_size = 16;
    exp.optim.max_steps_per_epoch = Some(4);
    let quiet = TrainOptions {
        quiet: true,
        ..Default::default()
    };
    let mut from_disk = exp.clone();
    from_disk.data.data_dir = dir.clone();
    from_disk.out = tmp.path().join("run-disk");
    // Both runs under one guard: no other test's training draws between them.
    let _serial = crate::one_training_at_a_time();
    let a = training::train(&from_disk, &quiet).unwrap();

    let mut streamed = exp.clone();
    streamed.generate = Some(GenerateConfig {
        config: Some(gen_toml),
        pool: Pool::Fixed,
        test_rooms: 0,
        ..Default::default()
    });
    streamed.out = tmp.path().join("run-stream");
    let b = training::train(&streamed, &quiet).unwrap();

    assert_eq!(a.train_clips, b.train_clips);
    assert_eq!(a.steps, b.steps);
    // Epoch 2's losses are computed with the weights epoch 1 left: equal losses in both
    // epochs mean the same batches, features and updates. (model.bpk is not compared: burn
    // stores a random id per parameter.)
    let history = |run: &Path| std::fs::read_to_string(run.join("metrics.csv")).unwrap();
    let loss_columns = |text: String| -> Vec<Vec<String>> {
        text.lines()
            .map(|l| l.split(',').take(7).map(str::to_string).collect())
            .collect()
    };
    let (ha, hb) = (loss_columns(history(&a.out)), loss_columns(history(&b.out)));
    assert_eq!(ha.len(), 3, "header + 2 epochs: {ha:?}");
    assert_eq!(ha, hb, "epoch, step and training losses");
}

#[test]
fn a_rolling_window_moves_on_by_its_new_rooms_each_epoch() {
    let tmp = tempfile::tempdir().unwrap();
    let gen_toml = tmp.path().join("rooms.toml");
    std::fs::write(&gen_toml, toml::to_string(&rooms()).unwrap()).unwrap();
    let mut exp = ExperimentConfig::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml"),
    )
    .unwrap();
    exp.optim.epochs = 3;
    exp.generate = Some(GenerateConfig {
        config: Some(gen_toml),
        pool: Pool::Rolling,
        rooms: Some(2),
        rooms_per_epoch: 1,
        test_rooms: 0,
        ..Default::default()
    });
    let mut s = sneak_train::stream::start(&exp, 0, false).unwrap();
    assert_eq!(s.train_rooms.len(), 4, "W + (epochs - 1)·k = 2 + 2·1 rooms");
    let rooms_of = |set: &ClipSet| {
        let mut r: Vec<String> = set.clips.iter().map(|c| c.meta.room.clone()).collect();
        r.sort();
        r.dedup();
        r
    };
    let mut stft = Stft::new();
    let mut prev: Option<std::sync::Arc<ClipSet>> = None;
    for e in 0..3 {
        let (set, _) = s.stream.next_side().unwrap();
        assert_eq!(
            rooms_of(&set),
            [format!("synth-{e:02}"), format!("synth-{:02}", e + 1)],
            "epoch {e}"
        );
        // The room both windows share is kept, not rendered again: the same feature maps.
        if let Some(p) = &prev {
            let shared = format!("synth-{e:02}");
            let j = p.clips.iter().position(|c| c.meta.room == shared).unwrap();
            let old = p.item(j, None, &mut stft).unwrap().spec;
            let now = set.item(0, None, &mut stft).unwrap().spec;
            assert!(
                std::sync::Arc::ptr_eq(&old, &now),
                "epoch {e}: {shared} kept"
            );
        }
        prev = Some(set);
    }
    assert_eq!(s.stream.stats.rooms, 4);
}

/// Small rooms crowded with furniture: some leave the walker no free space to start from.
fn crowded_rooms() -> GenConfig {
    let mut c = GenConfig::default();
    c.seed = 3; // rooms 0-2 can be walked in, room 3 cannot (found by the test's own search)
    c.minutes = 0.2;
    c.empty_fraction = 0.1;
    c.emptycond_s = 23.0;
    c.rooms = 8;
    c.scene.length_m = [1.5, 5.0];
    c.scene.width_m = [1.5, 5.0];
    c.scene.furniture_count = [4, 10];
    c
}

#[test]
fn a_failing_room_ends_a_streamed_run_with_an_error_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let cfg = crowded_rooms();
    let g = Generator::new(cfg.clone()).unwrap();
    let bad = (0..g.rooms())
        .find(|&k| g.render_room(k, 1.7).is_err())
        .expect("one of the crowded rooms cannot be walked in");
    assert!(
        bad >= 1,
        "the run should train on a room before it meets the bad one"
    );
    let gen_toml = tmp.path().join("rooms.toml");
    std::fs::write(&gen_toml, toml::to_string(&cfg).unwrap()).unwrap();

    let mut exp = ExperimentConfig::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../train/configs/transfer.toml"),
    )
    .unwrap();
    exp.model.compact_width = 16;
    exp.optim.epochs = bad + 2; // the window reaches the bad room at epoch `bad`
    exp.optim.batch_size = 16;
    exp.optim.max_steps_per_epoch = Some(1);
    exp.generate = Some(GenerateConfig {
        config: Some(gen_toml),
        pool: Pool::Rolling,
        rooms: Some(1),
        rooms_per_epoch: 1,
        test_rooms: 0,
        ..Default::default()
    });
    exp.out = tmp.path().join("run");
    let quiet = TrainOptions {
        quiet: true,
        ..Default::default()
    };
    let _serial = crate::one_training_at_a_time();
    let err = match training::train(&exp, &quiet) {
        Ok(_) => panic!("room {bad} cannot be rendered, yet the streamed run finished"),
        Err(e) => e.to_string(),
    };
    let name = cfg.room_name(bad);
    assert!(err.contains(&name), "the error names {name}: {err}");
    assert!(
        !exp.out.join("summary.json").exists(),
        "a failed run writes no summary"
    );
}
