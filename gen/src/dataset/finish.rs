//! Assembling a finished dataset from recording markers: the tables and the manifest.

use crate::config::GenConfig;
use crate::dataset::record::Marker;
use crate::dataset::writer::{clip_frames, read_marker, sha256_hex};
use crate::error::{GenError, Result};
use crate::plan::{Recording, RecordingKind};
use serde::Serialize;
use sneak_format::{
    CLIP_INDEX, CLIP_INDEX_HEADER, CLIPS_CSV_HEADER, ClipIndexRow, ClipsRow, DATA_CSV_HEADER,
    EMPTY_AUG_CSV_HEADER, EmptyAugRow, Storage, recording_wav, write_atomic, write_data_row,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// Counts and hashes of a finished dataset, as `manifest.json` records them.
#[derive(Clone, Debug, Serialize)]
pub struct Manifest {
    /// Always `sneak-gen`.
    pub generator: &'static str,
    /// Crate version that wrote it.
    pub version: &'static str,
    /// Master seed.
    pub seed: u64,
    /// The full effective config.
    pub config: GenConfig,
    /// Recordings in the plan.
    pub recordings: usize,
    /// Clip folders.
    pub clips: usize,
    /// Clips per evaluation bucket (`sneaky_static`, …, `empty_dynamic`).
    pub buckets: BTreeMap<String, usize>,
    /// Number of `emptycond` recordings.
    pub emptycond: usize,
    /// Seconds of multichannel audio rendered (recordings, not overlapping clips).
    pub audio_s: f64,
    /// SHA-256 over the sorted `path  hash` lines of every file: one number for the dataset.
    pub dataset_sha256: String,
    /// Every file (relative path → SHA-256), sorted by path.
    pub files: BTreeMap<String, String>,
}

/// Reads the markers of every recording in `plan`; errors list what is missing.
pub fn collect_markers(out: &Path, plan: &[Recording]) -> Result<Vec<Marker>> {
    let mut markers = Vec::with_capacity(plan.len());
    let mut missing = Vec::new();
    for rec in plan {
        match read_marker(out, rec) {
            Some(m) => markers.push(m),
            None => missing.push(rec.index),
        }
    }
    if !missing.is_empty() {
        return Err(GenError::Output {
            path: out.to_path_buf(),
            reason: format!(
                "{} of {} recordings are not finished (first: {:?}); run the same command with --resume, or merge all shards",
                missing.len(),
                plan.len(),
                &missing[..missing.len().min(5)]
            ),
        });
    }
    Ok(markers)
}

/// Writes `data.csv`, `empty/empty_aug.csv`, `meta/clips.csv` and `manifest.json` (last).
pub fn finish(out: &Path, cfg: &GenConfig, plan: &[Recording]) -> Result<Manifest> {
    let markers = collect_markers(out, plan)?;
    let mut files: BTreeMap<String, String> = BTreeMap::new();
    let mut data = String::from(DATA_CSV_HEADER);
    let mut clips_csv = String::from(CLIPS_CSV_HEADER);
    let mut aug = String::from(EMPTY_AUG_CSV_HEADER);
    let mut index = String::from(CLIP_INDEX_HEADER);
    let (_, hop) = clip_frames(crate::config::FS_HZ);
    let mut buckets: BTreeMap<String, usize> = BTreeMap::new();
    let (mut n_clips, mut n_cond, mut audio_s) = (0usize, 0usize, 0.0f64);
    for m in &markers {
        audio_s += m.recording.length_s;
        for (p, h) in &m.files {
            files.insert(p.clone(), h.clone());
        }
        if let RecordingKind::EmptyCond { .. } = m.recording.kind {
            n_cond += 1;
            EmptyAugRow {
                path: format!("{}.wav", m.info.emptycond),
                length: m.emptycond_length_s.unwrap_or(0.0),
            }
            .write_line(&mut aug);
            continue;
        }
        let bucket = match m.recording.kind {
            RecordingKind::Person { style, robot } => format!("{style}_{robot}"),
            RecordingKind::Empty { robot } => format!("empty_{robot}"),
            RecordingKind::EmptyCond { .. } => unreachable!("handled above"),
        };
        *buckets.entry(bucket).or_default() += m.clips.len();
        for (k, c) in m.clips.iter().enumerate() {
            n_clips += 1;
            write_data_row(&mut data, &c.path, &c.label);
            ClipIndexRow {
                path: c.path.clone(),
                wav: recording_wav(m.recording.index),
                start_frame: k * hop,
            }
            .write_line(&mut index);
            let [robot_x_m, robot_y_m, robot_yaw_rad] = c.robot_pose;
            ClipsRow {
                path: c.path.clone(),
                recording: m.recording.index,
                start_s: c.start_s,
                theta_rad: c.theta_rad,
                r_m: c.r_m,
                person_x_m: c.person_xy_m.map(|p| p[0]),
                person_y_m: c.person_xy_m.map(|p| p[1]),
                robot_x_m,
                robot_y_m,
                robot_yaw_rad,
                footsteps: c.footsteps,
                pnr_db: m.info.pnr_db,
                ego_db: m.info.ego_db,
                scene_id: m.info.scene_id.clone(),
                participant: m.info.participant.clone(),
            }
            .write_line(&mut clips_csv);
        }
    }
    let mut tables = vec![
        ("data.csv", &data),
        ("empty/empty_aug.csv", &aug),
        ("meta/clips.csv", &clips_csv),
    ];
    if cfg.storage == Storage::Compact {
        tables.push((CLIP_INDEX, &index));
    }
    for (rel, text) in tables {
        write_atomic(&out.join(rel), text.as_bytes())?;
        files.insert(rel.to_string(), sha256_hex(text.as_bytes()));
    }
    for extra in ["meta/config.toml", "meta/layout.json"] {
        if let Ok(bytes) = std::fs::read(out.join(extra)) {
            files.insert(extra.to_string(), sha256_hex(&bytes));
        }
    }
    let mut all = String::new();
    for (p, h) in &files {
        let _ = writeln!(all, "{p}  {h}");
    }
    let manifest = Manifest {
        generator: "sneak-gen",
        version: env!("CARGO_PKG_VERSION"),
        seed: cfg.seed,
        config: cfg.clone(),
        recordings: markers.len(),
        clips: n_clips,
        buckets,
        emptycond: n_cond,
        audio_s,
        dataset_sha256: sha256_hex(all.as_bytes()),
        files,
    };
    let json =
        serde_json::to_vec_pretty(&manifest).map_err(|e| GenError::Invalid(e.to_string()))?;
    write_atomic(&out.join("manifest.json"), &json)?;
    Ok(manifest)
}
