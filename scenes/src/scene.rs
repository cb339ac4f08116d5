//! Randomised scenes: a room with furniture, the robot (start pose and motion), and its mic
//! layout with per-mic perturbations, all drawn from one seed.

use crate::capsule::CapsuleConfig;
use crate::error::{Result, SceneError, check_range, check_span};
use crate::geometry::FloorPlan;
use crate::layout::{DEFAULT_LAYOUT, MicLayout, MicPerturbation, WorldMic};
use crate::material::{Material, Surface};
use crate::motion::{MotionConfig, MotionKind, RobotMotion};
use crate::robot::{RobotPose, StretchGeometry};
use crate::room::{Furniture, FurnitureKind, OccluderBox, RoomSpec};
use crate::seed::{self, uniform};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// Energy transmission through the robot's body per octave band (125 Hz … 8 kHz) [est]:
/// aluminium/plastic shells a few mm thick, small enough for low frequencies to diffract.
pub const ROBOT_TRANSMISSION: [f64; 7] = [0.6, 0.4, 0.2, 0.1, 0.05, 0.03, 0.02];

/// Default [`SceneConfig::rt60_s`]: furnished offices, labs and homes, inside the ranges that
/// Cross3D (0.2–1.3 s; Diaz-Guerra et al., IEEE/ACM TASLP 29, 2021) and SRP-DNN (0.1–1.0 s)
/// draw their training rooms' reverberation times from.
pub const DEFAULT_RT60_S: [f64; 2] = [0.2, 1.0];

/// Ranges for domain randomisation. Every field has a default; unknown fields are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SceneConfig {
    /// Room length (x) range, metres.
    pub length_m: [f64; 2],
    /// Room width (y) range, metres.
    pub width_m: [f64; 2],
    /// Room height range, metres.
    pub height_m: [f64; 2],
    /// Floor materials to draw from (uniformly).
    pub floor_materials: Vec<Material>,
    /// Wall materials to draw from, independently per wall.
    pub wall_materials: Vec<Material>,
    /// Ceiling materials to draw from.
    pub ceiling_materials: Vec<Material>,
    /// Mid-frequency (500 Hz–1 kHz) Sabine reverberation time range, seconds, drawn
    /// log-uniformly per room and reached by furnishing absorption over the drawn materials
    /// ([`crate::reverb`]); a room whose materials are already deader keeps them as they are.
    /// `[0, 0]`: no furnishing, the bare materials' own reverberation.
    pub rt60_s: [f64; 2],
    /// Number of furniture items, inclusive range.
    pub furniture_count: [u32; 2],
    /// Kinds of furniture to draw from.
    pub furniture_kinds: Vec<FurnitureKind>,
    /// Mic layout: a preset name or a path to a layout TOML file.
    pub layout: String,
    /// Per-mic gain jitter: uniform in ± this many dB.
    pub mic_gain_db: f64,
    /// Per-mic position jitter: uniform in ± this many metres on each axis.
    pub mic_position_jitter_m: f64,
    /// Per-mic look-direction jitter: uniform in ± this many degrees (azimuth and elevation).
    pub mic_look_jitter_deg: f64,
    /// Real capsules: per-band polar pattern and response per mic (off: ideal capsules).
    pub capsules: CapsuleConfig,
    /// Clearance a person needs from walls and furniture, metres (body radius + margin);
    /// a sampled scene always leaves some floor with this clearance.
    pub person_clearance_m: f64,
    /// Robot motion settings (static/dynamic, speeds, clearance, duration).
    pub motion: MotionConfig,
}

impl Default for SceneConfig {
    fn default() -> Self {
        SceneConfig {
            length_m: [3.5, 12.0],
            width_m: [3.0, 10.0],
            height_m: [2.4, 4.0],
            floor_materials: Material::for_surface(Surface::Floor),
            wall_materials: Material::for_surface(Surface::Wall),
            ceiling_materials: Material::for_surface(Surface::Ceiling),
            rt60_s: DEFAULT_RT60_S,
            furniture_count: [0, 6],
            furniture_kinds: FurnitureKind::ALL.to_vec(),
            layout: DEFAULT_LAYOUT.to_string(),
            mic_gain_db: 2.0,
            mic_position_jitter_m: 0.003,
            mic_look_jitter_deg: 5.0,
            capsules: CapsuleConfig::default(),
            person_clearance_m: 0.3,
            motion: MotionConfig::default(),
        }
    }
}

impl SceneConfig {
    /// Parses a config from TOML (unknown fields are errors).
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<SceneConfig> {
        let cfg: SceneConfig = toml::from_str(text).map_err(|e| SceneError::Parse {
            what: "scene config",
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        cfg.validate()?;
        Ok(cfg)
    }

    /// Checks every range and list.
    pub fn validate(&self) -> Result<()> {
        let c = "scene config";
        check_span(
            c,
            "length_m",
            self.length_m,
            1.5,
            100.0,
            "ordered, 1.5..100 m",
        )?;
        check_span(
            c,
            "width_m",
            self.width_m,
            1.5,
            100.0,
            "ordered, 1.5..100 m",
        )?;
        check_span(
            c,
            "height_m",
            self.height_m,
            1.5,
            30.0,
            "ordered, 1.5..30 m",
        )?;
        for (field, list) in [
            ("floor_materials", &self.floor_materials),
            ("wall_materials", &self.wall_materials),
            ("ceiling_materials", &self.ceiling_materials),
        ] {
            if list.is_empty() {
                return Err(SceneError::InvalidValue(crate::error::InvalidValue {
                    context: c.into(),
                    field,
                    value: "[]".into(),
                    expected: "at least one material",
                }));
            }
        }
        if self.rt60_s != [0.0, 0.0] {
            check_span(
                c,
                "rt60_s",
                self.rt60_s,
                0.1,
                10.0,
                "[0, 0] (bare materials) or ordered, 0.1..10 s",
            )?;
        }
        if self.furniture_kinds.is_empty() && self.furniture_count[1] > 0 {
            return Err(SceneError::InvalidValue(crate::error::InvalidValue {
                context: c.into(),
                field: "furniture_kinds",
                value: "[]".into(),
                expected: "at least one kind when furniture_count allows furniture",
            }));
        }
        if self.furniture_count[0] > self.furniture_count[1] || self.furniture_count[1] > 64 {
            return Err(SceneError::InvalidValue(crate::error::InvalidValue {
                context: c.into(),
                field: "furniture_count",
                value: format!("{:?}", self.furniture_count),
                expected: "ordered, at most 64",
            }));
        }
        check_range(c, "mic_gain_db", self.mic_gain_db, 0.0, 20.0, "0..20 dB")?;
        self.capsules.validate()?;
        check_range(
            c,
            "mic_position_jitter_m",
            self.mic_position_jitter_m,
            0.0,
            0.05,
            "0..0.05 m",
        )?;
        check_range(
            c,
            "mic_look_jitter_deg",
            self.mic_look_jitter_deg,
            0.0,
            45.0,
            "0..45 deg",
        )?;
        check_range(
            c,
            "person_clearance_m",
            self.person_clearance_m,
            0.05,
            1.0,
            "0.05..1 m",
        )?;
        self.motion.validate()
    }
}

/// A complete, sampled scene. Serialises to TOML/JSON and loads back identical.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The room, its materials and furniture.
    pub room: RoomSpec,
    /// The robot's body dimensions.
    pub robot: StretchGeometry,
    /// The mic layout (copied in full, so the scene file stands alone).
    pub layout: MicLayout,
    /// Per-mic gain, position and look jitter.
    pub mic_perturbation: MicPerturbation,
    /// The robot's pose over time.
    pub motion: RobotMotion,
    /// Clearance a person needs from walls and furniture, metres.
    pub person_clearance_m: f64,
}

impl Scene {
    /// Draws a scene from `cfg` with `seed`. The same (config, seed) gives a bit-identical
    /// scene. Fails only on an invalid config or layout.
    pub fn sample(cfg: &SceneConfig, seed: u64) -> Result<Scene> {
        cfg.validate()?;
        let robot = StretchGeometry::RE1;
        let layout = MicLayout::load(&cfg.layout, &robot)?;
        let mut room = sample_room(cfg, seed);

        // Robot start: a uniformly drawn spot of the robot's free space. If the furniture
        // leaves none (or no room for a person), drop furniture until it does.
        let mut rng = sneak_seed::rng(seed, seed::ROBOT, &[]);
        let start = robot_start(cfg, &robot, &mut room, &mut rng)?;
        let motion = match cfg.motion.kind {
            MotionKind::Static => RobotMotion::stationary(start),
            MotionKind::Dynamic => {
                RobotMotion::plan_dynamic(&room.floor_plan(), &robot, start, &cfg.motion, &mut rng)?
            }
        };

        let mut mic_perturbation = sample_mic_perturbation(cfg, seed, layout.len());
        if cfg.capsules.enabled {
            // Their own stream: switching capsules on leaves every other draw as it was.
            let mut rng = sneak_seed::rng(seed, seed::CAPSULES, &[]);
            mic_perturbation.capsules = layout
                .mics
                .iter()
                .map(|m| cfg.capsules.draw(m.pattern.omni_weight(), &mut rng))
                .collect();
        }
        Ok(Scene {
            room,
            robot,
            layout,
            mic_perturbation,
            motion,
            person_clearance_m: cfg.person_clearance_m,
        })
    }

    /// Checks a (possibly hand-written) scene: room, layout, and that the robot and a person
    /// both have somewhere to stand.
    pub fn validate(&self) -> Result<()> {
        self.room.validate()?;
        self.layout
            .validate(&format!("scene layout {}", self.layout.name), &self.robot)?;
        check_range(
            "scene",
            "person_clearance_m",
            self.person_clearance_m,
            0.05,
            1.0,
            "0.05..1 m",
        )?;
        let plan = self.floor_plan();
        if plan.free_cells(0.1, self.person_clearance_m).is_empty() {
            return Err(SceneError::NoFreeSpace {
                size_m: self.room.size_m,
                furniture: self.room.furniture.len(),
                who: "person",
                clearance_m: self.person_clearance_m,
            });
        }
        let start = self.motion.start;
        let need = self.robot.turning_radius_m();
        if !plan.point_free([start.x_m, start.y_m], need) {
            if plan.free_cells(0.1, need).is_empty() {
                return Err(SceneError::NoFreeSpace {
                    size_m: self.room.size_m,
                    furniture: self.room.furniture.len(),
                    who: "robot",
                    clearance_m: need,
                });
            }
            return Err(SceneError::RobotPoseBlocked {
                pose: start,
                clearance_m: need,
            });
        }
        Ok(())
    }

    /// The static floor plan (walls and furniture footprints, not the robot).
    pub fn floor_plan(&self) -> FloorPlan {
        self.room.floor_plan()
    }

    /// The floor material (what the footsteps hit).
    pub fn floor_material(&self) -> Material {
        self.room.floor
    }

    /// The robot's pose at `t_s` seconds.
    pub fn robot_pose_at(&self, t_s: f64) -> RobotPose {
        self.motion.pose_at(t_s)
    }

    /// (linear m/s, angular rad/s) of the robot at `t_s` seconds.
    pub fn robot_speed_at(&self, t_s: f64) -> (f64, f64) {
        self.motion.speed_at(t_s)
    }

    /// [`Scene::robot_speed_at`] at every sample `i / fs_hz` of `frames` ([`RobotMotion::speeds`]).
    pub fn robot_speeds(&self, frames: usize, fs_hz: f64) -> Vec<(f64, f64)> {
        self.motion.speeds(frames, fs_hz)
    }

    /// The mics in the world at the robot's pose at `t_s`, jitter applied, channel order.
    pub fn world_mics_at(&self, t_s: f64) -> Vec<WorldMic> {
        self.layout
            .world_mics(self.robot_pose_at(t_s), &self.mic_perturbation)
    }

    /// The robot's body boxes in the world at `pose`, as sound occluders.
    pub fn robot_occluders(&self, pose: RobotPose) -> Vec<OccluderBox> {
        self.robot
            .parts()
            .iter()
            .map(|p| OccluderBox {
                center_m: pose.to_world(p.center_m),
                half_extents_m: p.half_extents_m,
                yaw_rad: pose.yaw_rad,
                transmission: ROBOT_TRANSMISSION,
            })
            .collect()
    }

    /// Every occluder at robot pose `pose`: furniture first, then the robot's body.
    pub fn occluders(&self, pose: RobotPose) -> Vec<OccluderBox> {
        let mut out: Vec<OccluderBox> = self
            .room
            .furniture
            .iter()
            .map(Furniture::occluder)
            .collect();
        out.extend(self.robot_occluders(pose));
        out
    }

    /// The scene as pretty TOML.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| SceneError::Serialise {
            what: "scene",
            message: e.to_string(),
        })
    }

    /// The scene as pretty JSON.
    pub fn to_json_string(&self) -> Result<String> {
        serde_json::to_string_pretty(self).map_err(|e| SceneError::Serialise {
            what: "scene",
            message: e.to_string(),
        })
    }

    /// Parses and validates a scene from TOML.
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<Scene> {
        let s: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            what: "scene",
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Parses and validates a scene from JSON.
    pub fn from_json_str(text: &str, source_name: &str) -> Result<Scene> {
        let s: Scene = serde_json::from_str(text).map_err(|e| SceneError::Parse {
            what: "scene",
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }
}

/// The room of [`Scene::sample`]: size, materials and furniture from the `ROOM` stream, the
/// furnishing for a drawn RT60 (when `cfg.rt60_s` asks for one) from the `REVERB` stream.
fn sample_room(cfg: &SceneConfig, seed: u64) -> RoomSpec {
    let mut rng = sneak_seed::rng(seed, seed::ROOM, &[]);
    let size_m = [
        uniform(&mut rng, cfg.length_m),
        uniform(&mut rng, cfg.width_m),
        uniform(&mut rng, cfg.height_m),
    ];
    let pick = |rng: &mut rand_chacha::ChaCha8Rng, l: &[Material]| l[rng.random_range(0..l.len())];
    let floor = pick(&mut rng, &cfg.floor_materials);
    let ceiling = pick(&mut rng, &cfg.ceiling_materials);
    let walls = [0; 4].map(|_| pick(&mut rng, &cfg.wall_materials));
    let n_furniture = rng.random_range(cfg.furniture_count[0]..=cfg.furniture_count[1]);
    let mut furniture = Vec::new();
    for _ in 0..n_furniture {
        if let Some(f) = sample_furniture(&mut rng, size_m, &cfg.furniture_kinds, &furniture) {
            furniture.push(f);
        }
    }
    let mut room = RoomSpec {
        size_m,
        floor,
        ceiling,
        walls,
        furniture,
        furnishing: [0.0; 7],
    };
    if cfg.rt60_s != [0.0, 0.0] {
        // Its own stream, so that the target leaves every other draw of the room as it was.
        let mut rng = sneak_seed::rng(seed, seed::REVERB, &[]);
        let [lo, hi] = cfg.rt60_s.map(f64::ln);
        let target_s = uniform(&mut rng, [lo, hi]).exp();
        room.furnishing = room.furnishing_for_rt60(target_s);
    }
    room
}

/// The robot's start for [`Scene::sample`]: a uniformly drawn spot of the robot's free
/// space, dropping furniture until there is one (and room for a person).
fn robot_start(
    cfg: &SceneConfig,
    robot: &StretchGeometry,
    room: &mut RoomSpec,
    rng: &mut rand_chacha::ChaCha8Rng,
) -> Result<RobotPose> {
    let robot_clear = cfg.motion.centre_clearance_m(robot);
    let start = loop {
        let plan = room.floor_plan();
        let cells = plan.free_cells(0.25, robot_clear);
        let person_ok = !plan.free_cells(0.5, cfg.person_clearance_m).is_empty();
        if !cells.is_empty() && person_ok {
            let c = cells[rng.random_range(0..cells.len())];
            let p = [
                c[0] + (rng.random::<f64>() - 0.5) * 0.2,
                c[1] + (rng.random::<f64>() - 0.5) * 0.2,
            ];
            let p = if plan.point_free(p, robot_clear) {
                p
            } else {
                c
            };
            break RobotPose {
                x_m: p[0],
                y_m: p[1],
                yaw_rad: uniform(rng, [-PI, PI]),
            };
        }
        if room.furniture.pop().is_none() {
            return Err(SceneError::NoFreeSpace {
                size_m: room.size_m,
                furniture: 0,
                who: "robot",
                clearance_m: robot_clear,
            });
        }
    };
    Ok(start)
}

/// Per-mic gain, position and look jitter for `n` mics from the `MICS` stream.
fn sample_mic_perturbation(cfg: &SceneConfig, seed: u64, n: usize) -> MicPerturbation {
    let mut rng = sneak_seed::rng(seed, seed::MICS, &[]);
    let g = cfg.mic_gain_db;
    let j = cfg.mic_position_jitter_m;
    let a = cfg.mic_look_jitter_deg.to_radians();
    MicPerturbation {
        gains_db: (0..n).map(|_| uniform(&mut rng, [-g, g])).collect(),
        position_jitter_m: (0..n)
            .map(|_| [0; 3].map(|_| uniform(&mut rng, [-j, j])))
            .collect(),
        look_jitter_rad: (0..n)
            .map(|_| [0; 2].map(|_| uniform(&mut rng, [-a, a])))
            .collect(),
        capsules: Vec::new(),
    }
}

/// One furniture item that fits in the room and does not overlap the others, or `None`
/// after a few tries.
fn sample_furniture<R: rand::Rng>(
    rng: &mut R,
    room_m: [f64; 3],
    kinds: &[FurnitureKind],
    existing: &[Furniture],
) -> Option<Furniture> {
    let kind = kinds[rng.random_range(0..kinds.len())];
    let r = kind.size_range_m();
    // Never larger than the room minus a 0.6 m passage.
    let size_m = [
        uniform(rng, r[0]).min(room_m[0] - 0.6).min(room_m[1] - 0.6),
        uniform(rng, r[1]).min(room_m[1] - 0.6).min(room_m[0] - 0.6),
        uniform(rng, r[2]).min(room_m[2] - 0.1),
    ];
    if size_m.iter().any(|s| *s < 0.1) {
        return None;
    }
    for _ in 0..10 {
        let f = if kind.against_wall() {
            // Back (own -y side) against one of the four walls, facing into the room.
            let wall = rng.random_range(0..4u32);
            let gap = 0.02;
            let (hx, hy) = (size_m[0] / 2.0, size_m[1] / 2.0);
            let (center_m, yaw_rad) = match wall {
                0 => ([gap + hy, uniform(rng, [hx, room_m[1] - hx])], -FRAC_PI_2),
                1 => (
                    [room_m[0] - gap - hy, uniform(rng, [hx, room_m[1] - hx])],
                    FRAC_PI_2,
                ),
                2 => ([uniform(rng, [hx, room_m[0] - hx]), gap + hy], 0.0),
                _ => (
                    [uniform(rng, [hx, room_m[0] - hx]), room_m[1] - gap - hy],
                    PI,
                ),
            };
            Furniture {
                kind,
                center_m,
                size_m,
                yaw_rad,
            }
        } else {
            let yaw_rad =
                if rng.random::<bool>() { 0.0 } else { FRAC_PI_2 } + uniform(rng, [-0.2, 0.2]);
            let center_m = [
                uniform(rng, [0.0, room_m[0]]),
                uniform(rng, [0.0, room_m[1]]),
            ];
            Furniture {
                kind,
                center_m,
                size_m,
                yaw_rad,
            }
        };
        let fp = f.footprint();
        let inside = fp
            .corners()
            .iter()
            .all(|c| c[0] >= 0.0 && c[0] <= room_m[0] && c[1] >= 0.0 && c[1] <= room_m[1]);
        let apart = existing
            .iter()
            .all(|o| o.footprint().distance_to_rect_m(&fp) > 0.05);
        if inside && apart {
            return Some(f);
        }
    }
    None
}
