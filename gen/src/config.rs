//! The generator's config: every knob of a dataset, with the embedded defaults.
//!
//! `sneak-gen init` writes [`DEFAULT_TOML`], the commented default file; parsing it gives
//! exactly [`GenConfig::default()`] (tested). Unknown keys anywhere are errors that name the key.

use crate::dataset::RobotState;
use crate::error::{GenError, Result};
use crate::noise::{AmbientConfig, EgoConfig, PointSourcesConfig, PoweredConfig, RoomEventsConfig};
use crate::placement::PlacementConfig;
use crate::range::Span;
use serde::{Deserialize, Serialize};
use sneak_footsteps::Style;
use sneak_footsteps::WalkConfig;
use sneak_footsteps::sound::SynthConfig;
use sneak_format::{SampleFormat, Storage};
use sneak_scenes::SceneConfig;
use std::path::{Path, PathBuf};

/// The hand-commented part of the default config (everything the generator itself owns).
pub const DEFAULT_TOML: &str = include_str!("default.toml");

/// The full default config as `sneak-gen init` writes it: [`DEFAULT_TOML`] followed by the
/// `[scene]`, `[walk]` and `[sound]` tables of the upstream crates, with their defaults.
pub fn default_config_text() -> String {
    #[derive(Serialize)]
    struct Upstream<'a> {
        scene: &'a SceneConfig,
        walk: &'a WalkConfig,
        sound: &'a SynthConfig,
    }
    let d = GenConfig::default();
    let upstream = toml::to_string_pretty(&Upstream {
        scene: &d.scene,
        walk: &d.walk,
        sound: &d.sound,
    })
    .unwrap_or_else(|e| format!("# (cannot print the upstream defaults: {e})\n"));
    // The capsules are new and easy to misread: say what each key means, with its unit.
    let upstream = upstream.replacen(
        "[scene.capsules]\n",
        "# Real capsules, drawn per room and mic (sneak-scenes' capsule.rs): per octave band\n\
         # 125 Hz-8 kHz, p_b = p + spread + (1-p)*bass*2^-b - p*treble*2^(b-6), gain_b in dB.\n\
         # enabled: false = ideal capsules (the layout's pattern at every frequency, flat);\n\
         # bass_omni: share of the way to omni at 125 Hz (0-1, uniform range; halves per octave up);\n\
         # treble_narrow: share of the omni weight lost at 8 kHz (0-1; halves per octave down);\n\
         # pattern_spread: per-capsule omni-weight offset, uniform +-; response_db: per band, uniform +- dB.\n\
         [scene.capsules]\n",
        1,
    );
    let upstream = upstream.replacen(
        "in_stride = false\n",
        "# in_stride: true = walkers (all styles but `still`) are mid-stride at t = 0, the first footfall\n\
         # anywhere in the first step period; false = they start from standing, the first footfall one\n\
         # period (0.5-1.25 s) in (docs/realism.md: the takes' first second holds fewer steps).\n\
         in_stride = false\n",
        1,
    );
    format!(
        "{DEFAULT_TOML}\n# ---- The world (sneak-scenes) and the footstep sound (sneak-footsteps). ----\n\
         # Their keys are documented in those crates (cargo doc); values shown are the defaults.\n\n{upstream}"
    )
}

/// Largest accepted `rooms × minutes` of person recordings: 10⁵ minutes (≈ 1700 h, about
/// 27 TB of clips). Beyond it the plan itself (one entry per take) would exhaust memory: a
/// config with `minutes = 1e7` made [`crate::plan::plan`] run for minutes, `1e39` overflowed it.
pub const MAX_TOTAL_MINUTES: f64 = 1e5;

/// Sample rate of every file the generator writes (Hz): the recorded dataset's rate.
pub const FS_HZ: u32 = 44_100;

/// A whole dataset's description.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GenConfig {
    /// Master seed: every random draw derives from it.
    pub seed: u64,
    /// The date field of clip names (letters/digits/hyphens).
    pub date: String,
    /// Room names are `<room_prefix>-NN`.
    pub room_prefix: String,
    /// Number of rooms.
    pub rooms: usize,
    /// Minutes of person recordings per room, spread over styles × robot states.
    pub minutes: f64,
    /// Longest single take (s); longer spans are split into takes.
    pub max_take_s: f64,
    /// Empty-room clip time per room, as a fraction of the person time (on top of it).
    pub empty_fraction: f64,
    /// Length of each `emptycond` recording (s); the original code needs > 22 s.
    pub emptycond_s: f64,
    /// Participants per room (each with their own shoes and gait scale).
    pub participants_per_room: usize,
    /// Walking styles recorded.
    pub styles: Vec<Style>,
    /// Robot states recorded.
    pub robot_states: Vec<RobotState>,
    /// Speed of sound (m/s).
    pub c_m_s: f64,
    /// The recorder's resolution: every sample of every recording is rounded to this grid
    /// (`pcm16`: steps of 2^-15, saturating at full scale, as a 16-bit recorder delivers).
    pub sample_format: SampleFormat,
    /// How the audio is stored: `clips` (the Robot Kidnapper layout, float32 clip folders) or
    /// `compact` (one WAV per recording in `sample_format` plus a clip index).
    pub storage: Storage,
    /// Where the robot stands and where people walk relative to it.
    pub placement: PlacementConfig,
    /// Levels and character of everything that is not the person.
    pub noise: NoiseConfig,
    /// Optional folders of recordings that replace synthesis.
    pub sources: SourcesConfig,
    /// Room impulse responses.
    pub rir: RirConfig,
    /// Rooms, materials, furniture, robot motion and the mic layout (`sneak-scenes`).
    pub scene: SceneConfig,
    /// Footstep sound synthesis (`sneak-footsteps`).
    pub sound: SynthConfig,
    /// Gait and walking paths (`sneak-footsteps`).
    pub walk: WalkConfig,
}

/// How the footstep and self-noise RIRs are computed (see `sneak_sim::RirOptions`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RirConfig {
    /// RIR length as a multiple of the room's Sabine RT60.
    pub length_rt60: f64,
    /// Shortest RIR (s).
    pub min_length_s: f64,
    /// Longest RIR (s).
    pub max_length_s: f64,
    /// Exact images up to this time, then the diffuse tail (s).
    pub transition_s: f64,
    /// Fractional-delay kernel length (taps, odd).
    pub fd_taps: usize,
    /// Per-band air absorption.
    pub air_absorption: bool,
    /// Random-ISM displacement of image positions (m; 0 = off).
    pub random_ism_m: f64,
    /// Allen–Berkley 100 Hz high-pass on every RIR (removes the raw ISM's DC offset).
    pub high_pass: bool,
}

impl Default for RirConfig {
    fn default() -> Self {
        RirConfig {
            length_rt60: 1.0,
            min_length_s: 0.15,
            max_length_s: 1.2,
            transition_s: 0.05,
            fd_taps: 33,
            air_absorption: true,
            random_ism_m: 0.05,
            high_pass: true,
        }
    }
}

impl RirConfig {
    /// Checks the values; errors name the `rir.*` field.
    pub fn validate(&self) -> Result<()> {
        let check = |f: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(GenError::field(
                    format!("rir.{f}"),
                    v,
                    format!("must lie in [{lo}, {hi}]"),
                ))
            }
        };
        check("length_rt60", self.length_rt60, 0.1, 3.0)?;
        check("min_length_s", self.min_length_s, 0.01, 5.0)?;
        check("max_length_s", self.max_length_s, self.min_length_s, 5.0)?;
        check("transition_s", self.transition_s, 0.0, 5.0)?;
        check("random_ism_m", self.random_ism_m, 0.0, 0.5)?;
        if self.fd_taps < 3 || self.fd_taps > 1001 {
            return Err(GenError::field(
                "rir.fd_taps",
                self.fd_taps,
                "must lie in [3, 1001]",
            ));
        }
        Ok(())
    }
}

/// Levels of the noise the person is heard against.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseConfig {
    /// Person-to-noise ratio per style (dB): mean person power over the recording, averaged over
    /// mics, against the empty-room noise power. Drawn per recording.
    pub pnr_db: StyleSpans,
    /// Robot driving noise power re the empty-room noise when the robot drives (dB), per room.
    pub ego_db: Span,
    /// Powered-on robot noise (fans, electronics) re the empty-room noise (dB), per recording,
    /// static and dynamic alike.
    pub powered_db: Span,
    /// Uncorrelated mic self-noise re the empty-room noise (dB).
    pub sensor_db: f64,
    /// Synthesised empty-room noise (diffuse field).
    pub ambient: AmbientConfig,
    /// Synthesised robot driving noise.
    pub ego: EgoConfig,
    /// Synthesised powered-on robot noise.
    pub powered: PoweredConfig,
    /// Directional room noise sources (synthesised; a recorded `noise_dir` replaces them).
    pub sources: PointSourcesConfig,
    /// Transient room events that are not footsteps (doors, chairs, keyboards, knocks), per
    /// recording, in empty and person recordings alike; heard with recorded noise too.
    pub events: RoomEventsConfig,
}

/// One range per walking style (a style left out of a config file keeps its default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StyleSpans {
    /// Standing, shifting weight.
    pub still: Span,
    /// Sneaking.
    pub sneaky: Span,
    /// Normal walking.
    pub normal: Span,
    /// Loud walking.
    pub loud: Span,
}

impl Default for StyleSpans {
    /// The default person-to-noise ratios (dB).
    fn default() -> Self {
        StyleSpans {
            still: Span::new(-15.0, 0.0),
            sneaky: Span::new(-10.0, 5.0),
            normal: Span::new(-6.0, 9.0),
            loud: Span::new(0.0, 15.0),
        }
    }
}

impl StyleSpans {
    /// The range of `style`.
    pub fn get(&self, style: Style) -> Span {
        match style {
            Style::Still => self.still,
            Style::Sneaky => self.sneaky,
            Style::Normal => self.normal,
            Style::Loud => self.loud,
        }
    }
}

/// Recorded material that replaces synthesis when given (CLI flags override these).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SourcesConfig {
    /// Folder of multichannel empty-room WAVs (any rate; channel count = mics).
    pub noise_dir: Option<PathBuf>,
    /// Folder of multichannel robot-driving empty-room WAVs (e.g. the dataset's empty dynamic
    /// recordings), used as self-noise when the robot drives.
    pub self_noise_dir: Option<PathBuf>,
    /// Folder of mono footstep WAVs used instead of synthesis.
    pub footstep_dir: Option<PathBuf>,
}

impl Default for NoiseConfig {
    fn default() -> Self {
        NoiseConfig {
            pnr_db: StyleSpans::default(),
            ego_db: Span::new(-3.0, 6.0),
            powered_db: Span::new(2.0, 10.0),
            sensor_db: -40.0,
            ambient: AmbientConfig::default(),
            ego: EgoConfig::default(),
            powered: PoweredConfig::default(),
            sources: PointSourcesConfig::default(),
            events: RoomEventsConfig::default(),
        }
    }
}

impl Default for GenConfig {
    fn default() -> Self {
        GenConfig {
            seed: 1,
            date: "20240101".into(),
            room_prefix: "synth".into(),
            rooms: 4,
            minutes: 1.0,
            max_take_s: 2.5,
            empty_fraction: 0.5,
            emptycond_s: 25.0,
            participants_per_room: 2,
            styles: Style::ALL.to_vec(),
            robot_states: RobotState::ALL.to_vec(),
            c_m_s: sneak_sim::SPEED_OF_SOUND_M_S,
            sample_format: SampleFormat::Pcm16,
            storage: Storage::Clips,
            placement: PlacementConfig::default(),
            noise: NoiseConfig::default(),
            sources: SourcesConfig::default(),
            rir: RirConfig::default(),
            scene: SceneConfig::default(),
            sound: SynthConfig::default(),
            walk: WalkConfig::default(),
        }
    }
}

impl GenConfig {
    /// Parses a config file's text; `path` names it in errors (unknown keys and values out
    /// of range included: the message names the file, the field and the value).
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self> {
        let cfg: GenConfig = toml::from_str(text).map_err(|e| GenError::Config {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        cfg.validated(path)
    }

    /// `self` if every field is valid; a field's error names the file `path`.
    fn validated(self, path: &Path) -> Result<Self> {
        self.validate().map_err(|e| match e {
            GenError::Field { .. } => GenError::Config {
                path: path.to_path_buf(),
                reason: e.to_string(),
            },
            other => other,
        })?;
        Ok(self)
    }

    /// Reads and validates a config file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| GenError::io(path, e))?;
        Self::from_toml_str(&text, path)
    }

    /// [`GenConfig::from_toml_str`] over `base`: the keys the text sets replace `base`'s, table
    /// by table; every other key keeps `base`'s value (a preset plus a file's changes). Over
    /// [`GenConfig::default`] it is `from_toml_str`. The text alone is parsed first, so an
    /// unknown key or a wrong type is reported with its line, as there; the values are checked
    /// on the merged config.
    pub fn from_toml_str_over(text: &str, path: &Path, base: &GenConfig) -> Result<Self> {
        let config_error = |reason: String| GenError::Config {
            path: path.to_path_buf(),
            reason,
        };
        // Unknown keys and wrong types, with the line they are on (values are checked below,
        // on the merged config).
        toml::from_str::<GenConfig>(text).map_err(|e| config_error(e.to_string()))?;
        let file: toml::Table = toml::from_str(text).map_err(|e| config_error(e.to_string()))?;
        let mut merged =
            toml::Table::try_from(base).map_err(|e| config_error(format!("the preset: {e}")))?;
        overlay(&mut merged, file);
        let cfg: GenConfig = toml::Value::Table(merged)
            .try_into()
            .map_err(|e: toml::de::Error| config_error(e.to_string()))?;
        cfg.validated(path)
    }

    /// [`GenConfig::load`] over `base` ([`GenConfig::from_toml_str_over`]).
    pub fn load_over(path: &Path, base: &GenConfig) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| GenError::io(path, e))?;
        Self::from_toml_str_over(&text, path, base)
    }

    /// The name of room `i`: `<prefix>-NN`.
    pub fn room_name(&self, i: usize) -> String {
        format!("{}-{:02}", self.room_prefix, i)
    }

    /// Checks every field; errors name the field and value. The checks run in this order
    /// (the first failure is the one reported): the dataset's size and names, the parts'
    /// own settings, the noise levels, the placement, the noise sources.
    pub fn validate(&self) -> Result<()> {
        self.validate_dataset()?;
        self.validate_parts()?;
        self.validate_noise_levels()?;
        self.placement.validate()?;
        self.validate_noise_sources()
    }

    /// Names, room count, minutes, take length, empty share and participants.
    fn validate_dataset(&self) -> Result<()> {
        let check_name_field = |field: &str, value: &str| {
            sneak_format::check_name_field(value)
                .map_err(|e| GenError::field(field, format!("{value:?}"), e.why))
        };
        check_name_field("date", &self.date)?;
        check_name_field("room_prefix", &self.room_prefix)?;
        if self.rooms == 0 || self.rooms > 10_000 {
            return Err(GenError::field(
                "rooms",
                self.rooms,
                "must be between 1 and 10000",
            ));
        }
        if !(self.minutes.is_finite() && self.minutes >= 0.0) {
            return Err(GenError::field(
                "minutes",
                self.minutes,
                "must be >= 0 and finite",
            ));
        }
        let total = self.rooms as f64 * self.minutes;
        if total > MAX_TOTAL_MINUTES {
            return Err(GenError::field(
                "minutes",
                self.minutes,
                format!(
                    "rooms x minutes = {total:e} exceeds MAX_TOTAL_MINUTES = {MAX_TOTAL_MINUTES:e} \
                     (about 27 TB of clips; the plan alone would not fit in memory)"
                ),
            ));
        }
        positive("max_take_s", self.max_take_s)?;
        if self.max_take_s < 2.0 {
            return Err(GenError::field(
                "max_take_s",
                self.max_take_s,
                "must be at least 2 s",
            ));
        }
        if !(0.0..=10.0).contains(&self.empty_fraction) {
            return Err(GenError::field(
                "empty_fraction",
                self.empty_fraction,
                "must lie in [0, 10]",
            ));
        }
        if !(self.emptycond_s >= 23.0 && self.emptycond_s <= 600.0) {
            return Err(GenError::field(
                "emptycond_s",
                self.emptycond_s,
                "must lie in [23, 600] s (the original code reads 1-s chunks past 20 s)",
            ));
        }
        if self.participants_per_room == 0 || self.participants_per_room > 99 {
            return Err(GenError::field(
                "participants_per_room",
                self.participants_per_room,
                "must be between 1 and 99",
            ));
        }
        if self.robot_states.is_empty() {
            return Err(GenError::field(
                "robot_states",
                "[]",
                "must list static and/or dynamic",
            ));
        }
        Ok(())
    }

    /// The room impulse responses, scenes, sounds, walks and the speed of sound.
    fn validate_parts(&self) -> Result<()> {
        self.rir.validate()?;
        // Each section's own error names its key (the typed error is kept, not its message).
        self.scene.validate()?;
        self.sound.validate()?;
        self.walk.validate()?;
        positive("c_m_s", self.c_m_s)?;
        if !(sneak_sim::MIN_C_M_S..=sneak_sim::MAX_C_M_S).contains(&self.c_m_s) {
            return Err(GenError::field(
                "c_m_s",
                self.c_m_s,
                "must lie in 1..=1e5 m/s (sneak_sim::MIN_C_M_S..=MAX_C_M_S)",
            ));
        }
        Ok(())
    }

    /// The person-to-noise ratio per style and the ego and powered noise levels, dB.
    fn validate_noise_levels(&self) -> Result<()> {
        for style in Style::ALL {
            self.noise.pnr_db.get(style).validate_within(
                &format!("noise.pnr_db.{style}"),
                -60.0,
                60.0,
            )?;
        }
        self.noise
            .ego_db
            .validate_within("noise.ego_db", -60.0, 60.0)?;
        self.noise
            .powered_db
            .validate_within("noise.powered_db", -60.0, 60.0)?;
        Ok(())
    }

    /// The sensor noise floor and each noise source's settings.
    fn validate_noise_sources(&self) -> Result<()> {
        if !(-200.0..=0.0).contains(&self.noise.sensor_db) {
            return Err(GenError::field(
                "noise.sensor_db",
                self.noise.sensor_db,
                "must lie in [-200, 0] dB",
            ));
        }
        self.noise.ambient.validate("noise.ambient")?;
        self.noise.ego.validate("noise.ego")?;
        self.noise.powered.validate("noise.powered")?;
        self.noise.sources.validate("noise.sources")?;
        self.noise.events.validate("noise.events")?;
        Ok(())
    }
}

/// `Ok` when `v` is positive and finite, else an error naming `field`.
fn positive(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(GenError::field(field, v, "must be positive and finite"))
    }
}

/// Puts `over`'s keys into `base`: tables merge key by key, any other value replaces.
fn overlay(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => overlay(b, o),
            (_, value) => {
                base.insert(key, value);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_over_a_preset_changes_only_its_keys() {
        let pretrain = crate::preset::Preset::Pretrain.config();
        let text = "rooms = 3\n[placement]\ndistance_median_m = 3.0\n";
        let path = Path::new("over.toml");
        let cfg = GenConfig::from_toml_str_over(text, path, &pretrain).unwrap();
        assert_eq!((cfg.rooms, cfg.placement.distance_median_m), (3, 3.0));
        // Everything else is the preset's, other keys of the same table included.
        let mut expected = pretrain.clone();
        expected.rooms = 3;
        expected.placement.distance_median_m = 3.0;
        assert_eq!(cfg, expected);
        assert_ne!(cfg.noise, GenConfig::default().noise);
        // Over the default it is the plain parse.
        let plain = GenConfig::from_toml_str(text, path).unwrap();
        let over = GenConfig::from_toml_str_over(text, path, &GenConfig::default()).unwrap();
        assert_eq!(over, plain);
        // Unknown keys and bad values are named with the file.
        for (bad, what) in [("romos = 3\n", "romos"), ("rooms = 0\n", "rooms")] {
            let e = GenConfig::from_toml_str_over(bad, path, &pretrain)
                .unwrap_err()
                .to_string();
            assert!(e.contains("over.toml") && e.contains(what), "{e}");
        }
    }

    #[test]
    fn the_embedded_file_is_the_default() {
        let parsed = GenConfig::from_toml_str(DEFAULT_TOML, Path::new("default.toml")).unwrap();
        assert_eq!(parsed, GenConfig::default());
        let full =
            GenConfig::from_toml_str(&default_config_text(), Path::new("init.toml")).unwrap();
        assert_eq!(full, GenConfig::default());
    }

    /// The realism factors of issue 24 are in `sneak-gen init`'s file, each key with its unit.
    #[test]
    fn init_explains_the_room_events_and_the_capsules() {
        let text = default_config_text();
        let line = |key: &str| {
            text.lines()
                .find(|l| l.starts_with(key))
                .unwrap_or_else(|| panic!("no {key} in init's file"))
                .to_string()
        };
        assert!(line("rate_per_min").contains("per minute"));
        assert!(line("level_db = [-5.0").contains("(dB)"));
        let at = text.find("[scene.capsules]").expect("the capsules' table");
        let comment = &text[..at];
        for key in [
            "enabled",
            "bass_omni",
            "treble_narrow",
            "pattern_spread",
            "response_db",
        ] {
            assert!(
                comment.contains(&format!("# {key}:")) || comment.contains(&format!("; {key}:")),
                "{key}"
            );
        }
        assert!(comment.contains("dB") && comment.contains("125 Hz"));
    }

    /// Found by sneak-fuzz (config target, seeds 2 and 3): `minutes = 1e39` passed
    /// validation and `plan()` panicked with "capacity overflow"; `minutes = 1e7` made it run
    /// (and allocate) for minutes.
    #[test]
    fn a_plan_too_large_for_memory_is_refused_naming_minutes() {
        for minutes in [1e39, 1e7, f64::MAX] {
            let cfg = GenConfig {
                minutes,
                ..GenConfig::default()
            };
            let e = cfg.validate().unwrap_err().to_string();
            assert!(
                e.contains("minutes") && e.contains("MAX_TOTAL_MINUTES"),
                "{e}"
            );
        }
        let cfg = GenConfig {
            rooms: 10_000,
            minutes: 10.0,
            ..GenConfig::default()
        };
        cfg.validate().unwrap();
        let cfg = GenConfig {
            rooms: 10_000,
            minutes: 10.5,
            ..GenConfig::default()
        };
        assert!(cfg.validate().is_err());
    }

    #[test]
    fn unknown_keys_and_bad_values_are_named() {
        let err = GenConfig::from_toml_str("romos = 3\n", Path::new("my.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("my.toml") && err.contains("romos"), "{err}");
        let err = GenConfig::from_toml_str("[noise]\nsensr_db = 1\n", Path::new("my.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("sensr_db"), "{err}");
        let err = GenConfig::from_toml_str("room_prefix = \"a_b\"\n", Path::new("x.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("room_prefix") && err.contains("a_b"), "{err}");
        let err = GenConfig::from_toml_str(
            "[noise.pnr_db]\nstill=[0.0,1.0]\nsneaky=[5.0,1.0]\nnormal=[0.0,1.0]\nloud=[0.0,1.0]\n",
            Path::new("x.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("noise.pnr_db.sneaky"), "{err}");
        for (text, field, value) in [
            (
                "[placement]\ndistance_median_m = 0.0\n",
                "placement.distance_median_m",
                "0",
            ),
            (
                "[placement]\naround_step_deg = [90.0, 200.0]\n",
                "placement.around_step_deg",
                "200",
            ),
            (
                "[noise]\npowered_db = [5.0, -5.0]\n",
                "noise.powered_db",
                "[5, -5]",
            ),
            (
                "[noise.sources]\ncount = [2, 9]\n",
                "noise.sources.count",
                "[2, 9]",
            ),
            (
                "[noise.powered]\nfan_hz = [10.0, 300.0]\n",
                "noise.powered.fan_hz",
                "10",
            ),
        ] {
            let err = GenConfig::from_toml_str(text, Path::new("cal.toml"))
                .unwrap_err()
                .to_string();
            assert!(
                err.contains("cal.toml") && err.contains(field) && err.contains(value),
                "{err}"
            );
        }
        let err =
            GenConfig::from_toml_str("[placement]\nrobot_pose = \"take\"\n", Path::new("p.toml"))
                .unwrap_err()
                .to_string();
        assert!(err.contains("p.toml") && err.contains("take"), "{err}");
    }
}
