//! The leave-rooms-out split ([`split`]) and the original's subsampling of each side.

use super::{Clip, Movement, rooms};
use crate::config::DataConfig;
use crate::error::{Error, Result};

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
pub fn calibration_side(rows: Vec<Clip>, cfg: &DataConfig) -> SplitSide {
    let rows = rows
        .into_iter()
        .filter(|c| cfg.calibration_rooms.contains(&c.meta.room))
        .collect();
    prepare_side(rows, cfg)
}
