//! Assembling a finished dataset from recording markers: the tables and the manifest.

use crate::config::GenConfig;
use crate::dataset::record::Marker;
use crate::dataset::writer::{read_marker, sha256_hex};
use crate::error::{GenError, Result};
use crate::io::write_atomic;
use crate::plan::{Recording, RecordingKind};
use serde::Serialize;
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
    let mut data = String::from("path,person,centerpoint_x,depth,emptycond,classes\n");
    let mut clips_csv = String::from(
        "path,recording,start_s,theta_rad,r_m,person_x_m,person_y_m,robot_x_m,robot_y_m,robot_yaw_rad,footsteps,pnr_db,ego_db,scene_id,participant\n",
    );
    let mut aug = String::from("path,length\n");
    let mut buckets: BTreeMap<String, usize> = BTreeMap::new();
    let (mut n_clips, mut n_cond, mut audio_s) = (0usize, 0usize, 0.0f64);
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for m in &markers {
        audio_s += m.recording.length_s;
        for (p, h) in &m.files {
            files.insert(p.clone(), h.clone());
        }
        if let RecordingKind::EmptyCond { .. } = m.recording.kind {
            n_cond += 1;
            let _ = writeln!(
                aug,
                "{}.wav,{}",
                m.info.emptycond,
                m.emptycond_length_s.unwrap_or(0.0)
            );
            continue;
        }
        let bucket = match m.recording.kind {
            RecordingKind::Person { style, robot } => format!("{style}_{robot}"),
            RecordingKind::Empty { robot } => format!("empty_{robot}"),
            RecordingKind::EmptyCond { .. } => unreachable!("handled above"),
        };
        *buckets.entry(bucket).or_default() += m.clips.len();
        for c in &m.clips {
            n_clips += 1;
            let l = &c.label;
            let _ = writeln!(
                data,
                "{},{},{},{},{},{}",
                c.path, l.person, l.centerpoint_x, l.depth, l.emptycond, l.classes
            );
            let [rx, ry, ryaw] = c.robot_pose;
            let _ = writeln!(
                clips_csv,
                "{},{},{},{},{},{},{},{rx},{ry},{ryaw},{},{},{},{},{}",
                c.path,
                m.recording.index,
                c.start_s,
                opt(c.theta_rad),
                opt(c.r_m),
                opt(c.person_xy_m.map(|p| p[0])),
                opt(c.person_xy_m.map(|p| p[1])),
                c.footsteps,
                opt(m.info.pnr_db),
                opt(m.info.ego_db),
                m.info.scene_id,
                m.info.participant.clone().unwrap_or_default(),
            );
        }
    }
    for (rel, text) in [
        ("data.csv", &data),
        ("empty/empty_aug.csv", &aug),
        ("meta/clips.csv", &clips_csv),
    ] {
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
