//! Mic layouts: where each mic sits on the robot, its polar pattern and where it looks.
//!
//! A layout is a small TOML file (see `scenes/layouts/*.toml`, which are also the built-in
//! presets). Positions are in the robot frame (x forward, y left, z up, metres); the look
//! direction is an azimuth counter-clockwise from the robot's forward axis and an elevation
//! above the horizontal, both in degrees because people write layouts by hand.

use crate::capsule::CapsuleResponse;
use crate::error::{Result, SceneError, check_range};
use crate::robot::{RobotPose, StretchGeometry};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Lowest accepted mic height (m above the floor). Footstep sources sound 1 cm above the
/// floor and `sneak_sim` refuses a source closer than 1 cm to a mic
/// (`sneak_sim::MIN_SOURCE_MIC_DISTANCE_M`): from 3 cm up no step can land on a mic.
pub const MIN_MIC_HEIGHT_M: f64 = 0.03;

/// First-order polar pattern of a mic, as in `sneak_sim::Directivity`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Pattern {
    /// Equal sensitivity in every direction.
    Omni,
    /// Between omni and cardioid.
    Subcardioid,
    /// Null at the back (the Robot Kidnapper rig's RØDE NT2-A setting).
    Cardioid,
    /// Narrower than cardioid, small rear lobe.
    Supercardioid,
    /// Narrower still, larger rear lobe.
    Hypercardioid,
    /// Figure of eight (bidirectional).
    Figure8,
}

impl Pattern {
    /// The omni weight `p` of the pattern `p + (1 − p)·cos θ` (1 omni … 0 figure-8).
    pub fn omni_weight(self) -> f64 {
        self.to_sim().p
    }

    /// Lowercase name as written in layout files.
    pub fn name(self) -> &'static str {
        match self {
            Pattern::Omni => "omni",
            Pattern::Subcardioid => "subcardioid",
            Pattern::Cardioid => "cardioid",
            Pattern::Supercardioid => "supercardioid",
            Pattern::Hypercardioid => "hypercardioid",
            Pattern::Figure8 => "figure8",
        }
    }
}

/// One mic of a layout, in the robot frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MicSpec {
    /// Position in the robot frame (x forward, y left, z up), metres.
    pub position_m: [f64; 3],
    /// Polar pattern.
    pub pattern: Pattern,
    /// Look direction: azimuth counter-clockwise from the robot's forward axis, degrees.
    pub look_azimuth_deg: f64,
    /// Look direction: elevation above the horizontal plane, degrees (default 0).
    #[serde(default)]
    pub look_elevation_deg: f64,
}

/// A mic placed in the world at some robot pose: everything `sneak_sim::Mic` needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldMic {
    /// World position, metres.
    pub position_m: [f64; 3],
    /// Polar pattern.
    pub pattern: Pattern,
    /// Look azimuth from world +x toward +y, radians.
    pub azimuth_rad: f64,
    /// Look elevation above the horizontal, radians.
    pub elevation_rad: f64,
    /// Linear amplitude gain (from the per-mic dB jitter).
    pub gain: f64,
    /// The capsule's per-band pattern and response, when real capsules are drawn.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bands: Option<CapsuleResponse>,
}

/// Per-mic deviations from the nominal layout, drawn once per scene.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MicPerturbation {
    /// Gain offset per mic, dB (missing entries mean 0 dB).
    pub gains_db: Vec<f64>,
    /// Position offset per mic in the robot frame, metres (missing entries mean none).
    pub position_jitter_m: Vec<[f64; 3]>,
    /// Look-direction offset per mic (azimuth, elevation), radians.
    pub look_jitter_rad: Vec<[f64; 2]>,
    /// Per mic, its real capsule (`SceneConfig::capsules`; empty: ideal capsules).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub capsules: Vec<CapsuleResponse>,
}

/// A named set of mics on the robot, in channel order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MicLayout {
    /// Short name (`stretch4`, …).
    pub name: String,
    /// One-line human description.
    #[serde(default)]
    pub description: String,
    /// The mics, in output channel order.
    pub mics: Vec<MicSpec>,
}

/// The built-in presets: (name, TOML text). The text is the file under `scenes/layouts/`.
pub const PRESETS: [(&str, &str); 6] = [
    ("stretch4", include_str!("../layouts/stretch4.toml")),
    ("front2", include_str!("../layouts/front2.toml")),
    ("mono", include_str!("../layouts/mono.toml")),
    ("tetra4", include_str!("../layouts/tetra4.toml")),
    ("line4", include_str!("../layouts/line4.toml")),
    ("circle8", include_str!("../layouts/circle8.toml")),
];

/// The default layout's name.
pub const DEFAULT_LAYOUT: &str = "stretch4";

impl MicLayout {
    /// Names of the built-in presets, default first.
    pub fn preset_names() -> Vec<&'static str> {
        PRESETS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in preset.
    pub fn preset_toml(name: &str) -> Option<&'static str> {
        PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// A built-in preset, parsed and validated against [`StretchGeometry::RE1`].
    pub fn preset(name: &str) -> Result<MicLayout> {
        let text = MicLayout::preset_toml(name).ok_or_else(|| SceneError::UnknownLayout {
            name: name.to_string(),
            presets: MicLayout::preset_names().join(", "),
        })?;
        MicLayout::from_toml_str(text, &format!("preset {name}"), &StretchGeometry::RE1)
    }

    /// Parses and validates a layout from TOML; `source_name` is used in error messages.
    pub fn from_toml_str(
        text: &str,
        source_name: &str,
        robot: &StretchGeometry,
    ) -> Result<MicLayout> {
        let layout: MicLayout = toml::from_str(text).map_err(|e| SceneError::Parse {
            what: "mic layout",
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        layout.validate(source_name, robot)?;
        Ok(layout)
    }

    /// Reads, parses and validates a layout file.
    pub fn from_file(path: &Path, robot: &StretchGeometry) -> Result<MicLayout> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::ReadLayout {
            path: path.to_path_buf(),
            source,
        })?;
        MicLayout::from_toml_str(&text, &path.display().to_string(), robot)
    }

    /// A preset by name, or else a layout file by path (a user file replaces any preset).
    pub fn load(name_or_path: &str, robot: &StretchGeometry) -> Result<MicLayout> {
        let path = Path::new(name_or_path);
        if path.is_file() {
            return MicLayout::from_file(path, robot);
        }
        match MicLayout::preset_toml(name_or_path) {
            Some(text) => MicLayout::from_toml_str(text, &format!("preset {name_or_path}"), robot),
            None => Err(SceneError::UnknownLayout {
                name: name_or_path.to_string(),
                presets: MicLayout::preset_names().join(", "),
            }),
        }
    }

    /// The layout as TOML.
    pub fn to_toml_string(&self) -> Result<String> {
        toml::to_string_pretty(self).map_err(|e| SceneError::Serialise {
            what: "mic layout",
            message: e.to_string(),
        })
    }

    /// Checks every number, that no mic lies inside the robot's body, and that no mic is
    /// low enough for a footstep to land on it (see [`MIN_MIC_HEIGHT_M`]).
    pub fn validate(&self, source_name: &str, robot: &StretchGeometry) -> Result<()> {
        if self.mics.is_empty() {
            return Err(SceneError::EmptyLayout {
                source_name: source_name.to_string(),
            });
        }
        for (index, mic) in self.mics.iter().enumerate() {
            let ctx = format!("mic layout {source_name}, mic {index}");
            for v in mic.position_m {
                check_range(
                    &ctx,
                    "position_m",
                    v,
                    -2.0,
                    3.0,
                    "finite, within 2 m of the robot",
                )?;
            }
            check_range(
                &ctx,
                "position_m[2]",
                mic.position_m[2],
                MIN_MIC_HEIGHT_M,
                3.0,
                "0.03..3 m above floor (footsteps sound 1 cm above it)",
            )?;
            check_range(
                &ctx,
                "look_azimuth_deg",
                mic.look_azimuth_deg,
                -360.0,
                360.0,
                "-360..360",
            )?;
            check_range(
                &ctx,
                "look_elevation_deg",
                mic.look_elevation_deg,
                -90.0,
                90.0,
                "-90..90",
            )?;
            if let Some(part) = robot.part_containing(mic.position_m) {
                return Err(SceneError::MicInsideRobot {
                    source_name: source_name.to_string(),
                    index,
                    position_m: mic.position_m,
                    part,
                });
            }
        }
        Ok(())
    }

    /// Number of mics (output channels).
    pub fn len(&self) -> usize {
        self.mics.len()
    }

    /// Whether the layout has no mics (never true for a validated layout).
    pub fn is_empty(&self) -> bool {
        self.mics.is_empty()
    }

    /// Every mic placed in the world for the robot at `pose`, with the scene's per-mic
    /// gain, position and look jitter applied. The look direction turns with the robot.
    pub fn world_mics(&self, pose: RobotPose, jitter: &MicPerturbation) -> Vec<WorldMic> {
        self.mics
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let dp = jitter.position_jitter_m.get(i).copied().unwrap_or([0.0; 3]);
                let dl = jitter.look_jitter_rad.get(i).copied().unwrap_or([0.0; 2]);
                let g_db = jitter.gains_db.get(i).copied().unwrap_or(0.0);
                let p = [
                    m.position_m[0] + dp[0],
                    m.position_m[1] + dp[1],
                    m.position_m[2] + dp[2],
                ];
                WorldMic {
                    position_m: pose.to_world(p),
                    pattern: m.pattern,
                    azimuth_rad: pose.yaw_rad + m.look_azimuth_deg.to_radians() + dl[0],
                    elevation_rad: m.look_elevation_deg.to_radians() + dl[1],
                    gain: 10f64.powf(g_db / 20.0),
                    bands: jitter.capsules.get(i).copied(),
                }
            })
            .collect()
    }
}

impl Default for MicLayout {
    fn default() -> Self {
        // The preset is compiled in and covered by tests, so it always parses.
        MicLayout::preset(DEFAULT_LAYOUT).unwrap_or(MicLayout {
            name: DEFAULT_LAYOUT.into(),
            description: String::new(),
            mics: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_parse_validate_and_round_trip() {
        for name in MicLayout::preset_names() {
            let l = MicLayout::preset(name).unwrap();
            assert_eq!(l.name, name);
            let back =
                MicLayout::from_toml_str(&l.to_toml_string().unwrap(), "rt", &StretchGeometry::RE1)
                    .unwrap();
            assert_eq!(back, l);
        }
        assert_eq!(MicLayout::preset("stretch4").unwrap().len(), 4);
        assert_eq!(MicLayout::preset("circle8").unwrap().len(), 8);
        assert_eq!(MicLayout::preset("mono").unwrap().len(), 1);
    }

    #[test]
    fn a_mic_where_a_footstep_could_land_is_refused() {
        // 1 m in front of the robot, 1 cm above the floor: a foot could step on it.
        let text = "name = \"floor\"\n[[mics]]\nposition_m = [1.0, 0.0, 0.01]\npattern = \"omni\"\nlook_azimuth_deg = 0.0\n";
        let e = MicLayout::from_toml_str(text, "floor.toml", &StretchGeometry::RE1).unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("floor.toml") && msg.contains("position_m[2]") && msg.contains("0.01"),
            "{msg}"
        );
    }

    #[test]
    fn mic_inside_robot_is_a_typed_error() {
        let text = "name = \"bad\"\n[[mics]]\nposition_m = [0.3, 0.0, 1.0]\npattern = \"omni\"\nlook_azimuth_deg = 0.0\n\
                    [[mics]]\nposition_m = [0.0, 0.0, 0.1]\npattern = \"cardioid\"\nlook_azimuth_deg = 0.0\n";
        match MicLayout::from_toml_str(text, "bad.toml", &StretchGeometry::RE1) {
            Err(SceneError::MicInsideRobot {
                index: 1,
                part: "base",
                source_name,
                ..
            }) => {
                assert_eq!(source_name, "bad.toml")
            }
            other => panic!("{other:?}"),
        }
        let unknown_field = "name = \"x\"\n[[mics]]\nposition_m = [0.3, 0.0, 1.0]\npattern = \"omni\"\nlook_azimuth_deg = 0.0\ngain = 2\n";
        assert!(matches!(
            MicLayout::from_toml_str(unknown_field, "x.toml", &StretchGeometry::RE1),
            Err(SceneError::Parse { .. })
        ));
        assert!(matches!(
            MicLayout::load("no-such-layout", &StretchGeometry::RE1),
            Err(SceneError::UnknownLayout { .. })
        ));
    }

    #[test]
    fn world_mics_follow_the_robot() {
        let l = MicLayout::preset("stretch4").unwrap();
        let pose = RobotPose {
            x_m: 2.0,
            y_m: 1.0,
            yaw_rad: std::f64::consts::FRAC_PI_2,
        };
        let w = l.world_mics(pose, &MicPerturbation::default());
        // Front-left mic (0.12, 0.12) turns to (-0.12, 0.12) around (2, 1).
        assert!(
            (w[0].position_m[0] - 1.88).abs() < 1e-12 && (w[0].position_m[1] - 1.12).abs() < 1e-12
        );
        assert!(
            (w[0].azimuth_rad - (std::f64::consts::FRAC_PI_2 + std::f64::consts::FRAC_PI_4)).abs()
                < 1e-12
        );
        assert_eq!(w[0].gain, 1.0);
    }
}
