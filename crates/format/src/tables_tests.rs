//! The table schemas written and read back: `data.csv`, `meta/clips.csv`, `empty_aug.csv`.

use super::*;
use crate::clips_csv::{CLIPS_CSV_HEADER, ClipsRow, read_clips_csv};
use crate::empty_aug::{EMPTY_AUG_CSV_HEADER, EmptyAugRow, read_empty_aug_csv};

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn data_rows_round_trip_in_both_precisions() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = DATA_CSV_HEADER.to_string();
    let person = ClipLabel {
        person: 1,
        centerpoint_x: 719.123456789012,
        depth: 1.25,
        emptycond: "20240101_room-a_static_emptycond".into(),
        classes: 3,
    };
    let empty = ClipLabel {
        person: 0,
        centerpoint_x: -1.0,
        depth: -1.0,
        classes: 0,
        ..person.clone()
    };
    write_data_row(
        &mut text,
        "20240101_room-a_p01_normal_static_0_0003",
        &person,
    );
    write_data_row(&mut text, "20240101_room-a_empty_static_0_0003", &empty);
    assert!(
        text.ends_with("_0_0003,0,-1,-1,20240101_room-a_static_emptycond,0\n"),
        "{text}"
    );
    let p = write(dir.path(), "data.csv", &text);
    let rows = read_data_csv::<f64>(&p).unwrap();
    assert_eq!(rows.len(), 2);
    assert!(rows[0].person && !rows[1].person);
    assert_eq!(rows[0].centerpoint_x, person.centerpoint_x);
    assert_eq!((rows[0].depth, rows[0].classes), (1.25, 3.0));
    assert_eq!(rows[0].name.to_string(), rows[0].path);
    assert_eq!(rows[1].name.bucket(), "empty_static");
    let r32 = read_data_csv::<f32>(&p).unwrap();
    assert_eq!(
        r32[0].centerpoint_x,
        "719.123456789012".parse::<f32>().unwrap()
    );
    // A label handed over in memory reads as the written row does, in either precision.
    let paths = [rows[0].path.clone(), rows[1].path.clone()];
    for (i, l) in [&person, &empty].into_iter().enumerate() {
        assert_eq!(l.record::<f32>(&paths[i]).unwrap(), r32[i]);
        assert_eq!(l.record::<f64>(&paths[i]).unwrap(), rows[i]);
    }
    assert!(person.record::<f32>("not a clip name").is_err());
}

#[test]
fn bad_values_name_file_row_column_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let head = DATA_CSV_HEADER;
    let ok = "20240101_r-a_p_normal_static_1_0,1,720,1.0,k,3\n";
    for (row, col, val) in [
        (
            "20240101_r-a_p_normal_static_1_1,1,abc,1.0,k,3\n",
            "centerpoint_x",
            "abc",
        ),
        (
            "20240101_r-a_p_normal_static_1_1,1,720,inf,k,3\n",
            "depth",
            "inf",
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
            "20240101_r-a_p_normal_static_1_1,2,720,1.0,k,3\n",
            "person",
            "2",
        ),
        ("x_y,1,720,1.0,k,3\n", "path", "x_y"),
    ] {
        let p = write(dir.path(), "data.csv", &format!("{head}{ok}{row}"));
        let e = read_data_csv::<f32>(&p).unwrap_err().to_string();
        assert!(
            e.contains("data.csv") && e.contains("row 2") && e.contains(col) && e.contains(val),
            "{e}"
        );
    }
    let p = write(dir.path(), "data.csv", "path,person,depth\n");
    let e = read_data_csv::<f64>(&p).unwrap_err().to_string();
    assert!(e.contains("centerpoint_x") && e.contains("missing"), "{e}");
    // An empty row's unused position columns fall back to −1; `classes` is optional.
    let p = write(
        dir.path(),
        "data.csv",
        " path , person,centerpoint_x,depth,emptycond\n20240101_r-a_empty_static_1_2,0,nan,,k\n",
    );
    let r = &read_data_csv::<f32>(&p).unwrap()[0];
    assert_eq!((r.centerpoint_x, r.depth, r.classes), (-1.0, -1.0, 0.0));
}

#[test]
fn clips_and_empty_aug_rows_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let row = ClipsRow {
        path: "20240101_room-a_p01_loud_dynamic_1_0000".into(),
        recording: 7,
        start_s: 0.25,
        theta_rad: Some(1.5),
        r_m: Some(2.0),
        person_x_m: Some(-0.1),
        person_y_m: Some(3.0),
        robot_x_m: 1.0,
        robot_y_m: 2.0,
        robot_yaw_rad: 0.1,
        footsteps: 2,
        pnr_db: Some(6.5),
        ego_db: None,
        scene_id: "room-a@17".into(),
        participant: Some("p01".into()),
    };
    let empty = ClipsRow {
        theta_rad: None,
        r_m: None,
        person_x_m: None,
        person_y_m: None,
        pnr_db: None,
        participant: None,
        ..row.clone()
    };
    let mut text = CLIPS_CSV_HEADER.to_string();
    row.write_line(&mut text);
    empty.write_line(&mut text);
    assert!(
        text.contains(",0.25,1.5,2,-0.1,3,1,2,0.1,2,6.5,,room-a@17,p01\n"),
        "{text}"
    );
    let p = write(dir.path(), "clips.csv", &text);
    assert_eq!(read_clips_csv(&p).unwrap(), vec![row, empty]);

    let aug = EmptyAugRow {
        path: "k_emptycond.wav".into(),
        length: 24.5,
    };
    let mut text = EMPTY_AUG_CSV_HEADER.to_string();
    aug.write_line(&mut text);
    assert_eq!(text, "path,length\nk_emptycond.wav,24.5\n");
    let p = write(dir.path(), "empty_aug.csv", &text);
    assert_eq!(read_empty_aug_csv(&p).unwrap(), vec![aug]);
    let p = write(dir.path(), "empty_aug.csv", "path,length\na.wav,long\n");
    let e = read_empty_aug_csv(&p).unwrap_err().to_string();
    assert!(
        e.contains("row 1") && e.contains("length") && e.contains("long"),
        "{e}"
    );
}
