//! The leave-rooms-out split ([`split`]) and the original's subsampling of each side.

use super::{Clip, Movement, rooms};
use crate::config::DataConfig;
use crate::error::{Error, Result};
use std::collections::HashSet;
use std::path::Path;

/// One side of a split after subsampling and filtering.
#[derive(Clone, Debug, Default)]
pub struct SplitSide {
    /// The clips: persons then empties.
    pub clips: Vec<Clip>,
    /// n_empty / n_person before `still` clips are dropped (the original's `cls_posw`).
    pub pos_weight: f32,
}

/// Subsamples and filters one side, in the original's order.
pub fn prepare_side(rows: Vec<Clip>, cfg: &DataConfig) -> SplitSide {
    let (persons, empties): (Vec<Clip>, Vec<Clip>) = rows
        .into_iter()
        .partition(|c| c.meta.movement() != Movement::Empty);
    let persons: Vec<Clip> = persons.into_iter().step_by(cfg.subsample.max(1)).collect();
    let empties: Vec<Clip> = empties
        .into_iter()
        .step_by(cfg.subsample_empty.max(1))
        .collect();
    let pos_weight = if persons.is_empty() {
        1.0
    } else {
        empties.len() as f32 / persons.len() as f32
    };
    let mut clips = persons;
    clips.extend(empties);
    if cfg.drop_still {
        clips.retain(|c| c.meta.movement() != Movement::Still);
    }
    SplitSide { clips, pos_weight }
}

/// Fails unless every room of `names` (the config's `field`) is a room of `all`.
fn check_rooms(names: &[String], all: &[String], field: &str) -> Result<()> {
    for r in names {
        if !all.contains(r) {
            return Err(Error::invalid(
                field,
                r,
                &format!("not a room of the dataset (rooms: {})", all.join(", ")),
            ));
        }
    }
    Ok(())
}

/// Leave-rooms-out split: (train, test); the calibration rooms are in neither. Errors when a
/// test or calibration room is absent, or a room is both.
pub fn split(rows: Vec<Clip>, cfg: &DataConfig) -> Result<(SplitSide, SplitSide)> {
    let all = rooms(&rows);
    check_rooms(&cfg.test_rooms, &all, "test_room")?;
    check_rooms(&cfg.calibration_rooms, &all, "calibration_room")?;
    if let Some(r) = cfg
        .calibration_rooms
        .iter()
        .find(|r| cfg.test_rooms.contains(r))
    {
        return Err(Error::invalid(
            "calibration_room",
            r,
            "is a test room too: calibration rooms set a threshold, test rooms score it",
        ));
    }
    let (test, train): (Vec<Clip>, Vec<Clip>) = rows
        .into_iter()
        .filter(|c| !cfg.calibration_rooms.contains(&c.meta.room))
        .partition(|c| cfg.test_rooms.contains(&c.meta.room));
    Ok((prepare_side(train, cfg), prepare_side(test, cfg)))
}

/// The calibration rooms' side (subsampled and filtered as the test side).
pub fn calibration_side(rows: &[Clip], cfg: &DataConfig) -> SplitSide {
    let rows = rows
        .iter()
        .filter(|c| cfg.calibration_rooms.contains(&c.meta.room))
        .cloned()
        .collect();
    prepare_side(rows, cfg)
}

/// Drops `side`'s person clips that `DIR/meta/clips.csv` counts no footstep in
/// (`data.drop_silent`); returns how many. Refused, by name, for a dataset without that table
/// (the recorded one has none: its labels say nothing of steps).
pub fn drop_silent(side: &mut SplitSide, data_dir: &Path) -> Result<usize> {
    let table = data_dir.join("meta").join("clips.csv");
    if !table.is_file() {
        return Err(Error::invalid(
            "data.drop_silent",
            "true",
            &format!(
                "needs {} (sneak-gen's footsteps per clip); this dataset has none",
                table.display()
            ),
        ));
    }
    let silent: HashSet<String> = sneak_format::read_clips_csv(&table)?
        .into_iter()
        .filter(|r| r.footsteps == 0)
        .map(|r| r.path)
        .collect();
    let before = side.clips.len();
    side.clips
        .retain(|c| !(c.person && silent.contains(&c.path)));
    Ok(before - side.clips.len())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sneak_format::ClipName;

    fn clip(name: &str, person: bool) -> Clip {
        Clip {
            path: name.into(),
            meta: name.parse::<ClipName>().unwrap(),
            person,
            theta: 0.0,
            centerpoint_x: 0.0,
            depth: 2.0,
            far: if person { 1.0 } else { -1.0 },
            emptycond: "20240101_synth-00_static_emptycond".into(),
            class: 0.0,
        }
    }

    /// Person clips without a step go, those with one and the empty clips (no step either)
    /// stay; a dataset without `meta/clips.csv` is refused naming the key and the file.
    #[test]
    fn drop_silent_drops_the_person_clips_without_a_step() {
        let names = [
            ("20240101_synth-00_p0000_sneaky_static_0_0000", true, 0),
            ("20240101_synth-00_p0000_sneaky_static_0_0001", true, 1),
            ("20240101_synth-00_empty_static_0_0000", false, 0),
        ];
        let dir = tempfile::tempdir().unwrap();
        let mut side = SplitSide {
            clips: names.iter().map(|&(n, p, _)| clip(n, p)).collect(),
            pos_weight: 1.0,
        };
        let e = drop_silent(&mut side.clone(), dir.path())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("data.drop_silent") && e.contains("clips.csv"),
            "{e}"
        );
        let mut table = sneak_format::CLIPS_CSV_HEADER.to_string();
        for (i, &(n, _, steps)) in names.iter().enumerate() {
            sneak_format::ClipsRow {
                path: n.into(),
                recording: i,
                start_s: 0.0,
                theta_rad: None,
                r_m: None,
                person_x_m: None,
                person_y_m: None,
                robot_x_m: 0.0,
                robot_y_m: 0.0,
                robot_yaw_rad: 0.0,
                footsteps: steps,
                pnr_db: None,
                ego_db: None,
                scene_id: "synth-00:0".into(),
                participant: None,
            }
            .write_line(&mut table);
        }
        std::fs::create_dir_all(dir.path().join("meta")).unwrap();
        std::fs::write(dir.path().join("meta").join("clips.csv"), table).unwrap();
        assert_eq!(drop_silent(&mut side, dir.path()).unwrap(), 1);
        let kept: Vec<&str> = side.clips.iter().map(|c| c.path.as_str()).collect();
        assert_eq!(kept, [names[1].0, names[2].0]);
    }
}
