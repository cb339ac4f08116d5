//! `sneak-fuzz`: a seeded fuzz campaign over the project's input boundaries, run by hand,
//! never by `cargo test` or CI.
//!
//! ```sh
//! cargo run --release -p sneak-tests --bin sneak-fuzz -- --inputs 100000 --seed 1
//! cargo run --release -p sneak-tests --bin sneak-fuzz -- --target wav --only 1234 --seed 1
//! ```
//!
//! Input `i` of target `t` is generated from `(seed, t, i)` alone (ChaCha8), so a campaign's
//! outcome does not depend on the thread count and any failing input replays with
//! `--target t --only i`. See `--help` for the targets and what counts as a failure.

mod campaign;
mod checkpoint;
mod config;
mod dataset;
mod layout;
mod mutate;
mod report;
mod rir;
mod rir_gen;
mod tokens;
mod wav;

use crate::campaign::{Ctx, Target, run_campaign, run_input};
use crate::report::{Res, SEED, install_quiet_panic_hook, print_report, start_watchdog};
use clap::{Parser, ValueEnum};
use std::io::Write as _;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

const LONG_ABOUT: &str = "\
Throws seeded random and mutated inputs at sneak's input boundaries and counts what happens.

Targets (--target all runs every one, splitting --inputs by fixed weights):
  rir         sneak_sim::compute_rir on random and extreme rooms, absorption, occluders,
              positions, mics and options (hybrid, random ISM, air, fs, c, length, taps, order),
              each with a small work budget (--work-budget); 10% also re-run through a reused
              RirWorkspace and compared with a fresh one.
  config      sneak-gen TOML configs: the default config text, mutated (lines deleted or
              duplicated, values replaced by nan, inf, -1, 1e308, 0, \"\", [], huge integers,
              numbers scaled, byte flips, truncation); GenConfig::from_toml_str + validate,
              then plan() and Scene::sample on accepted configs.
  layout      mic layout TOML (the presets in scenes/layouts/, mutated alike);
              MicLayout::from_toml_str, world_mics, and the TOML round trip.
  wav         noise and footstep WAVs: valid float/PCM files at various rates and channel
              counts, then mutated (truncated, header fields and bytes flipped, NaN/inf
              samples, wrong sizes); read by sneak_format::{read_wav, wav_info}, NoiseBank::load,
              sneak_footsteps::sound::read_wav_mono
              and SampleBank::load + draw.
  dataset     the trainer's dataset reader: a folder with a mutated data.csv
              (sneak_train::data::read_csv), its clips (read_clip) and, sometimes, a mutated
              empty/empty_aug.csv (AugBank::load).
  checkpoint  a saved `small` model record, mutated and loaded with
              sneak_train::training::load_weights (also into mismatched networks), and run
              folders with mutated config.json / net.json / model.bpk loaded with load_run.

Per target and entry point it counts calls, ok, typed errors, panics (caught with
catch_unwind; a quiet panic hook records message and location), non-finite outputs (an
accepted RIR, WAV, clip, label, config or weight holding NaN/inf) and bad outputs (wrong
shapes, a reused workspace giving a different RIR, a layout that does not round-trip).
An input running longer than --hang-s (default 10 s) is a hang: a watchdog prints its
target and index and exits the process with status 3. The process exits 1 if any panic,
non-finite or bad output occurred, 0 otherwise. Each failure is printed with the command
that replays it.

This is not part of CI: `cargo test` never runs it.";

#[derive(Parser, Debug)]
#[command(name = "sneak-fuzz", about = "Seeded fuzz campaign over sneak's inputs (outside CI).", long_about = LONG_ABOUT)]
struct Args {
    /// Total number of inputs. With `--target all` they are split by fixed weights
    /// (rir 35%, config 20%, layout 14%, wav 20%, dataset 9%, checkpoint 2%).
    #[arg(long, default_value_t = 10_000)]
    inputs: u64,
    /// Campaign seed: input i of target t is generated from (seed, t, i) only.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Which target to fuzz.
    #[arg(long, value_enum, default_value_t = Sel::All)]
    target: Sel,
    /// Run only input INDEX of the (single) target and print it and every result in full.
    #[arg(long, value_name = "INDEX")]
    only: Option<u64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Seconds one input may take before it counts as a hang.
    #[arg(long, default_value_t = 10.0)]
    hang_s: f64,
    /// `RirOptions::work_budget` of the rir inputs (keeps each one cheap).
    #[arg(long, default_value_t = 2e7)]
    work_budget: f64,
    /// Also print the error classes seen per entry point, with one example message each.
    #[arg(long)]
    verbose: bool,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
enum Sel {
    All,
    Rir,
    Config,
    Layout,
    Wav,
    Dataset,
    Checkpoint,
}

fn main() {
    let args = Args::parse();
    let _ = SEED.set(args.seed);
    install_quiet_panic_hook();
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .expect("thread pool");
    }
    let tmp = tempfile::Builder::new()
        .prefix("sneak-fuzz-")
        .tempdir()
        .expect("temp dir");
    let ctx = Ctx {
        seed: args.seed,
        budget: args.work_budget,
        tmp: tmp.path().to_path_buf(),
        ckpt: OnceLock::new(),
    };
    let targets: Vec<Target> = match args.target {
        Sel::All => Target::ALL.to_vec(),
        Sel::Rir => vec![Target::Rir],
        Sel::Config => vec![Target::Config],
        Sel::Layout => vec![Target::Layout],
        Sel::Wav => vec![Target::Wav],
        Sel::Dataset => vec![Target::Dataset],
        Sel::Checkpoint => vec![Target::Checkpoint],
    };
    let hang = Duration::from_secs_f64(args.hang_s);

    if let Some(i) = args.only {
        if targets.len() != 1 {
            eprintln!("--only needs a single --target (the index is per target)");
            std::process::exit(2);
        }
        start_watchdog(hang, 1);
        let t = targets[0];
        println!(
            "sneak-fuzz: seed {} target {} input {i}",
            args.seed,
            t.name()
        );
        let (calls, ms) = run_input(&ctx, t, i, true);
        println!("{:.1} ms", ms);
        let fail = calls
            .list
            .iter()
            .any(|(_, r)| matches!(r, Res::Panic(_) | Res::NonFinite(_) | Res::Bad(_)));
        std::process::exit(i32::from(fail));
    }

    // Split the inputs.
    let counts: Vec<(Target, u64)> = if targets.len() == 1 {
        vec![(targets[0], args.inputs)]
    } else {
        let mut c: Vec<(Target, u64)> = targets
            .iter()
            .map(|&t| (t, args.inputs * t.weight() / 1000))
            .collect();
        let used: u64 = c.iter().map(|x| x.1).sum();
        c[0].1 += args.inputs - used;
        c
    };
    let total: u64 = counts.iter().map(|c| c.1).sum();
    println!(
        "sneak-fuzz: seed {}, {} inputs ({}), {} threads, hang limit {:.0} s, rir work budget {:.1e}",
        args.seed,
        total,
        counts
            .iter()
            .map(|(t, n)| format!("{} {n}", t.name()))
            .collect::<Vec<_>>()
            .join(", "),
        rayon::current_num_threads(),
        args.hang_s,
        args.work_budget
    );
    start_watchdog(hang, total);
    let t0 = Instant::now();
    let (stats, failures) = run_campaign(&ctx, &counts, total);
    let wall = t0.elapsed().as_secs_f64();
    print_report(
        &stats,
        &failures,
        args.seed,
        args.hang_s,
        wall,
        args.verbose,
    );
    if !failures.is_empty() {
        let _ = std::io::stdout().flush();
        std::process::exit(1);
    }
}
