//! A small hand-made dataset in the Robot Kidnapper layout, generated into a folder (tests, the
//! quick start, CI). Nothing binary lives in git.
//!
//! Each person clip holds 2–4 footstep-like noise bursts (exponentially decaying white noise)
//! from a point on the floor at azimuth θ (uniform) and distance r ∈ [0.7, 3] m, reaching each
//! mic of the layout with its propagation delay (fractional, linear interpolation), 1/distance
//! spreading, and an outward-facing cardioid gain 0.5 + 0.5·cos(angle to the mic's outward
//! direction) — a clear directional cue. Every clip also holds the room's background: a hum
//! (room-specific fundamental + 2 harmonics, same phase at all mics), independent sensor noise
//! and, for `dynamic` clips, extra broadband "motor" noise. Empty clips hold background only.
//! Loudness grows sneaky < normal < loud. Room 0, 2, … reference an `emptycond` recording
//! (`empty/<room>_emptycond.wav`, 22 s); rooms 1, 3, … reference their own empty clips by prefix.
//! `empty/empty_aug.csv` lists two 24-s augmentation recordings. `meta/layout.json` holds the mics.

use crate::audio::{self, Audio, SAMPLE_RATE};
use crate::data::CLIP_SAMPLES;
use crate::error::{Error, Result};
use crate::layout::Layout;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use sneak_doa::SPEED_OF_SOUND_M_S;
use sneak_format::PANORAMA_WIDTH_PX;
use std::fmt::Write as _;
use std::path::Path;

/// What to generate.
#[derive(Clone, Debug)]
pub struct FixtureConfig {
    /// Room names (hyphenated).
    pub rooms: Vec<String>,
    /// Person clips per (room, movement, robot state), movements sneaky/normal/loud.
    pub per_bucket: usize,
    /// `still` clips per (room, robot state) (dropped by the reader by default).
    pub still_per_robot: usize,
    /// Empty clips per (room, robot state).
    pub empty_per_robot: usize,
    /// Mic layout.
    pub layout: Layout,
    /// Seed.
    pub seed: u64,
}

impl Default for FixtureConfig {
    fn default() -> Self {
        FixtureConfig {
            rooms: vec!["room-a".into(), "room-b".into(), "room-c".into()],
            per_bucket: 6,
            still_per_robot: 2,
            empty_per_robot: 6,
            layout: Layout::square4(0.1, 1.0),
            seed: 7,
        }
    }
}

fn noise(rng: &mut ChaCha8Rng, n: usize, amp: f32) -> Vec<f32> {
    (0..n)
        .map(|_| (rng.random::<f32>() * 2.0 - 1.0) * amp)
        .collect()
}

fn background(
    rng: &mut ChaCha8Rng,
    room: usize,
    dynamic: bool,
    mics: usize,
    n: usize,
    offset: usize,
) -> Vec<Vec<f32>> {
    let f0 = 90.0 + 37.0 * room as f64;
    let hum: Vec<f32> = (0..n)
        .map(|i| {
            let t = (i + offset) as f64 / SAMPLE_RATE as f64;
            (0.004 * (2.0 * std::f64::consts::PI * f0 * t).sin()
                + 0.002 * (2.0 * std::f64::consts::PI * 2.0 * f0 * t).sin()
                + 0.001 * (2.0 * std::f64::consts::PI * 3.0 * f0 * t).sin()) as f32
        })
        .collect();
    let motor = if dynamic {
        noise(rng, n, 0.003)
    } else {
        vec![0.0; n]
    };
    (0..mics)
        .map(|_| {
            let s = noise(rng, n, 0.002);
            (0..n).map(|i| hum[i] + motor[i] + s[i]).collect()
        })
        .collect()
}

/// Renders one person clip's footsteps at (θ, r) into `chans` (added).
fn add_steps(
    rng: &mut ChaCha8Rng,
    chans: &mut [Vec<f32>],
    layout: &Layout,
    theta: f64,
    r: f64,
    loudness: f32,
) {
    let src = [r * theta.cos(), r * theta.sin(), 0.0];
    let n = chans[0].len();
    let steps = rng.random_range(2..=4);
    for _ in 0..steps {
        let len = 2646; // 60 ms
        let onset = rng.random_range(0..n - len - 200);
        let burst: Vec<f32> = (0..len)
            .map(|i| (rng.random::<f32>() * 2.0 - 1.0) * (-(i as f32) / 660.0).exp() * loudness)
            .collect();
        for (m, ch) in chans.iter_mut().enumerate() {
            let p = layout.mics[m].position;
            let d = ((src[0] - p[0]).powi(2) + (src[1] - p[1]).powi(2) + (src[2] - p[2]).powi(2))
                .sqrt();
            let delay = d / SPEED_OF_SOUND_M_S * SAMPLE_RATE as f64;
            let (hx, hy) = (p[0], p[1]);
            let hn = (hx * hx + hy * hy).sqrt().max(1e-9);
            let (vx, vy) = (src[0] - p[0], src[1] - p[1]);
            let vn = (vx * vx + vy * vy).sqrt().max(1e-9);
            let cosang = (hx * vx + hy * vy) / (hn * vn);
            let g = ((0.5 + 0.5 * cosang) / d) as f32;
            let di = delay.floor() as usize;
            let fr = (delay - di as f64) as f32;
            for (i, &b) in burst.iter().enumerate() {
                let j = onset + i + di;
                if j + 1 < n {
                    ch[j] += g * b * (1.0 - fr);
                    ch[j + 1] += g * b * fr;
                }
            }
        }
    }
}

/// What every clip of one fixture room shares: the dataset folder, the config, the room's
/// index (its background's character), the mic count and its empty-room key.
struct RoomClips<'a> {
    dir: &'a Path,
    cfg: &'a FixtureConfig,
    ri: usize,
    mics: usize,
    key: String,
}

impl RoomClips<'_> {
    /// Writes clip `name` (the room's background at a random offset, plus footsteps for
    /// `person` = (azimuth, distance, loudness, class)) and appends its `data.csv` row.
    fn write(
        &self,
        rng: &mut ChaCha8Rng,
        name: String,
        person: Option<(f64, f64, f32, f32)>,
        dynamic: bool,
        csv: &mut String,
    ) -> Result<()> {
        let (dir, cfg, ri, mics, key) = (self.dir, self.cfg, self.ri, self.mics, &self.key);
        let off = rng.random_range(0..SAMPLE_RATE as usize);
        let mut ch = background(rng, ri, dynamic, mics, CLIP_SAMPLES, off);
        let (pf, x, depth, class) = match person {
            Some((theta, r, loud, class)) => {
                add_steps(rng, &mut ch, &cfg.layout, theta, r, loud);
                (
                    1,
                    PANORAMA_WIDTH_PX * theta / (2.0 * std::f64::consts::PI),
                    r,
                    class,
                )
            }
            None => (0, 1800.0, -1.0, 0.0),
        };
        let p = dir.join(&name);
        std::fs::create_dir_all(&p).map_err(Error::io(&p))?;
        audio::write_wav(
            &p.join("audio.wav"),
            &Audio {
                channels: ch,
                sample_rate: SAMPLE_RATE,
            },
        )?;
        let _ = writeln!(csv, "{name},{pf},{x:.3},{depth:.3},{key},{class}");
        Ok(())
    }
}

/// Writes the fixture dataset into `dir` (created). Returns the number of `data.csv` rows.
pub fn write_fixture(dir: &Path, cfg: &FixtureConfig) -> Result<usize> {
    let mics = cfg.layout.mics.len();
    let mut rng = sneak_seed::rng(cfg.seed, crate::seeds::FIXTURE, &[]);
    let mk = |p: &Path| std::fs::create_dir_all(p).map_err(Error::io(p));
    mk(&dir.join("meta"))?;
    mk(&dir.join("empty"))?;
    cfg.layout
        .save_json(&dir.join("meta").join("layout.json"))?;
    let mut csv = String::from(sneak_format::DATA_CSV_HEADER);
    let mut rows = 0;
    let date = "20240101";
    for (ri, room) in cfg.rooms.iter().enumerate() {
        let key = if ri % 2 == 0 {
            format!("{room}_emptycond")
        } else {
            format!("{date}_{room}_empty")
        };
        if ri % 2 == 0 {
            let n = 22 * CLIP_SAMPLES;
            let a = Audio {
                channels: background(&mut rng, ri, false, mics, n, 0),
                sample_rate: SAMPLE_RATE,
            };
            audio::write_wav(&dir.join("empty").join(format!("{key}.wav")), &a)?;
        }
        let clips = RoomClips {
            dir,
            cfg,
            ri,
            mics,
            key,
        };
        for (robot, dynamic) in [("static", false), ("dynamic", true)] {
            for (mv, loud, class) in [
                ("still", 0.3f32, 1.0f32),
                ("sneaky", 0.25, 2.0),
                ("normal", 0.5, 3.0),
                ("loud", 1.0, 4.0),
            ] {
                let count = if mv == "still" {
                    cfg.still_per_robot
                } else {
                    cfg.per_bucket
                };
                for i in 0..count {
                    let theta = rng.random::<f64>() * 2.0 * std::f64::consts::PI;
                    let r = rng.random_range(0.7..3.0);
                    let name = format!("{date}_{room}_p1_{mv}_{robot}_1_{i:04}");
                    clips.write(
                        &mut rng,
                        name,
                        Some((theta, r, loud, class)),
                        dynamic,
                        &mut csv,
                    )?;
                    rows += 1;
                }
            }
            for i in 0..cfg.empty_per_robot {
                let name = format!("{date}_{room}_empty_{robot}_1_{i:04}");
                clips.write(&mut rng, name, None, dynamic, &mut csv)?;
                rows += 1;
            }
        }
    }
    let p = dir.join("data.csv");
    std::fs::write(&p, csv).map_err(Error::io(&p))?;
    write_empty_aug(dir, &mut rng, mics)?;
    Ok(rows)
}

/// The two augmentation backgrounds (`empty/aug_{0,1}.wav`, 24 clips long, 1.5× louder)
/// and `empty/empty_aug.csv` listing them.
fn write_empty_aug(dir: &Path, rng: &mut ChaCha8Rng, mics: usize) -> Result<()> {
    let mut aug = String::from(sneak_format::EMPTY_AUG_CSV_HEADER);
    for k in 0..2 {
        let n = 24 * CLIP_SAMPLES;
        let mut ch = background(rng, 10 + k, k == 1, mics, n, 0);
        for c in &mut ch {
            for v in c.iter_mut() {
                *v *= 1.5;
            }
        }
        let name = format!("aug_{k}.wav");
        audio::write_wav(
            &dir.join("empty").join(&name),
            &Audio {
                channels: ch,
                sample_rate: SAMPLE_RATE,
            },
        )?;
        let _ = writeln!(aug, "{name},24.0");
    }
    let p = dir.join("empty").join("empty_aug.csv");
    std::fs::write(&p, aug).map_err(Error::io(&p))
}
