//! The reader on the generated fixture: split, subsampling, still-dropping, profiles, augmentation.

use sneak_train::config::DataConfig;
use sneak_train::data::{self, ClipSet, Movement};
use sneak_train::features::Stft;
use sneak_train::featurizer::Featurizer;
use sneak_train::fixture::{FixtureConfig, write_fixture};

fn fixture() -> (tempfile::TempDir, DataConfig) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = FixtureConfig {
        per_bucket: 4,
        still_per_robot: 2,
        empty_per_robot: 3,
        ..Default::default()
    };
    write_fixture(dir.path(), &cfg).unwrap();
    let d = DataConfig {
        data_dir: dir.path().to_path_buf(),
        test_rooms: vec!["room-b".into()],
        ..Default::default()
    };
    (dir, d)
}

#[test]
fn split_subsample_and_still_semantics() {
    let (_dir, cfg) = fixture();
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold).unwrap();
    // 3 rooms × 2 robot states × (3 moves × 4 + 2 still + 3 empty).
    assert_eq!(rows.len(), 3 * 2 * (12 + 2 + 3));
    assert_eq!(data::rooms(&rows), vec!["room-a", "room-b", "room-c"]);
    let (train, test) = data::split(rows.clone(), &cfg).unwrap();
    assert!(test.clips.iter().all(|c| c.meta.room == "room-b"));
    assert!(train.clips.iter().all(|c| c.meta.room != "room-b"));
    // Test side: 28 person rows (incl. 4 still) → every 2nd = 14; 6 empties kept; pos_weight
    // = 6 / 14 computed before the stills are dropped.
    assert!(
        (test.pos_weight - 6.0 / 14.0).abs() < 1e-6,
        "{}",
        test.pos_weight
    );
    assert!(
        test.clips
            .iter()
            .all(|c| c.meta.movement() != Movement::Still)
    );
    let persons: Vec<_> = test.clips.iter().filter(|c| c.person).collect();
    let expected: Vec<String> = rows
        .iter()
        .filter(|c| c.meta.room == "room-b" && c.person)
        .step_by(2)
        .filter(|c| c.meta.movement() != Movement::Still)
        .map(|c| c.path.clone())
        .collect();
    assert_eq!(
        persons.iter().map(|c| c.path.clone()).collect::<Vec<_>>(),
        expected
    );
    // Persons first, then empties.
    let first_empty = test.clips.iter().position(|c| !c.person).unwrap();
    assert!(test.clips[first_empty..].iter().all(|c| !c.person));
    assert_eq!(test.clips.len() - first_empty, 6);
    // Keeping stills.
    let keep = DataConfig {
        drop_still: false,
        ..cfg.clone()
    };
    let (_, t2) = data::split(rows.clone(), &keep).unwrap();
    assert!(
        t2.clips
            .iter()
            .any(|c| c.meta.movement() == Movement::Still)
    );
    // Unknown room is an error naming it.
    let bad = DataConfig {
        test_rooms: vec!["nowhere".into()],
        ..cfg
    };
    let e = data::split(rows, &bad).unwrap_err().to_string();
    assert!(e.contains("nowhere"), "{e}");
}

/// Calibration rooms are in neither side of the split and form their own; a room that is
/// both a test and a calibration room, or none of the dataset's, is refused by name.
#[test]
fn calibration_rooms_leave_both_sides() {
    let (_dir, cfg) = fixture();
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold).unwrap();
    let cal = DataConfig {
        calibration_rooms: vec!["room-c".into()],
        ..cfg.clone()
    };
    let (train, test) = data::split(rows.clone(), &cal).unwrap();
    assert!(train.clips.iter().all(|c| c.meta.room == "room-a"));
    assert!(test.clips.iter().all(|c| c.meta.room == "room-b"));
    let side = data::calibration_side(&rows, &cal);
    assert!(!side.clips.is_empty());
    assert!(side.clips.iter().all(|c| c.meta.room == "room-c"));
    for (room, said) in [("room-b", "test room too"), ("nowhere", "not a room")] {
        let bad = DataConfig {
            calibration_rooms: vec![room.into()],
            ..cfg.clone()
        };
        let e = data::split(rows.clone(), &bad).unwrap_err().to_string();
        assert!(
            e.contains("calibration_room") && e.contains(room) && e.contains(said),
            "{e}"
        );
    }
}

#[test]
fn labels_profiles_and_augmentation() {
    let (_dir, mut cfg) = fixture();
    cfg.subsample = 1;
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold).unwrap();
    for c in rows.iter().filter(|c| c.person) {
        assert!((c.theta - 2.0 * std::f32::consts::PI * c.centerpoint_x / 1440.0).abs() < 1e-4);
        assert_eq!(c.far, if c.depth >= 1.7 { 1.0 } else { 0.0 });
    }
    assert!(rows.iter().filter(|c| !c.person).all(|c| c.far == -1.0));
    let (train, test) = data::split(rows, &cfg).unwrap();
    let mics = data::dataset_mics(&cfg.data_dir, &train.clips).unwrap();
    assert_eq!(mics, 4);
    let feat = Featurizer::new(&Default::default(), mics, None).unwrap();
    let set = ClipSet::new(&cfg, train.clips, &feat, Vec::new(), true).unwrap();
    // Rooms a and c use an emptycond recording; the test room b its own empty clips by prefix.
    assert!(set.profiles.contains_key("room-a_emptycond"));
    assert!(set.profiles.contains_key("room-c_emptycond"));
    let tset = ClipSet::new(&cfg, test.clips, &feat, Vec::new(), false).unwrap();
    assert_eq!(
        tset.profiles.keys().collect::<Vec<_>>(),
        vec!["20240101_room-b_empty"]
    );
    assert!(tset.aug.is_none());
    assert!(set.aug.is_some());
    let before = set.profiles["room-a_emptycond"].clone();
    let mut stft = Stft::new();
    let plain = set.item(0, None, &mut stft).unwrap();
    assert_eq!(plain.spec.len(), 4 * 2 * 257 * 345);
    // Same seed → same augmented item; some seed augments (p = 0.5).
    let mut augmented = 0;
    for s in 0..8u64 {
        let a = set.item(0, Some(s), &mut stft).unwrap();
        let b = set.item(0, Some(s), &mut stft).unwrap();
        assert_eq!(a.spec, b.spec);
        if a.spec != plain.spec {
            augmented += 1;
            assert_ne!(*a.profile, *before);
        }
    }
    assert!(augmented > 0 && augmented < 8, "{augmented}");
    // The cached room profile does not drift.
    assert_eq!(*set.profiles["room-a_emptycond"], *before);
}

#[test]
fn bad_csv_values_name_row_and_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("data.csv"),
        "path,person,centerpoint_x,depth,emptycond,classes\n20240101_r-a_p_normal_static_1_0,1,abc,1.0,k,3\n",
    )
    .unwrap();
    let e = data::read_csv(dir.path(), 1.7).unwrap_err().to_string();
    assert!(
        e.contains("row 1") && e.contains("centerpoint_x") && e.contains("abc"),
        "{e}"
    );
    std::fs::write(
        dir.path().join("data.csv"),
        "path,person,centerpoint_x,depth,emptycond\nx_y,1,1,1,k\n",
    )
    .unwrap();
    let e = data::read_csv(dir.path(), 1.7).unwrap_err().to_string();
    assert!(e.contains("path") && e.contains("x_y"), "{e}");
}

/// Found by sneak-fuzz (dataset target): `nan`, `inf` and `1e39` (beyond f32) in a label
/// column were accepted and reached training as NaN θ, depth or class.
#[test]
fn non_finite_labels_are_refused_naming_row_column_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let head = "path,person,centerpoint_x,depth,emptycond,classes\n";
    let ok = "20240101_r-a_p_normal_static_1_0,1,720,1.0,k,3\n";
    for (row, col, val) in [
        (
            "20240101_r-a_p_normal_static_1_1,1,nan,1.0,k,3\n",
            "centerpoint_x",
            "nan",
        ),
        (
            "20240101_r-a_p_normal_static_1_1,1,720,inf,k,3\n",
            "depth",
            "inf",
        ),
        (
            "20240101_r-a_p_normal_static_1_1,1,720,-inf,k,3\n",
            "depth",
            "-inf",
        ),
        (
            "20240101_r-a_p_normal_static_1_1,1,1e39,1.0,k,3\n",
            "centerpoint_x",
            "1e39",
        ),
        (
            "20240101_r-a_p_normal_static_1_1,1,720,1.0,k,NaN\n",
            "classes",
            "NaN",
        ),
        (
            "20240101_r-a_empty_static_1_2,0,-1,-1,k,inf\n",
            "classes",
            "inf",
        ),
    ] {
        std::fs::write(dir.path().join("data.csv"), format!("{head}{ok}{row}")).unwrap();
        let e = data::read_csv(dir.path(), 1.7).unwrap_err().to_string();
        assert!(
            e.contains("row 2") && e.contains(col) && e.contains(val) && e.contains("finite"),
            "{e}"
        );
    }
    // A finite x so large that 2πx overflows f32 still gives a finite angle in [0, 2π).
    std::fs::write(
        dir.path().join("data.csv"),
        format!("{head}{ok}20240101_r-a_p_still_dynamic_0_82,1,3.4e38,4.682,k,1\n"),
    )
    .unwrap();
    let clips = data::read_csv(dir.path(), 1.7).unwrap();
    let t = clips[1].theta;
    assert!(
        t.is_finite() && (0.0..std::f32::consts::TAU).contains(&t),
        "{t}"
    );
    // An empty row's unused position columns keep their defaults.
    std::fs::write(
        dir.path().join("data.csv"),
        format!("{head}{ok}20240101_r-a_empty_static_1_2,0,nan,,k,0\n"),
    )
    .unwrap();
    let clips = data::read_csv(dir.path(), 1.7).unwrap();
    assert_eq!(clips[1].depth, -1.0);
    assert_eq!(clips[1].theta, 0.0);
}

/// The original treats the take and clip-index fields as text: a recorded dataset whose takes
/// are `t0`, `t1`, … (and unpadded or lettered indices) reads, splits and prepares as before.
#[test]
fn non_numeric_take_and_index_fields_are_read_as_text() {
    let (dir, cfg) = fixture();
    let csv_path = dir.path().join("data.csv");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let mut renamed = String::new();
    for (i, line) in text.lines().enumerate() {
        if i == 0 {
            renamed.push_str(line);
            renamed.push('\n');
            continue;
        }
        let (path, rest) = line.split_once(',').unwrap();
        let mut f: Vec<String> = path.split('_').map(str::to_string).collect();
        let n = f.len();
        f[n - 2] = format!("t{}", f[n - 2]);
        f[n - 1] = format!("{}b", f[n - 1]);
        let new = f.join("_");
        std::fs::rename(dir.path().join(path), dir.path().join(&new)).unwrap();
        renamed.push_str(&format!("{new},{rest}\n"));
    }
    std::fs::write(&csv_path, renamed).unwrap();
    let rows = data::read_csv(&cfg.data_dir, cfg.depth_threshold).unwrap();
    assert_eq!(rows.len(), 3 * 2 * (12 + 2 + 3));
    assert!(rows.iter().all(|c| c.meta.take.as_str().starts_with('t')));
    assert!(rows.iter().all(|c| c.meta.take.value().is_none()));
    let (train, test) = data::split(rows, &cfg).unwrap();
    assert!(!test.clips.is_empty() && test.clips.iter().all(|c| c.meta.room == "room-b"));
    let layout = sneak_train::layout::Layout::find(&cfg.data_dir, None)
        .unwrap()
        .map(|(l, _)| l);
    let feat = Featurizer::new(&Default::default(), 4, layout.as_ref()).unwrap();
    let set = ClipSet::new(&cfg, train.clips, &feat, Vec::new(), false).unwrap();
    let item = set.item(0, None, &mut Stft::new()).unwrap();
    assert_eq!(item.spec.len(), set.shape.len());
}
