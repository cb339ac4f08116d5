//! Writes rendered recordings into the layout, and assembles the tables once all are done.
//!
//! Order of operations makes every state of `OUT` safe to stop in:
//! 1. a recording's clip WAVs (each written atomically), its DCASE table and metadata;
//! 2. its marker `meta/recordings/NNNNN.json` — from now on it is complete;
//! 3. when every recording of the plan has a marker: `data.csv`, `empty/empty_aug.csv`,
//!    `meta/clips.csv`, and last `manifest.json`. A folder without `manifest.json` is not a
//!    finished dataset; `--resume` finishes it.

use crate::dataset::record::{Marker, Rendered};
use crate::error::{GenError, Result};
use crate::plan::{CLIP_HOP_S, CLIP_S, Recording, RecordingKind};
use sha2::{Digest, Sha256};
use sneak_format::sample::wav_bytes;
use sneak_format::wav::{interleave_f32_le, wav_header_f32};
use sneak_format::{SampleFormat, Storage, recording_wav};
use sneak_format::{write_atomic, write_atomic_parts_seen};
use std::fmt::Write as _;
use std::path::Path;

/// Lowercase hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

fn hex(digest: &[u8]) -> String {
    let mut s = String::with_capacity(64);
    for b in digest.iter() {
        let _ = write!(s, "{b:02x}");
    }
    s
}

/// (clip length, clip hop) in frames at `fs_hz`: clip `k` of a recording is frames
/// `[k·hop, k·hop + len)`.
pub fn clip_frames(fs_hz: u32) -> (usize, usize) {
    (
        (CLIP_S * fs_hz as f64).round() as usize,
        (CLIP_HOP_S * fs_hz as f64).round() as usize,
    )
}

/// Path of a recording's marker under `out`.
pub fn marker_path(out: &Path, rec: &Recording) -> std::path::PathBuf {
    out.join("meta").join("recordings").join(rec.marker_name())
}

/// Reads a recording's marker if it exists and parses.
pub fn read_marker(out: &Path, rec: &Recording) -> Option<Marker> {
    let text = std::fs::read_to_string(marker_path(out, rec)).ok()?;
    let m: Marker = serde_json::from_str(&text).ok()?;
    (m.recording == *rec).then_some(m)
}

/// Refuses a recording shorter than its last clip needs, or with a NaN or infinite sample.
fn check_rendered(r: &Rendered, clip_len: usize, hop: usize) -> Result<()> {
    let frames = r.audio.iter().map(Vec::len).min().unwrap_or(0);
    if let Some(k) = r.clips.len().checked_sub(1)
        && frames < k * hop + clip_len
    {
        return Err(GenError::Invalid(format!(
            "recording {} is {frames} samples long; clip {k} needs {}",
            r.recording.index,
            k * hop + clip_len
        )));
    }
    // Never write a NaN or infinity: the readers refuse them, and a dataset with one is
    // silently poisoned for every consumer. Inputs are validated, so this is a bug guard.
    for (c, ch) in r.audio.iter().enumerate() {
        if let Some(f) = ch.iter().position(|v| !v.is_finite()) {
            return Err(GenError::Invalid(format!(
                "recording {} ({}): the rendered sample at frame {f}, channel {c} is {}; \
                 nothing of it was written (please report this with the config and seed)",
                r.recording.index, r.info.emptycond, ch[f]
            )));
        }
    }
    Ok(())
}

/// The clip folders' float32 WAVs of a recording, each with its (path, SHA-256) pushed to
/// `files`; returns the bytes written.
fn write_clips(
    out: &Path,
    fs_hz: u32,
    r: &Rendered,
    files: &mut Vec<(String, String)>,
) -> Result<u64> {
    let (clip_len, hop) = clip_frames(fs_hz);
    let mut bytes_written = 0u64;
    // Clips overlap 4×: interleave the recording once and write each clip as the
    // shared header plus its slice of the interleaved bytes.
    let n_ch = r.audio.len();
    let data = interleave_f32_le(&r.audio);
    let header = wav_header_f32(n_ch, clip_len, fs_hz)?;
    for (k, clip) in r.clips.iter().enumerate() {
        let start = k * hop;
        let end = start + clip_len;
        let slice = &data[start * n_ch * 4..end * n_ch * 4];
        let rel = format!("{}/audio.wav", clip.path);
        // Hashed piece by piece as it is written (the kernel's copy then reads cached bytes).
        let mut h = Sha256::new();
        write_atomic_parts_seen(&out.join(&rel), &[&header, slice], |b| h.update(b))?;
        bytes_written += (header.len() + slice.len()) as u64;
        files.push((rel, hex(&h.finalize())));
    }
    Ok(bytes_written)
}

/// The recording's DCASE-style table: frame (100 ms), class, track, azimuth/elevation
/// (deg), distance (m); a header alone for recordings without a person.
fn dcase_table(r: &Rendered) -> String {
    let mut dcase = String::from("frame,class,track,azimuth,elevation,distance\n");
    if let RecordingKind::Person { style, .. } = r.recording.kind {
        for (frame, p) in r.track.iter().enumerate() {
            if let Some(xy) = p.person_xy_m {
                let [x, y, yaw] = p.robot_pose;
                let theta = crate::dataset::robot_frame_azimuth(xy, [x, y], yaw);
                // DCASE azimuth is in (-180, 180], counter-clockwise from the front.
                let mut az = theta.to_degrees();
                if az > 180.0 {
                    az -= 360.0;
                }
                let dist = ((xy[0] - x).powi(2) + (xy[1] - y).powi(2)).sqrt();
                let _ = writeln!(
                    dcase,
                    "{frame},{},0,{az:.2},0.00,{dist:.3}",
                    style.class_index()
                );
            }
        }
    }
    dcase
}

/// Writes one rendered recording (its files, then its marker) in `storage`: float32 clip
/// folders, or — compact — the whole recording once in `format`. Returns bytes written.
pub fn write_recording(
    out: &Path,
    fs_hz: u32,
    storage: Storage,
    format: SampleFormat,
    r: &Rendered,
) -> Result<u64> {
    let mut files = Vec::new();
    let mut bytes_written = 0u64;
    let (clip_len, hop) = clip_frames(fs_hz);
    check_rendered(r, clip_len, hop)?;
    let mut emptycond_length_s = None;
    // The clip folders are float32 (the layout's encoding); the compact form stores the
    // recorder's format, which holds the same (quantised) numbers.
    let file_format = match storage {
        Storage::Clips => SampleFormat::Float32,
        Storage::Compact => format,
    };
    match r.recording.kind {
        RecordingKind::EmptyCond { .. } => {
            let rel = format!("empty/{}.wav", r.info.emptycond);
            let bytes = wav_bytes(&r.audio, fs_hz, file_format)?;
            write_atomic(&out.join(&rel), &bytes)?;
            bytes_written += bytes.len() as u64;
            files.push((rel, sha256_hex(&bytes)));
            emptycond_length_s = Some(r.audio[0].len() as f64 / fs_hz as f64);
        }
        _ if storage == Storage::Compact => {
            let rel = recording_wav(r.recording.index);
            let bytes = wav_bytes(&r.audio, fs_hz, file_format)?;
            write_atomic(&out.join(&rel), &bytes)?;
            bytes_written += bytes.len() as u64;
            files.push((rel, sha256_hex(&bytes)));
        }
        _ => bytes_written += write_clips(out, fs_hz, r, &mut files)?,
    }
    let dcase = dcase_table(r);
    let rel = format!("meta/dcase/{:05}.csv", r.recording.index);
    write_atomic(&out.join(&rel), dcase.as_bytes())?;
    files.push((rel, sha256_hex(dcase.as_bytes())));

    let marker = Marker {
        recording: r.recording.clone(),
        clips: r.clips.clone(),
        info: r.info.clone(),
        files,
        emptycond_length_s,
    };
    let json = serde_json::to_vec_pretty(&marker).map_err(|e| GenError::Invalid(e.to_string()))?;
    write_atomic(&marker_path(out, &r.recording), &json)?;
    Ok(bytes_written + json.len() as u64)
}
