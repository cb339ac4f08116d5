//! `sneak-gen footsteps`: write dry footstep sounds, one step per WAV, for listening and
//! analysis.
//!
//! Two stages, as ripgrep does: [`Args`] records what was typed; [`Plan::from_args`] builds the
//! footstep source (validating the sample bank, if any) before any file exists; [`run`] then
//! renders step `i` from `step_rng(seed, walker, i)` — the stream a dataset of seed `seed` uses
//! for step `i` of recording `walker` — and writes it atomically (temporary name, then rename) as
//! mono float32 WAV at 44.1 kHz, in Pa at 1 m, not normalised.

use anyhow::Context;
use sneak_footsteps::Style;
use sneak_footsteps::sound::{
    Floor, FootstepSource, FootstepSynth, SampleBank, Shoe, SynthConfig, band_energy, pa_to_db_spl,
    step_rng,
};
use std::path::PathBuf;

/// Output sample rate, Hz.
const FS_HZ: u32 = 44_100;

/// Arguments of `sneak-gen footsteps`.
#[derive(clap::Args, Debug, Clone, PartialEq)]
#[command(
    about = "Write dry footstep sounds (one step per WAV) for listening and analysis",
    long_about = "Write N dry footstep sounds, one step per mono float32 WAV at 44.1 kHz, \
    for listening and analysis. Samples are sound pressure in Pa at 1 m, free field, at the level \
    the synthesis gives them (not normalised), so that styles, floors and shoes compare. Step i is \
    drawn from its own RNG (seed, walker, step i), so any step can be regenerated alone; with a \
    dataset's seed, a recording index as --walker and that recording's style, floor and shoe \
    (meta/recordings/NNNNN.json), these are the dry steps the dataset rendered."
)]
pub struct Args {
    /// Walking style: still, sneaky, normal or loud.
    #[arg(
        short = 's',
        long,
        default_value = "normal",
        value_name = "STYLE",
        long_help = "Walking style of every step: still (shifting weight), sneaky (little heel \
            impact, the scuff remains), normal or loud (stomping). Sets the sub-event mix, \
            levels and timing (SynthConfig's per-style StyleMix)."
    )]
    pub style: Style,
    /// Floor: carpet, wood, concrete, linoleum or tile.
    #[arg(
        short = 'f',
        long,
        default_value = "wood",
        value_name = "FLOOR",
        long_help = "Floor material: carpet, wood, concrete, linoleum or tile. Sets the modes the \
            impacts excite, the scuff band and the surface low-pass (carpet absorbs above \
            ~1.2 kHz). Ignored with --bank."
    )]
    pub floor: Floor,
    /// Shoe: hard-sole, sneaker or socks.
    #[arg(
        short = 'H',
        long,
        default_value = "sneaker",
        value_name = "SHOE",
        long_help = "What is worn: hard-sole (short contact, heel click), sneaker (dull thud, \
            occasional squeak on smooth floors) or socks (quietest). Ignored with --bank."
    )]
    pub shoe: Shoe,
    /// Number of steps (files) to write.
    #[arg(
        short = 'n',
        long,
        default_value_t = 10,
        value_name = "N",
        value_parser = clap::value_parser!(u32).range(1..=100_000),
        long_help = "How many steps to write, one file each, named \
            <style>_<floor>_<shoe>_<i>.wav (<style>_bank_<i>.wav with --bank), i from 0000. \
            1 to 100000."
    )]
    pub count: u32,
    /// Master seed; step i uses the RNG derived from (seed, walker, i).
    #[arg(
        short = 'x',
        long,
        default_value_t = 0,
        value_name = "SEED",
        long_help = "Master seed. Step i is rendered from step_rng(SEED, WALKER, i), a ChaCha8 \
            stream keyed by the seed, the walker and the step index (sneak-seed's scheme, tag \
            footsteps/step-sound): the same seed gives the same \
            bytes, and step i does not depend on --count."
    )]
    pub seed: u64,
    /// Walker index: a dataset's recording index.
    #[arg(
        short = 'w',
        long,
        default_value_t = 0,
        value_name = "WALKER",
        long_help = "Who walks: step i of walker W is the same draw in every tool. In a dataset the \
            walker is the recording index (NNNNN of meta/recordings/NNNNN.json), so --seed = the \
            dataset's seed, --walker = the index, and the recording's style, floor and shoe (its \
            JSON) give exactly the dataset's dry steps (their peaks are its footsteps[i].dry_peak)."
    )]
    pub walker: u64,
    /// Output folder (created if missing).
    #[arg(
        short = 'o',
        long,
        value_name = "DIR",
        long_help = "Folder to write the WAVs into; created if missing. Existing files with the \
            same names are replaced (each is written to a temporary name and renamed)."
    )]
    pub out: PathBuf,
    /// Draw recorded steps from this folder of mono WAVs instead of synthesising.
    #[arg(
        short = 'b',
        long,
        value_name = "DIR",
        long_help = "Use a sample bank instead of synthesis: a folder of mono WAV files (any rate, \
            8-32 bit integer or 32-bit float; resampled to 44.1 kHz with rubato), optionally \
            with per-style subfolders still/, sneaky/, normal/, loud/. Each draw picks a file \
            at random with +-3 dB gain and +-1 semitone pitch jitter. --floor and --shoe are \
            then ignored."
    )]
    pub bank: Option<PathBuf>,
}

/// What `run` will do, validated: the footstep source is built before any file is written.
#[derive(Debug)]
pub struct Plan {
    source: FootstepSource,
    args: Args,
}

impl Plan {
    /// Builds the source from `args` (synthesiser with the default config, or the sample bank);
    /// fails, naming the folder or file, before anything is written.
    pub fn from_args(args: Args) -> anyhow::Result<Plan> {
        let fs_hz = f64::from(FS_HZ);
        let source = match &args.bank {
            Some(dir) => FootstepSource::Bank(
                SampleBank::load(dir, fs_hz)
                    .with_context(|| format!("loading the sample bank {}", dir.display()))?,
            ),
            None => FootstepSource::Synth(FootstepSynth::new(SynthConfig::default(), fs_hz)?),
        };
        Ok(Plan { source, args })
    }

    /// The file name of step `i`.
    pub fn file_name(&self, i: u32) -> String {
        let a = &self.args;
        match a.bank {
            Some(_) => format!("{}_bank_{i:04}.wav", a.style),
            None => format!("{}_{}_{}_{i:04}.wav", a.style, a.floor, a.shoe),
        }
    }

    /// Renders step `i` (Pa at 1 m, 44.1 kHz).
    pub fn render(&self, i: u32) -> Vec<f32> {
        let a = &self.args;
        self.source.step(
            a.style,
            a.floor,
            a.shoe,
            &mut step_rng(a.seed, a.walker, u64::from(i)),
        )
    }
}

/// Runs the subcommand.
pub fn run(args: Args) -> anyhow::Result<()> {
    let plan = Plan::from_args(args)?;
    let out = &plan.args.out;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let (mut min_s, mut max_s, mut energy, mut peak_pa) = (f64::INFINITY, 0f64, 0f64, 0f32);
    for i in 0..plan.args.count {
        let x = plan.render(i);
        let path = out.join(plan.file_name(i));
        let bytes = sneak_format::wav::wav_bytes_f32(std::slice::from_ref(&x), FS_HZ)?;
        sneak_format::write_atomic(&path, &bytes)
            .with_context(|| format!("writing {}", path.display()))?;
        let d = x.len() as f64 / f64::from(FS_HZ);
        min_s = min_s.min(d);
        max_s = max_s.max(d);
        energy += band_energy(&x, f64::from(FS_HZ), 0.0, f64::INFINITY);
        peak_pa = x.iter().fold(peak_pa, |m, v| m.max(v.abs()));
    }
    let n = f64::from(plan.args.count);
    println!(
        "wrote {} steps to {}: {:.3}-{:.3} s, mean energy {:.1} dB re 1 Pa^2 s, max peak {:.1} dB SPL at 1 m",
        plan.args.count,
        out.display(),
        min_s,
        max_s,
        10.0 * (energy / n).log10(),
        pa_to_db_spl(peak_pa)
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser, Debug)]
    struct Cli {
        #[command(flatten)]
        args: Args,
    }

    fn parse(v: &[&str]) -> Result<Args, clap::Error> {
        Cli::try_parse_from(std::iter::once("footsteps").chain(v.iter().copied())).map(|c| c.args)
    }

    #[test]
    fn defaults_and_out_is_required() {
        let a = parse(&["--out", "d"]).unwrap();
        assert_eq!(
            (a.style, a.floor, a.shoe, a.count, a.seed),
            (Style::Normal, Floor::Wood, Shoe::Sneaker, 10, 0)
        );
        assert_eq!(a.bank, None);
        assert!(parse(&[]).is_err());
    }

    #[test]
    fn flag_style() {
        assert_eq!(
            parse(&["-o", "d", "--style", "sneaky"]).unwrap().style,
            Style::Sneaky
        );
        assert_eq!(
            parse(&["-o", "d", "-s", "LOUD"]).unwrap().style,
            Style::Loud
        );
        assert!(parse(&["-o", "d", "-s", "tiptoe"]).is_err());
    }

    #[test]
    fn flag_floor() {
        assert_eq!(
            parse(&["-o", "d", "--floor", "carpet"]).unwrap().floor,
            Floor::Carpet
        );
        assert_eq!(
            parse(&["-o", "d", "-f", "tile"]).unwrap().floor,
            Floor::Tile
        );
        assert!(parse(&["-o", "d", "-f", "grass"]).is_err());
    }

    #[test]
    fn flag_shoe() {
        assert_eq!(
            parse(&["-o", "d", "--shoe", "hard-sole"]).unwrap().shoe,
            Shoe::HardSole
        );
        assert_eq!(
            parse(&["-o", "d", "-H", "socks"]).unwrap().shoe,
            Shoe::Socks
        );
        assert!(parse(&["-o", "d", "-H", "boots"]).is_err());
    }

    #[test]
    fn flag_count() {
        assert_eq!(parse(&["-o", "d", "--count", "3"]).unwrap().count, 3);
        assert_eq!(parse(&["-o", "d", "-n", "100000"]).unwrap().count, 100_000);
        assert!(parse(&["-o", "d", "-n", "0"]).is_err());
        assert!(parse(&["-o", "d", "-n", "-2"]).is_err());
    }

    #[test]
    fn flag_seed() {
        assert_eq!(
            parse(&["-o", "d", "--seed", "18446744073709551615"])
                .unwrap()
                .seed,
            u64::MAX
        );
        assert_eq!(parse(&["-o", "d", "-x", "7"]).unwrap().seed, 7);
        assert!(parse(&["-o", "d", "-x", "seven"]).is_err());
    }

    #[test]
    fn flag_out_and_bank() {
        let a = parse(&["--out", "o", "--bank", "b"]).unwrap();
        assert_eq!(
            (a.out, a.bank),
            (PathBuf::from("o"), Some(PathBuf::from("b")))
        );
        assert_eq!(
            parse(&["-o", "o", "-b", "b"]).unwrap().bank,
            Some(PathBuf::from("b"))
        );
    }

    fn temp(name: &str) -> PathBuf {
        let p =
            std::env::temp_dir().join(format!("sneak-gen-footsteps-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        p
    }

    #[test]
    fn writes_count_mono_float_wavs_reproducibly_and_leaves_no_temporaries() {
        let out = temp("run");
        let args = parse(&[
            "-o",
            out.to_str().unwrap(),
            "-s",
            "loud",
            "-f",
            "tile",
            "-H",
            "hard-sole",
            "-n",
            "3",
            "-x",
            "5",
        ])
        .unwrap();
        run(args.clone()).unwrap();
        let mut names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "loud_tile_hard-sole_0000.wav",
                "loud_tile_hard-sole_0001.wav",
                "loud_tile_hard-sole_0002.wav"
            ]
        );
        let first = std::fs::read(out.join(&names[0])).unwrap();
        let r = hound::WavReader::open(out.join(&names[0])).unwrap();
        let spec = r.spec();
        assert_eq!(
            (spec.channels, spec.sample_rate, spec.bits_per_sample),
            (1, 44_100, 32)
        );
        assert_eq!(spec.sample_format, hound::SampleFormat::Float);
        // Same seed, same bytes; and step 0 does not depend on --count.
        run(Args { count: 1, ..args }).unwrap();
        assert_eq!(std::fs::read(out.join(&names[0])).unwrap(), first);
        std::fs::remove_dir_all(&out).unwrap();
    }

    #[test]
    fn a_bank_at_48_khz_is_drawn_from_and_written_at_44_1_khz() {
        let out = temp("bankrun");
        let bank = temp("bankrun-src");
        std::fs::create_dir_all(&bank).unwrap();
        let spec = hound::WavSpec {
            channels: 1,
            sample_rate: 48_000,
            bits_per_sample: 16,
            sample_format: hound::SampleFormat::Int,
        };
        let mut w = hound::WavWriter::create(bank.join("step.wav"), spec).unwrap();
        for i in 0..4800 {
            w.write_sample(((i as f64 * 0.1).sin() * 10_000.0) as i16)
                .unwrap();
        }
        w.finalize().unwrap();
        let args = parse(&[
            "-o",
            out.to_str().unwrap(),
            "-b",
            bank.to_str().unwrap(),
            "-s",
            "sneaky",
            "-n",
            "2",
        ])
        .unwrap();
        run(args).unwrap();
        for name in ["sneaky_bank_0000.wav", "sneaky_bank_0001.wav"] {
            let r = hound::WavReader::open(out.join(name)).unwrap();
            assert_eq!((r.spec().channels, r.spec().sample_rate), (1, 44_100));
            // 0.1 s at 48 kHz, resampled, then +-1 semitone of pitch jitter.
            assert!(
                (4000..4700).contains(&r.len()),
                "{name}: {} samples",
                r.len()
            );
        }
        std::fs::remove_dir_all(&out).unwrap();
        std::fs::remove_dir_all(&bank).unwrap();
    }

    #[test]
    fn a_bad_bank_fails_before_any_file_is_written() {
        let out = temp("badbank");
        let bank = temp("badbank-src");
        std::fs::create_dir_all(&bank).unwrap();
        let args = parse(&["-o", out.to_str().unwrap(), "-b", bank.to_str().unwrap()]).unwrap();
        let e = format!("{:#}", run(args).unwrap_err());
        assert!(
            e.contains("no .wav files") && e.contains("badbank-src"),
            "{e}"
        );
        assert!(!out.exists());
        std::fs::remove_dir_all(&bank).unwrap();
    }
}
