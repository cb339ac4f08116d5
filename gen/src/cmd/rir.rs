//! `sneak-gen rir`: one RIR set from a TOML case file, written as a float32 WAV.
//!
//! The case file is parsed here (sneak-sim stays free of file formats and CLI); unknown keys
//! are an error, and every error names the file and the key.

use anyhow::{Context, Result, bail};
use serde::Deserialize;
use sneak_sim::RirCost;
use sneak_sim::prelude::*;
use sneak_sim::rt60;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `sneak-gen rir`.
#[derive(clap::Args, Debug)]
#[command(
    about = "Compute one RIR set from a case file and write it as a WAV (one channel per mic)",
    long_about = "Compute the room impulse responses from one source to every mic of a TOML case \
file (shoebox room, absorption, mics, options), write them as a 32-bit float WAV with one channel \
per mic at the case's sample rate, and print per mic the direct-path delay, T20/T30 and energy.\n\n\
Example case: sim/examples/anchor.toml (the reference 6 x 5 x 3 m room, four outward cardioids)."
)]
pub struct Args {
    /// Case file (TOML): room, source, [[mic]] and options.
    #[arg(
        short,
        long,
        value_name = "CASE.toml",
        long_help = "Case file (TOML). Top-level keys: fs (Hz, default 44100), c (m/s, default 343), \
length_s (default 0.5), max_order (-1 = limited by length only), convention \
(\"rir-generator\" | \"pyroomacoustics\"), hpf (\"none\" | \"allen-berkley\"), fd_taps (default 81), \
air_absorption (bool), work_budget (estimated work units allowed, default 5e11: a few minutes), [random_ism] {max_displacement_m, seed}, [hybrid] {transition_s, seed}. \
Tables: [room] {size = [Lx, Ly, Lz], absorption = one α | six α (walls x0 x1 y0 y1 floor ceiling) | \
six 7-band vectors | one 7-band vector; or rt60 = T (Sabine)}, [source] {position, optional pattern/p \
+ look = [x, y, z]}, [[mic]] {position, pattern = omni|subcardioid|cardioid|supercardioid|\
hypercardioid|figure8 or p = 0..1, azimuth_deg, elevation_deg, gain}, [[occluder]] {center, \
half_extents, yaw_deg, transmission = τ or 7 bands}. Unknown keys are an error."
    )]
    pub config: PathBuf,

    /// Output WAV (float32, one channel per mic).
    #[arg(
        short,
        long,
        value_name = "OUT.wav",
        long_help = "Output WAV: 32-bit float, one channel per mic in the order of [[mic]], at the \
case's fs (must be a whole number of Hz). Written to a temporary name, then renamed, so a failed \
run never leaves a partial file."
    )]
    pub out: PathBuf,

    /// Compute the set N times and print the median time per set.
    #[arg(
        short = 'n',
        long,
        value_name = "N",
        default_value_t = 0,
        long_help = "Benchmark: compute the RIR set N more times (after the first), reusing one \
workspace, and print the median and minimum wall time per set in ms. Threads: RAYON_NUM_THREADS."
    )]
    pub repeat: usize,
}

/// Runs the subcommand.
pub fn run(args: Args) -> Result<()> {
    let case = Case::load(&args.config)?;
    let (room, source, mics, opts) = case
        .build()
        .with_context(|| format!("in {}", args.config.display()))?;
    let cost = RirCost::estimate(&room, &source, &mics, &opts);
    println!(
        "estimate: <= {:.3e} images x {} mics x {} taps x {} lane(s), {} samples: {:.2e} work units \
         (budget {:.1e}), {:.0} MB",
        cost.images,
        mics.len(),
        cost.fd_taps,
        cost.lanes,
        cost.samples,
        cost.work,
        opts.work_budget,
        cost.memory_bytes / 1e6
    );
    let mut ws = RirWorkspace::new();
    let mut set = RirSet {
        fs_hz: opts.fs_hz,
        rirs: Vec::new(),
    };
    let bar = progress(cost.work, "computing the RIR set", None);
    let r = compute_rir_into(&mut ws, &room, &source, &mics, &opts, &mut set);
    bar.finish_and_clear();
    r.with_context(|| format!("in {}", args.config.display()))?;
    write_wav(&args.out, &set)?;
    println!(
        "wrote {} ({} mics, {} samples at {} Hz)",
        args.out.display(),
        set.n_channels(),
        set.len(),
        opts.fs_hz
    );
    for (m, rir) in set.rirs.iter().enumerate() {
        let d = rt60::measure(&rir.samples, rir.fs_hz);
        println!(
            "mic {m}: direct path {:.3} samples ({:.3} ms), T20 {:.3} s, T30 {:.3} s, energy {:.4e}",
            rir.direct_delay_samples,
            rir.direct_delay_samples / rir.fs_hz * 1e3,
            d.t20_s,
            d.t30_s,
            rir.energy()
        );
    }
    if args.repeat > 0 {
        let bar = progress(cost.work * args.repeat as f64, "timing", Some(args.repeat));
        let mut t: Vec<f64> = (0..args.repeat)
            .map(|_| {
                bar.inc(1);
                let s = Instant::now();
                // Same inputs as the first run, which succeeded.
                let r = compute_rir_into(&mut ws, &room, &source, &mics, &opts, &mut set);
                debug_assert!(r.is_ok());
                s.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        bar.finish_and_clear();
        t.sort_by(f64::total_cmp);
        println!(
            "{} runs, {} thread(s): median {:.2} ms per {}-mic set, min {:.2} ms",
            args.repeat,
            rayon::current_num_threads(),
            t[t.len() / 2],
            mics.len(),
            t[0]
        );
    }
    Ok(())
}

/// Work units above which a run shows progress (≈ 1 s on one core).
const SHOW_PROGRESS_WORK: f64 = 2.0e9;

/// A progress indicator on stderr for long cases (hidden for short ones and off a
/// terminal): a spinner, or a bar over `steps`.
fn progress(work: f64, what: &'static str, steps: Option<usize>) -> indicatif::ProgressBar {
    if work < SHOW_PROGRESS_WORK || !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return indicatif::ProgressBar::hidden();
    }
    let (bar, template) = match steps {
        Some(n) => (
            indicatif::ProgressBar::new(n as u64),
            "{msg} [{bar:30}] {pos}/{len} {elapsed_precise}",
        ),
        None => (
            indicatif::ProgressBar::new_spinner(),
            "{spinner} {msg} {elapsed_precise}",
        ),
    };
    let bar = bar.with_message(what);
    if let Ok(style) = indicatif::ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// Writes the RIRs as a 32-bit float WAV, one channel per mic, atomically (sneak-format).
fn write_wav(path: &Path, set: &RirSet) -> Result<()> {
    if set.fs_hz.fract() != 0.0 || set.fs_hz < 1.0 || set.fs_hz > u32::MAX as f64 {
        bail!("fs = {} Hz: a WAV needs a whole number of Hz", set.fs_hz);
    }
    let channels: Vec<Vec<f32>> = set.rirs.iter().map(|r| r.samples.clone()).collect();
    let bytes = sneak_format::wav::wav_bytes_f32(&channels, set.fs_hz as u32)?;
    sneak_format::write_atomic(path, &bytes)?;
    Ok(())
}

/// The case file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    #[serde(default = "default_fs")]
    fs: f64,
    #[serde(default = "default_c")]
    c: f64,
    #[serde(default = "default_length")]
    length_s: f64,
    #[serde(default = "default_order")]
    max_order: i64,
    #[serde(default)]
    convention: ConventionName,
    #[serde(default)]
    hpf: HpfName,
    #[serde(default = "default_taps")]
    fd_taps: usize,
    #[serde(default)]
    air_absorption: bool,
    #[serde(default)]
    frequency_dependent: bool,
    #[serde(default = "default_budget")]
    work_budget: f64,
    random_ism: Option<RandomIsmCase>,
    hybrid: Option<HybridCase>,
    room: RoomCase,
    source: SourceCase,
    mic: Vec<MicCase>,
    #[serde(default)]
    occluder: Vec<OccluderCase>,
}

fn default_fs() -> f64 {
    44100.0
}
fn default_c() -> f64 {
    SPEED_OF_SOUND_M_S
}
fn default_length() -> f64 {
    0.5
}
fn default_order() -> i64 {
    -1
}
fn default_budget() -> f64 {
    sneak_sim::DEFAULT_WORK_BUDGET
}
fn default_taps() -> usize {
    81
}
fn one() -> f64 {
    1.0
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum ConventionName {
    #[default]
    RirGenerator,
    Pyroomacoustics,
}

#[derive(Debug, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
enum HpfName {
    #[default]
    None,
    AllenBerkley,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RandomIsmCase {
    max_displacement_m: f64,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HybridCase {
    transition_s: f64,
    #[serde(default)]
    seed: u64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RoomCase {
    size: [f64; 3],
    absorption: Option<AbsorptionCase>,
    rt60: Option<f64>,
}

/// One α, six per-wall α, one 7-band vector for all walls, or six 7-band vectors.
// Parsed once per case file and converted at once: the size of the largest variant is moot.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum AbsorptionCase {
    Scalar(f64),
    Walls([f64; 6]),
    Bands([f64; 7]),
    WallBands([[f64; 7]; 6]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SourceCase {
    position: [f64; 3],
    pattern: Option<String>,
    p: Option<f64>,
    look: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MicCase {
    position: [f64; 3],
    pattern: Option<String>,
    p: Option<f64>,
    #[serde(default)]
    azimuth_deg: f64,
    #[serde(default)]
    elevation_deg: f64,
    #[serde(default = "one")]
    gain: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OccluderCase {
    center: [f64; 3],
    half_extents: [f64; 3],
    #[serde(default)]
    yaw_deg: f64,
    transmission: TransmissionCase,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum TransmissionCase {
    Scalar(f64),
    Bands([f64; 7]),
}

fn pattern(key: &str, name: Option<&str>, p: Option<f64>) -> Result<Directivity> {
    Ok(match (name, p) {
        (Some(_), Some(_)) => bail!("{key}: give either `pattern` or `p`, not both"),
        (None, Some(p)) => Directivity { p },
        (None, None) => Directivity::OMNI,
        (Some(n), None) => match Directivity::from_name(n) {
            Some(d) => d,
            None => {
                let names: Vec<&str> = Directivity::NAMED.iter().map(|(n, _)| *n).collect();
                bail!(
                    "{key}.pattern = {n:?}: expected one of {}",
                    names.join(", ")
                )
            }
        },
    })
}

impl Case {
    fn load(path: &Path) -> Result<Case> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Case::parse(&text).with_context(|| format!("in {}", path.display()))
    }

    fn parse(text: &str) -> Result<Case> {
        Ok(toml::from_str(text)?)
    }

    fn build(&self) -> Result<(Room, Source, Vec<Mic>, RirOptions)> {
        let walls = match (&self.room.absorption, self.room.rt60) {
            (Some(_), Some(_)) => bail!("room: give either `absorption` or `rt60`, not both"),
            (None, None) => bail!("room: missing `absorption` or `rt60`"),
            (None, Some(t)) => {
                [Absorption::Scalar(
                    rt60::absorption_for_rt60_sabine(self.room.size, t, self.c)
                        .context("room.rt60")?,
                ); 6]
            }
            (Some(AbsorptionCase::Scalar(a)), None) => [Absorption::Scalar(*a); 6],
            (Some(AbsorptionCase::Walls(a)), None) => a.map(Absorption::Scalar),
            (Some(AbsorptionCase::Bands(b)), None) => [Absorption::Bands(Bands(*b)); 6],
            (Some(AbsorptionCase::WallBands(b)), None) => b.map(|w| Absorption::Bands(Bands(w))),
        };
        let occluders = self
            .occluder
            .iter()
            .map(|o| {
                let t = match o.transmission {
                    TransmissionCase::Scalar(t) => Bands::splat(t),
                    TransmissionCase::Bands(b) => Bands(b),
                };
                Occluder::cuboid(o.center, o.half_extents, o.yaw_deg.to_radians(), t)
            })
            .collect();
        let room = Room {
            size_m: self.room.size,
            walls,
            occluders,
        };
        let source = Source {
            position_m: self.source.position,
            directivity: match (&self.source.pattern, self.source.p, self.source.look) {
                (None, None, None) => None,
                (_, _, None) => bail!("source: a directive source needs `look = [x, y, z]`"),
                (n, p, Some(look)) => Some((pattern("source", n.as_deref(), p)?, look)),
            },
        };
        let mics = self
            .mic
            .iter()
            .enumerate()
            .map(|(i, m)| {
                Ok(Mic {
                    position_m: m.position,
                    directivity: pattern(&format!("mic[{i}]"), m.pattern.as_deref(), m.p)?,
                    azimuth_rad: m.azimuth_deg.to_radians(),
                    elevation_rad: m.elevation_deg.to_radians(),
                    gain: m.gain,
                    bands: None,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        if mics.is_empty() {
            bail!("no [[mic]]: at least one mic is needed");
        }
        let max_order = match self.max_order {
            -1 => None,
            o if o >= 0 && o <= u32::MAX as i64 => Some(o as u32),
            o => bail!("max_order = {o}: expected -1 or a non-negative order"),
        };
        let opts = RirOptions {
            fs_hz: self.fs,
            c_m_s: self.c,
            length_s: self.length_s,
            max_order,
            convention: match self.convention {
                ConventionName::RirGenerator => Convention::RirGenerator,
                ConventionName::Pyroomacoustics => Convention::Pyroomacoustics,
            },
            high_pass: match self.hpf {
                HpfName::None => HighPass::None,
                HpfName::AllenBerkley => HighPass::AllenBerkley,
            },
            fd_taps: self.fd_taps,
            air_absorption: self.air_absorption,
            random_ism: self.random_ism.as_ref().map(|r| RandomIsm {
                max_displacement_m: r.max_displacement_m,
                seed: r.seed,
            }),
            hybrid: self.hybrid.as_ref().map(|h| Hybrid {
                transition_s: h.transition_s,
                seed: h.seed,
            }),
            frequency_dependent: self.frequency_dependent,
            work_budget: self.work_budget,
        };
        sneak_sim::validate(&room, &source, &mics, &opts)?;
        Ok((room, source, mics, opts))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ANCHOR: &str = include_str!("../../../sim/examples/anchor.toml");

    #[test]
    fn anchor_case_parses_and_builds() {
        let (room, source, mics, opts) = Case::parse(ANCHOR).unwrap().build().unwrap();
        assert_eq!(room.size_m, [6.0, 5.0, 3.0]);
        assert!((sneak_sim::rt60::sabine(&room, 343.0).0[0] - 0.5).abs() < 1e-9);
        assert_eq!(source.position_m, [1.5, 4.0, 1.2]);
        assert_eq!(mics.len(), 4);
        assert_eq!(mics[1].directivity, Directivity::CARDIOID);
        assert!((mics[1].azimuth_rad - 135f64.to_radians()).abs() < 1e-12);
        assert_eq!(opts.length_s, 0.5);
    }

    #[test]
    fn unknown_keys_are_named() {
        let e = Case::parse(&format!("{ANCHOR}\nspeed_of_light = 3\n")).unwrap_err();
        assert!(format!("{e:#}").contains("speed_of_light"), "{e:#}");
        let e = Case::parse(&ANCHOR.replace("azimuth_deg = 45.0", "azimuth = 45.0")).unwrap_err();
        assert!(format!("{e:#}").contains("azimuth"), "{e:#}");
    }

    #[test]
    fn bad_values_name_the_key() {
        let case = Case::parse(&ANCHOR.replace("pattern = \"cardioid\"", "pattern = \"shotgun\""))
            .unwrap();
        let e = case.build().unwrap_err();
        assert!(format!("{e:#}").contains("mic[0].pattern"), "{e:#}");
        let case = Case::parse(
            &ANCHOR.replace("position = [3.1, 2.6, 1.0]", "position = [3.1, 9.6, 1.0]"),
        )
        .unwrap();
        let e = case.build().unwrap_err();
        assert!(format!("{e:#}").contains("mics[0].position_m"), "{e:#}");
    }

    #[test]
    fn per_band_and_per_wall_absorption() {
        let walls = ANCHOR.replace(
            "rt60 = 0.5",
            "absorption = [0.12, 0.35, 0.08, 0.2, 0.05, 0.6]",
        );
        let (room, ..) = Case::parse(&walls).unwrap().build().unwrap();
        assert_eq!(room.walls[5], Absorption::Scalar(0.6));
        let bands = ANCHOR.replace(
            "rt60 = 0.5",
            "absorption = [0.1, 0.12, 0.15, 0.2, 0.25, 0.3, 0.35]",
        );
        let (room, ..) = Case::parse(&bands).unwrap().build().unwrap();
        assert!(room.is_frequency_dependent());
        let row = "[0.1, 0.12, 0.15, 0.2, 0.25, 0.3, 0.35]";
        let table = ANCHOR.replace(
            "rt60 = 0.5",
            &format!("absorption = [{row}, {row}, {row}, {row}, {row}, {row}]"),
        );
        assert!(Case::parse(&table).unwrap().build().is_ok());
    }

    #[test]
    fn writes_a_float_wav_per_mic() {
        let dir = std::env::temp_dir().join(format!("sneak-rir-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let case = dir.join("case.toml");
        std::fs::write(&case, ANCHOR.replace("length_s = 0.5", "length_s = 0.05")).unwrap();
        let out = dir.join("rir.wav");
        run(Args {
            config: case,
            out: out.clone(),
            repeat: 2,
        })
        .unwrap();
        let r = hound::WavReader::open(&out).unwrap();
        assert_eq!(r.spec().channels, 4);
        assert_eq!(r.spec().sample_format, hound::SampleFormat::Float);
        assert_eq!(r.len() as usize, 4 * 2205);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
