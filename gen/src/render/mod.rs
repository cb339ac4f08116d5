//! Rendering one recording: robot motion, a person's walk and steps, room acoustics, noise.
//!
//! For a recording of length T in room k:
//! 1. the room's scene, noise character and participants come from seed streams of room k;
//!    the robot's motion, the walk, the steps and every noise sample from the recording's
//!    own stream — so a recording renders the same bytes wherever and whenever it is rendered;
//! 2. each footstep is a source at its floor contact point, heard through an RIR set computed
//!    for the mic poses at its onset, with the furniture and the robot's body as occluders;
//! 3. the dry person signal is scaled to the drawn person-to-noise ratio against the room
//!    noise (diffuse field plus directional point sources, unit power together), then room
//!    noise, the switched-on robot's fans and electronics (always; stationary sources are
//!    steady-state fields, [`stationary`]), its driving noise (when driving) and mic
//!    self-noise are added, the per-mic gains applied, the sum scaled to
//!    a fixed recording level and rounded to the recorder's resolution (`sample_format`,
//!    16-bit by default: the room noise sits near −50 dBFS, the rounding error at −101 dBFS,
//!    11 dB under the mic self-noise).
//!
//! The robot's pose is drawn per recording ([`crate::placement`]) unless the config keeps one
//! per room; walks follow the config's waypoint rule.

pub mod cost;
mod events;
mod mount;
mod noise_mix;
mod person;
mod place;
mod stationary;

use crate::config::{FS_HZ, GenConfig};
use crate::dataset::record::{ClipInfo, RecordingInfo, Rendered, TrackPoint};
use crate::dataset::{ClipLabel, ClipName, centerpoint_x, robot_frame_azimuth};
use crate::error::{GenError, Result};
use crate::noise::{AmbientNoise, EgoNoise, NoiseBank, PointSource, PoweredNoise, draw_sources};
use crate::plan::{CLIP_HOP_S, CLIP_S, Recording, RecordingKind, emptycond_key};
use crate::seeds::{self, derive, rng};
use cost::{CostSheet, Factor};
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};
use sneak_footsteps::Walk;
use sneak_footsteps::sound::{Floor, FootstepSource, FootstepSynth, SampleBank, Shoe};
use sneak_format::NameIndex;
use sneak_scenes::{MicLayout, Scene};
use sneak_sim::{Hybrid, Mic, RirOptions, Room};
use std::sync::OnceLock;
use std::time::Instant;

/// RMS of the room noise in the written files (≈ −50 dBFS), the same for every recording so
/// that a room's background profile matches its clips.
pub const ROOM_NOISE_RMS: f64 = 0.003;

/// Robot-frame position of the driving noise (m): the drive wheels' contact line.
const EGO_SOURCE_M: [f64; 3] = [0.0, 0.0, 0.05];

/// Robot poses tried per recording before its walk planning error is reported: a pose in a
/// corner crowded with furniture can leave a walker no room.
const POSE_TRIES: u64 = 8;

/// Everything shared by the recordings of one room.
#[derive(Clone, Debug)]
pub struct RoomContext {
    /// The sampled scene (its motion is the static start pose; recordings plan their own).
    pub scene: Scene,
    /// Identifier written into the metadata.
    pub scene_id: String,
    /// Room noise character (synthesised noise).
    pub ambient: AmbientNoise,
    /// Robot self-noise character.
    pub ego: EgoNoise,
    /// Driving noise power re room noise (dB).
    pub ego_db: f64,
    /// The switched-on robot's fans and electronics.
    pub powered: PoweredNoise,
    /// Directional room noise sources (empty when a recorded noise bank is used).
    pub sources: Vec<PointSource>,
    /// Index into the recorded noise bank, when one is used.
    pub noise_file: Option<usize>,
    /// Index into the recorded self-noise bank, when one is used.
    pub self_noise_file: Option<usize>,
    /// Participants: (id, shoe).
    pub participants: Vec<(String, Shoe)>,
    /// What the footsteps hit.
    pub floor: Floor,
}

/// The renderer: config, layout, recorded banks and per-room contexts (built lazily).
pub struct Renderer {
    cfg: GenConfig,
    layout: MicLayout,
    steps: FootstepSource,
    noise_bank: Option<NoiseBank>,
    self_noise_bank: Option<NoiseBank>,
    rooms: Vec<OnceLock<std::result::Result<RoomContext, std::sync::Arc<GenError>>>>,
}

/// `meta/layout.json`: the mic positions in the robot frame, for the trainer's baselines.
pub fn layout_json(r: &Renderer) -> Result<String> {
    use sneak_format::layout::{LayoutFile, LayoutMic, ROBOT_FRAME};
    let l = LayoutFile {
        name: Some(r.layout.name.clone()),
        frame: Some(ROBOT_FRAME.into()),
        mics: r
            .layout
            .mics
            .iter()
            .map(|m| LayoutMic {
                position: m.position_m,
                pattern: Some(m.pattern.name().into()),
                p: Some(m.pattern.omni_weight()),
                look_azimuth_deg: Some(m.look_azimuth_deg),
                look_elevation_deg: Some(m.look_elevation_deg),
            })
            .collect(),
    };
    Ok(l.to_json())
}

impl Renderer {
    /// Checks the config and loads the layout and any recorded banks (errors name the file).
    pub fn new(cfg: &GenConfig) -> Result<Self> {
        cfg.validate()?;
        let layout = MicLayout::load(&cfg.scene.layout, &sneak_scenes::StretchGeometry::RE1)?;
        let n_mics = layout.len();
        let steps = match &cfg.sources.footstep_dir {
            Some(dir) => FootstepSource::Bank(SampleBank::load(dir, FS_HZ as f64)?),
            None => FootstepSource::Synth(FootstepSynth::new(cfg.sound.clone(), FS_HZ as f64)?),
        };
        let noise_bank = cfg
            .sources
            .noise_dir
            .as_ref()
            .map(|d| NoiseBank::load(d, n_mics, FS_HZ))
            .transpose()?;
        let self_noise_bank = cfg
            .sources
            .self_noise_dir
            .as_ref()
            .map(|d| NoiseBank::load(d, n_mics, FS_HZ))
            .transpose()?;
        Ok(Renderer {
            cfg: cfg.clone(),
            layout,
            steps,
            noise_bank,
            self_noise_bank,
            rooms: (0..cfg.rooms).map(|_| OnceLock::new()).collect(),
        })
    }

    /// The mic count of the layout (= channels of every file).
    pub fn n_mics(&self) -> usize {
        self.layout.len()
    }

    /// The context of room `k`, built on first use (same result whichever thread builds it).
    pub fn room(&self, k: usize) -> Result<&RoomContext> {
        self.rooms[k]
            .get_or_init(|| self.build_room(k).map_err(std::sync::Arc::new))
            .as_ref()
            .map_err(|source| GenError::Room {
                room: k,
                name: self.cfg.room_name(k),
                source: source.clone(),
            })
    }

    fn build_room(&self, k: usize) -> Result<RoomContext> {
        let seed = self.cfg.seed;
        let mut scene_cfg = self.cfg.scene.clone();
        scene_cfg.motion.kind = sneak_scenes::MotionKind::Static;
        let scene_seed = derive(seed, seeds::SCENE, &[k as u64]);
        let scene = Scene::sample(&scene_cfg, scene_seed)?;
        let mut nrng = rng(seed, seeds::ROOM_NOISE, &[k as u64]);
        let ambient = AmbientNoise::draw(&self.cfg.noise.ambient, &mut nrng);
        let ego = EgoNoise::draw(&self.cfg.noise.ego, &mut nrng);
        let ego_db = self.cfg.noise.ego_db.draw(&mut nrng);
        let noise_file = self.noise_bank.as_ref().map(|b| b.pick(&mut nrng));
        let self_noise_file = self.self_noise_bank.as_ref().map(|b| b.pick(&mut nrng));
        // New draws take their own sub-streams, so each can be switched off alone.
        let powered = PoweredNoise::draw(
            &self.cfg.noise.powered,
            &mut rng(seed, seeds::POWERED_NOISE, &[k as u64]),
        );
        let sources = if self.noise_bank.is_some() {
            Vec::new() // recorded rooms carry their own sources
        } else {
            let plan = scene.floor_plan();
            draw_sources(
                &self.cfg.noise.sources,
                scene.room.size_m,
                ambient.hum_hz,
                &|p| plan.point_free(p, 0.02),
                &mut rng(seed, seeds::NOISE_SOURCES, &[k as u64]),
            )
        };
        let mut prng = rng(seed, seeds::PARTICIPANTS, &[k as u64]);
        let shoes = [Shoe::HardSole, Shoe::Sneaker, Shoe::Socks];
        let participants = (0..self.cfg.participants_per_room)
            .map(|p| {
                (
                    format!("p{:03}{}", k, p),
                    shoes[prng.random_range(0..shoes.len())],
                )
            })
            .collect();
        let floor = sneak_footsteps::events::sound_floor(scene.floor_material());
        Ok(RoomContext {
            scene_id: format!("{}:{scene_seed:016x}", self.cfg.room_name(k)),
            scene,
            ambient,
            ego,
            ego_db,
            powered,
            sources,
            noise_file,
            self_noise_file,
            participants,
            floor,
        })
    }

    /// The RIR settings for a room: length from its Sabine RT60 (clamped), hybrid tail.
    fn rir_options(&self, room: &Room, seed: u64) -> RirOptions {
        let r = &self.cfg.rir;
        // The slowest band decides how long the response must be.
        let rt60 = sneak_sim::rt60::sabine(room, self.cfg.c_m_s)
            .0
            .into_iter()
            .fold(0.0f64, f64::max);
        let rt60 = if rt60.is_finite() {
            rt60
        } else {
            r.max_length_s
        };
        RirOptions {
            fs_hz: FS_HZ as f64,
            c_m_s: self.cfg.c_m_s,
            length_s: (rt60 * r.length_rt60).clamp(r.min_length_s, r.max_length_s),
            fd_taps: r.fd_taps,
            air_absorption: r.air_absorption,
            hybrid: Some(Hybrid {
                transition_s: r.transition_s,
                seed,
            }),
            high_pass: if r.high_pass {
                sneak_sim::HighPass::AllenBerkley
            } else {
                sneak_sim::HighPass::None
            },
            random_ism: (r.random_ism_m > 0.0).then_some(sneak_sim::RandomIsm {
                max_displacement_m: r.random_ism_m,
                seed,
            }),
            ..RirOptions::default()
        }
    }

    /// Renders one recording of the plan; an error names the recording and its room.
    pub fn render(&self, rec: &Recording) -> Result<Rendered> {
        self.render_costed(rec, &mut CostSheet::new())
    }

    /// [`Renderer::render`], adding the time each realism factor took to `costs`.
    pub fn render_costed(&self, rec: &Recording, costs: &mut CostSheet) -> Result<Rendered> {
        self.render_recording(rec, costs).map_err(|e| match e {
            room @ GenError::Room { .. } => room,
            e => GenError::Recording {
                index: rec.index,
                room: rec.room_name.clone(),
                source: Box::new(e),
            },
        })
    }

    fn render_recording(&self, rec: &Recording, costs: &mut CostSheet) -> Result<Rendered> {
        let ctx = costs.time(Factor::Room, |_| self.room(rec.room))?;
        let cfg = &self.cfg;
        let fs = FS_HZ as f64;
        let frames = (rec.length_s * fs).round() as usize;
        let mut rng = rng(cfg.seed, seeds::RECORDING, &[rec.index as u64]);
        let robot_state = rec.kind.robot();
        let (scene, person) = costs.time(Factor::Placement, |_| self.place(ctx, rec))?;
        let n_mics = self.n_mics();

        // --- the person -------------------------------------------------------------------
        let mut info = RecordingInfo {
            scene_id: ctx.scene_id.clone(),
            rt60_s: sneak_sim::rt60::sabine(&scene.sim_room(scene.robot_pose_at(0.0)), cfg.c_m_s)
                .0
                .to_vec(),
            emptycond: emptycond_key(&cfg.date, &rec.room_name, robot_state),
            ..RecordingInfo::default()
        };
        // `place` gives a walk to person recordings only; `person` is silent for other kinds.
        let mut person_audio = match person.as_ref() {
            Some(walk) => self.person(ctx, rec, &scene, walk, &mut info, &mut rng, costs)?,
            None => vec![vec![0.0f32; frames]; n_mics],
        };
        // Doors, chairs, keys, knocks: in every kind of recording, from their own stream.
        self.add_room_events(rec, &scene, &mut person_audio, &mut info, costs)?;

        // --- room noise, the robot's own noise -------------------------------------------
        let (mix, has_sensor) = self.noise(ctx, rec, &scene, frames, &mut info, &mut rng, costs)?;
        let mixing = Instant::now();

        // --- sum, mic self-noise, mic gains, level ------------------------------------------
        // Mic self-noise: drawn with the diffuse field, else (a recorded room noise and
        // nothing stationary on top) here.
        let sensor = if has_sensor {
            0.0
        } else {
            10f64.powf(cfg.noise.sensor_db / 20.0)
        };
        let gains: Vec<f64> = scene.world_mics_at(0.0).iter().map(|m| m.gain).collect();
        let mut bulk = sneak_seed::bulk(&mut rng);
        // Summed, scaled and rounded to the recorder's resolution a block at a time (while the
        // block is in cache): the same numbers whether stored as float32 clips or as a
        // compact PCM recording (sneak_format::sample).
        const BLOCK: usize = 4096;
        let mut clipped = 0;
        let audio: Vec<Vec<f32>> = mix
            .into_iter()
            .zip(person_audio)
            .zip(gains)
            .map(|((noise, pers), g)| {
                // f32 throughout: the sum is rounded to 16 bits (≈ 1e-5 of its range) anyway.
                let (sensor, scale) = (sensor as f32, (g * ROOM_NOISE_RMS) as f32);
                let mut ch = noise;
                for (k, block) in ch.chunks_mut(BLOCK).enumerate() {
                    let lo = (k * BLOCK).min(pers.len());
                    let pers = &pers[lo..(lo + block.len()).min(pers.len())];
                    if sensor > 0.0 {
                        for (n, p) in block.iter_mut().zip(pers) {
                            let s: f32 = StandardNormal.sample(&mut bulk);
                            *n = (*n + p + sensor * s) * scale;
                        }
                    } else {
                        for (n, p) in block.iter_mut().zip(pers) {
                            *n = (*n + p) * scale;
                        }
                    }
                    clipped += cfg.sample_format.quantize(block);
                }
                ch
            })
            .collect();
        info.clipped_samples = clipped;
        costs.charge(Factor::Mixing, mixing.elapsed());

        // --- labels -------------------------------------------------------------------------
        let (clips, track) = costs.time(Factor::Labels, |_| {
            let clips = self.label_clips(rec, &scene, person.as_ref(), &info);
            (clips, track(&scene, person.as_ref(), rec.length_s))
        });
        Ok(Rendered {
            recording: rec.clone(),
            audio,
            clips,
            track,
            info,
        })
    }

    /// Labels on the 4 Hz grid from the exact geometry at each clip's centre (start + 0.5 s).
    fn label_clips(
        &self,
        rec: &Recording,
        scene: &Scene,
        walk: Option<&Walk>,
        info: &RecordingInfo,
    ) -> Vec<ClipInfo> {
        let cfg = &self.cfg;
        let robot = rec.kind.robot();
        let person = match rec.kind {
            RecordingKind::Person { style, .. } => {
                Some((info.participant.clone().unwrap_or_default(), style))
            }
            _ => None,
        };
        (0..rec.clip_count())
            .map(|k| {
                let t0 = k as f64 * CLIP_HOP_S;
                // Labels describe the clip's centre: a walker circling at 1.7 m turns ~40°/s,
                // so the start of a 1-s clip lags the mean direction of its steps by ~20°.
                let t_label = t0 + 0.5 * CLIP_S;
                let pose = scene.robot_pose_at(t_label);
                let name = ClipName {
                    date: cfg.date.clone(),
                    room: rec.room_name.clone(),
                    person: person.clone(),
                    robot,
                    take: NameIndex::number(rec.take),
                    idx: NameIndex::padded(k as u32, 4),
                }
                .to_string();
                let footsteps = info
                    .footsteps
                    .iter()
                    .filter(|s| s.onset_s >= t0 && s.onset_s < t0 + 1.0)
                    .count();
                let (label, theta, r, pxy) = match (walk, &person) {
                    (Some(w), Some((_, style))) => {
                        let p = w.position_at(t_label);
                        let theta = robot_frame_azimuth(p, [pose.x_m, pose.y_m], pose.yaw_rad);
                        let r = ((p[0] - pose.x_m).powi(2) + (p[1] - pose.y_m).powi(2)).sqrt();
                        (
                            ClipLabel {
                                person: 1,
                                centerpoint_x: centerpoint_x(theta),
                                depth: r,
                                emptycond: info.emptycond.clone(),
                                classes: style.class_index(),
                            },
                            Some(theta),
                            Some(r),
                            Some(p),
                        )
                    }
                    _ => (
                        ClipLabel {
                            person: 0,
                            centerpoint_x: -1.0,
                            depth: -1.0,
                            emptycond: info.emptycond.clone(),
                            classes: 0,
                        },
                        None,
                        None,
                        None,
                    ),
                };
                ClipInfo {
                    path: name,
                    start_s: t0,
                    label,
                    theta_rad: theta,
                    r_m: r,
                    person_xy_m: pxy,
                    robot_pose: [pose.x_m, pose.y_m, pose.yaw_rad],
                    footsteps,
                }
            })
            .collect()
    }
}

/// The DCASE-style geometry every 100 ms: the person's floor position and the robot's pose.
fn track(scene: &Scene, person: Option<&Walk>, length_s: f64) -> Vec<TrackPoint> {
    (0..=((length_s / 0.1) as usize))
        .map(|f| {
            let t = f as f64 * 0.1;
            let pose = scene.robot_pose_at(t);
            TrackPoint {
                t_s: t,
                person_xy_m: person.map(|w| w.position_at(t)),
                robot_pose: [pose.x_m, pose.y_m, pose.yaw_rad],
            }
        })
        .collect()
}

/// Scene mics as simulator mics, with unit gain: the per-mic gains are applied after mixing,
/// because a mic's gain scales everything it hears, not only the footsteps.
fn sim_mics(scene: &Scene, t_s: f64) -> Vec<Mic> {
    let mut mics = scene.sim_mics_at(t_s);
    mics.iter_mut().for_each(|m| m.gain = 1.0);
    mics
}

/// Mean power per sample, averaged over channels.
fn mean_power(chans: &[Vec<f32>]) -> f64 {
    let n: usize = chans.iter().map(Vec::len).sum();
    chans
        .iter()
        .flatten()
        .map(|v| (*v as f64).powi(2))
        .sum::<f64>()
        / n.max(1) as f64
}

/// Scales to unit mean power (a silent input stays silent).
fn normalise_power(mut chans: Vec<Vec<f32>>) -> Vec<Vec<f32>> {
    let p = mean_power(&chans);
    if p > 0.0 {
        let g = 1.0 / p.sqrt();
        chans
            .iter_mut()
            .flatten()
            .for_each(|v| *v = (*v as f64 * g) as f32);
    }
    chans
}
