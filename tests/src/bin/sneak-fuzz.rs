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

use clap::{Parser, ValueEnum};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

type Rng = ChaCha8Rng;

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
              samples, wrong sizes); read by sneak_gen::io::read_wav, NoiseBank::load,
              sneak_train::audio::{wav_info, read_wav}, sneak_footsteps::sound::read_wav_mono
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

#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Target {
    Rir,
    Config,
    Layout,
    Wav,
    Dataset,
    Checkpoint,
}

impl Target {
    const ALL: [Target; 6] = [
        Target::Rir,
        Target::Config,
        Target::Layout,
        Target::Wav,
        Target::Dataset,
        Target::Checkpoint,
    ];
    fn name(self) -> &'static str {
        match self {
            Target::Rir => "rir",
            Target::Config => "config",
            Target::Layout => "layout",
            Target::Wav => "wav",
            Target::Dataset => "dataset",
            Target::Checkpoint => "checkpoint",
        }
    }
    /// Share of `--inputs` under `--target all`, per mille.
    fn weight(self) -> u64 {
        match self {
            Target::Rir => 350,
            Target::Config => 200,
            Target::Layout => 140,
            Target::Wav => 200,
            Target::Dataset => 90,
            Target::Checkpoint => 20,
        }
    }
    fn id(self) -> u64 {
        self as u64 + 1
    }
}

// ---------------------------------------------------------------------------------------
// Outcomes, panics, the watchdog
// ---------------------------------------------------------------------------------------

/// What one call of an entry point did.
#[derive(Debug, Clone)]
enum Res {
    Ok,
    /// A typed error: (class, message).
    Err(String, String),
    Panic(String),
    NonFinite(String),
    Bad(String),
}

/// The calls made for one input.
#[derive(Default)]
struct Calls {
    list: Vec<(&'static str, Res)>,
    verbose: bool,
    /// Human description of the input (only filled with --only).
    desc: String,
}

impl Calls {
    /// Runs `f` under catch_unwind and records its result as entry point `entry`.
    fn probe(&mut self, entry: &'static str, f: impl FnOnce() -> Res) -> Res {
        LAST_PANIC.with(|l| l.borrow_mut().take());
        let r = match catch_unwind(AssertUnwindSafe(f)) {
            Ok(r) => r,
            Err(payload) => Res::Panic(panic_message(&*payload)),
        };
        if self.verbose {
            println!("  {entry}: {r:?}");
        }
        self.list.push((entry, r.clone()));
        r
    }
}

/// Class and message of a typed error: the Debug variant name, then the Display text.
fn err<E: std::fmt::Debug + std::fmt::Display>(e: &E) -> Res {
    let dbg = format!("{e:?}");
    let class: String = dbg
        .split(|c: char| c == '{' || c == '(' || c == ' ')
        .next()
        .unwrap_or("?")
        .to_string();
    Res::Err(class, e.to_string())
}

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}
/// Recent panics of any thread (message, location): a panic inside a library's own rayon
/// job reaches the caller on another thread, with the payload but not the location.
static RECENT_PANICS: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

fn payload_str(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "(non-string panic payload)".into()
    }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(m) = LAST_PANIC.with(|l| l.borrow_mut().take()) {
        return m;
    }
    let msg = payload_str(payload);
    let recent = RECENT_PANICS.lock().unwrap_or_else(|e| e.into_inner());
    match recent.iter().rev().find(|(m, _)| *m == msg) {
        Some((m, loc)) => format!("{m} at {loc}"),
        None => format!("{msg} (location not recorded)"),
    }
}

fn install_quiet_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let msg = payload_str(info.payload());
        let loc = info
            .location()
            .map_or_else(|| "?".to_string(), |l| l.to_string());
        LAST_PANIC.with(|l| *l.borrow_mut() = Some(format!("{msg} at {loc}")));
        let mut r = RECENT_PANICS.lock().unwrap_or_else(|e| e.into_inner());
        if r.len() >= 64 {
            r.remove(0);
        }
        r.push((msg, loc));
    }));
}

/// Inputs in flight: token → (target, index, start).
static IN_FLIGHT: Mutex<BTreeMap<u64, (Target, u64, Instant)>> = Mutex::new(BTreeMap::new());
static NEXT_TOKEN: AtomicU64 = AtomicU64::new(0);
static DONE: AtomicU64 = AtomicU64::new(0);
static SEED: OnceLock<u64> = OnceLock::new();

fn start_watchdog(hang: Duration, total: u64) {
    std::thread::spawn(move || {
        let t0 = Instant::now();
        let mut last_report = Instant::now();
        loop {
            std::thread::sleep(Duration::from_millis(200));
            let now = Instant::now();
            let stuck = IN_FLIGHT
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .values()
                .find(|(_, _, s)| now.duration_since(*s) > hang)
                .copied();
            if let Some((t, i, s)) = stuck {
                let seed = SEED.get().copied().unwrap_or(0);
                println!(
                    "\nHANG: target {} input {i} (seed {seed}) has run for {:.1} s (limit {:.1} s).\n\
                     replay: cargo run --release -p sneak-tests --bin sneak-fuzz -- --seed {seed} --target {} --only {i}",
                    t.name(),
                    now.duration_since(s).as_secs_f64(),
                    hang.as_secs_f64(),
                    t.name()
                );
                let _ = std::io::stdout().flush();
                std::process::exit(3);
            }
            if last_report.elapsed() > Duration::from_secs(30) {
                last_report = Instant::now();
                eprintln!(
                    "[{:>6.0} s] {} / {} inputs",
                    t0.elapsed().as_secs_f64(),
                    DONE.load(Ordering::Relaxed),
                    total
                );
            }
        }
    });
}

/// The rng of input `i` of target `t`: a function of (seed, t, i) only.
fn input_rng(seed: u64, t: Target, i: u64) -> Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&t.id().to_le_bytes());
    key[16..24].copy_from_slice(&i.to_le_bytes());
    key[24..].copy_from_slice(b"sneakfuz");
    Rng::from_seed(key)
}

// ---------------------------------------------------------------------------------------
// Value and text mutators
// ---------------------------------------------------------------------------------------

fn pick<'a, T>(rng: &mut Rng, xs: &'a [T]) -> &'a T {
    &xs[rng.random_range(0..xs.len())]
}

fn chance(rng: &mut Rng, p: f64) -> bool {
    rng.random_bool(p)
}

/// Floats that break things.
const WILD_F64: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1.0,
    f64::MIN_POSITIVE,
    5e-324,
    1.3e-309,
    1e-300,
    1e-12,
    1e-6,
    0.5,
    2.0,
    1e6,
    1e12,
    1e30,
    1e39,
    1e300,
    f64::MAX,
    f64::MIN,
];

fn wild(rng: &mut Rng) -> f64 {
    *pick(rng, WILD_F64)
}

/// Log-uniform in [lo, hi].
fn log_uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// Tokens substituted for TOML values.
const TOML_TOKENS: &[&str] = &[
    "nan",
    "-nan",
    "+nan",
    "inf",
    "-inf",
    "+inf",
    "0",
    "-0",
    "0.0",
    "-0.0",
    "-1",
    "-1.0",
    "1",
    "2",
    "3",
    "0.5",
    "1.5",
    "0.1",
    "1e-12",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-309",
    "2.2250738585072014e-308",
    "1e39",
    "3.5e38",
    "1e9",
    "1e12",
    "100000",
    "4294967295",
    "4294967296",
    "65535",
    "65536",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999999",
    "\"\"",
    "\"x\"",
    "\"../..\"",
    "\"a_b\"",
    "\"a b\"",
    "\"\\u0000\"",
    "\"nan\"",
    "[]",
    "[[]]",
    "{}",
    "[nan]",
    "[inf]",
    "[0.0]",
    "[0.0, 0.0]",
    "[1e308, 1e308]",
    "[-1.0, 1.0]",
    "[1.0, -1.0]",
    "[nan, nan]",
    "[nan, nan, nan]",
    "[0, 0, 0]",
    "[0.0, 0.0, 0.0]",
    "[1e300, 0.0, 0.0]",
    "[1.0, 2.0, 3.0, 4.0]",
    "true",
    "false",
    "[\"still\"]",
    "[\"bogus\"]",
    "[\"static\"]",
    "[\"dynamic\", \"dynamic\"]",
    "\"omni\"",
    "\"cardioid\"",
    "\"figure8\"",
    "\"static\"",
    "\"bogus\"",
    "1979-05-27",
    "{ a = 1 }",
    "[1, \"a\"]",
];

/// Tokens substituted for JSON values.
const JSON_TOKENS: &[&str] = &[
    "null",
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "0.5",
    "1e-12",
    "1e308",
    "-1e308",
    "1e400",
    "NaN",
    "Infinity",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "100000",
    "1000000000",
    "\"\"",
    "\"x\"",
    "\"paper\"",
    "\"small\"",
    "\"../..\"",
    "[]",
    "[0]",
    "[1]",
    "[0, 0]",
    "[100000]",
    "[1000000, 1000000]",
    "[2, 4, 8]",
    "[1, 1, 1, 1, 1, 1, 1, 1, 1, 1]",
    "{}",
    "true",
    "false",
];

/// Tokens substituted for CSV fields.
const CSV_TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e39",
    "-1e39",
    "3.4e38",
    "1e-45",
    "-1",
    "0",
    "1",
    "2",
    "0.5",
    "-0",
    "",
    " ",
    "\"",
    "\"a,b\"",
    "\"\"",
    "x",
    "1440",
    "1e9",
    "-1440",
    "../../x",
    "/abs/path",
    "a_b_c",
    "a_b_c_d_e_f_g",
    "d_r_p_normal_static_0_1",
    "d_r_empty_static_0_1",
    "d_r_p_bogus_static_0_1",
    "d_r_p_loud_moving_0_1",
    "d_r_full_static_0_1",
    "_______",
    "4294967296",
];

/// Replaces the number at a random place in `s` with a perturbed one.
fn mutate_number(rng: &mut Rng, s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = if i > 0 && bytes[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_ascii_digit()
                    || bytes[j] == b'.'
                    || bytes[j] == b'e'
                    || bytes[j] == b'E'
                    || ((bytes[j] == b'-' || bytes[j] == b'+')
                        && j > 0
                        && (bytes[j - 1] == b'e' || bytes[j - 1] == b'E')))
            {
                j += 1;
            }
            spans.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return None;
    }
    let (a, b) = *pick(rng, &spans);
    let old: f64 = s[a..b].parse().unwrap_or(1.0);
    let is_int = !s[a..b].contains(['.', 'e', 'E']);
    let new = match rng.random_range(0..8) {
        0 => -old,
        1 => old * 10f64.powi(rng.random_range(1..12)),
        2 => old / 10f64.powi(rng.random_range(1..12)),
        3 => 0.0,
        4 => old + 1.0,
        5 => old - 1.0,
        6 => old * 10f64.powi(rng.random_range(100..308)),
        _ => old * (0.5 + rng.random::<f64>()),
    };
    let text = if is_int && new.abs() < 1e19 && chance(rng, 0.7) {
        format!("{}", new.round() as i128)
    } else {
        format!("{new:?}")
    };
    Some(format!("{}{}{}", &s[..a], text, &s[b..]))
}

/// Line-, value- and byte-level mutations of a text file. `sep` separates key and value
/// (`=` for TOML, `:` for JSON, `,` splits CSV fields).
fn mutate_text(rng: &mut Rng, base: &str, sep: char, tokens: &[&str]) -> Vec<u8> {
    let mut lines: Vec<String> = base.lines().map(str::to_string).collect();
    let n_mut = if chance(rng, 0.5) {
        1
    } else {
        2 + (0..6).take_while(|_| chance(rng, 0.5)).count()
    };
    let mut bytes_stage = false;
    let mut bytes: Vec<u8> = Vec::new();
    for _ in 0..n_mut {
        if lines.is_empty() {
            lines.push(String::new());
        }
        // Half the single-mutation inputs change one value and keep the file parseable,
        // so that most of them reach validation.
        let op = if n_mut == 1 && chance(rng, 0.5) {
            *pick(rng, &[30, 55])
        } else {
            rng.random_range(0..100)
        };
        let li = rng.random_range(0..lines.len());
        match op {
            0..=7 => {
                lines.remove(li);
            }
            8..=9 if sep != ',' => {
                // A value of the same kind (number, string, array, bool), so that the
                // file still parses and the value reaches validation.
                typed_replace(rng, &mut lines, sep);
            }
            10..=16 => {
                let l = lines[li].clone();
                let at = rng.random_range(0..=lines.len());
                lines.insert(at, l);
            }
            17..=21 => {
                let lj = rng.random_range(0..lines.len());
                lines.swap(li, lj);
            }
            22..=42 if sep != ',' => typed_replace(rng, &mut lines, sep),
            22..=49 => {
                // Replace a value (or, for CSV, one field) with a token.
                let candidates: Vec<usize> = (0..lines.len())
                    .filter(|&k| lines[k].contains(sep) && !lines[k].trim_start().starts_with('#'))
                    .collect();
                if let Some(&k) = candidates.get(rng.random_range(0..candidates.len().max(1))) {
                    let tok = *pick(rng, tokens);
                    if sep == ',' {
                        let mut f: Vec<String> = lines[k].split(',').map(str::to_string).collect();
                        let fi = rng.random_range(0..f.len());
                        f[fi] = tok.to_string();
                        lines[k] = f.join(",");
                    } else if let Some(p) = lines[k].find(sep) {
                        let comma = if lines[k].trim_end().ends_with(',') {
                            ","
                        } else {
                            ""
                        };
                        lines[k] = format!("{}{} {}{}", &lines[k][..p], sep, tok, comma);
                    }
                }
            }
            50..=71 => {
                let candidates: Vec<usize> = (0..lines.len())
                    .filter(|&k| lines[k].bytes().any(|b| b.is_ascii_digit()))
                    .collect();
                if !candidates.is_empty() {
                    let k = *pick(rng, &candidates);
                    if let Some(m) = mutate_number(rng, &lines[k]) {
                        lines[k] = m;
                    }
                }
            }
            72..=75 => {
                // A line from elsewhere in the file, with its value replaced.
                let l = lines[rng.random_range(0..lines.len())].clone();
                let tok = *pick(rng, tokens);
                let new = match l.find(sep) {
                    Some(p) if sep != ',' => format!("{}{} {}", &l[..p], sep, tok),
                    _ => l,
                };
                lines.insert(li, new);
            }
            76..=79 => {
                let extra = *pick(
                    rng,
                    &[
                        "[unknown]",
                        "unknown_key = 1",
                        "[[mics]]",
                        "[scene]",
                        "[rir]",
                        "}",
                        "{",
                        "]",
                        "[",
                        "\"",
                        "\t",
                        "\u{feff}",
                        "\0",
                        "# comment",
                        "a,b,c,d,e,f,g,h",
                        ",,,,,",
                        "\"unterminated",
                        "k = 'single'",
                        "k = \"\"\"multi",
                    ],
                );
                lines.insert(li, extra.to_string());
            }
            _ => {
                if !bytes_stage {
                    bytes = lines.join("\n").into_bytes();
                    bytes.push(b'\n');
                    bytes_stage = true;
                }
                let len = bytes.len();
                mutate_bytes(rng, &mut bytes, 0..len);
            }
        }
    }
    if !bytes_stage {
        let nl = if chance(rng, 0.05) { "\r\n" } else { "\n" };
        bytes = lines.join(nl).into_bytes();
        if chance(rng, 0.9) {
            bytes.extend_from_slice(nl.as_bytes());
        }
    }
    bytes
}

/// Number tokens that keep a file parseable.
const FLOAT_TOKENS: &[&str] = &[
    "nan", "-nan", "inf", "-inf", "0.0", "-0.0", "-1.0", "1.0", "2.0", "0.5", "1e-12", "1e308",
    "-1e308", "5e-324", "1e-309", "1e39", "1e9", "1e12", "1e100", "0.001", "100.0", "1e5",
];
const INT_TOKENS: &[&str] = &[
    "0",
    "-1",
    "1",
    "2",
    "3",
    "7",
    "100",
    "65535",
    "65536",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "1000000",
    "1000000000",
];
const STR_TOKENS: &[&str] = &[
    "\"\"",
    "\"x\"",
    "\"a_b\"",
    "\"a b\"",
    "\"../..\"",
    "\"/\"",
    "\"nan\"",
    "\"\\u0000\"",
    "\"omni\"",
    "\"cardioid\"",
    "\"static\"",
    "\"dynamic\"",
    "\"loud\"",
    "\"bogus\"",
    "\"stretch4\"",
    "\"\u{e9}\u{e9}\"",
];

/// Replaces one value (or one element of an array value) by a token of the same kind.
fn typed_replace(rng: &mut Rng, lines: &mut [String], sep: char) {
    let candidates: Vec<usize> = (0..lines.len())
        .filter(|&k| lines[k].contains(sep) && !lines[k].trim_start().starts_with('#'))
        .collect();
    if candidates.is_empty() {
        return;
    }
    let k = *pick(rng, &candidates);
    let Some(p) = lines[k].find(sep) else { return };
    let (key, rest) = lines[k].split_at(p + 1);
    let val = rest.trim();
    let (val, comma) = match val.strip_suffix(',') {
        Some(v) => (v.trim(), ","),
        None => (val, ""),
    };
    let number = |rng: &mut Rng, v: &str| -> String {
        if v.contains(['.', 'e', 'E']) || v.contains("nan") || v.contains("inf") {
            pick(rng, FLOAT_TOKENS).to_string()
        } else if sep == ':' || chance(rng, 0.8) {
            pick(rng, INT_TOKENS).to_string()
        } else {
            pick(rng, FLOAT_TOKENS).to_string()
        }
    };
    let new = if val.starts_with('[') && val.ends_with(']') {
        let inner = &val[1..val.len() - 1];
        let mut items: Vec<String> = inner
            .split(',')
            .map(|x| x.trim().to_string())
            .filter(|x| !x.is_empty())
            .collect();
        if items.is_empty() || chance(rng, 0.15) {
            match rng.random_range(0..3) {
                0 => items.clear(),
                1 => items.push(items.first().cloned().unwrap_or_else(|| "1".into())),
                _ => {
                    items.pop();
                }
            }
        } else {
            let i = rng.random_range(0..items.len());
            items[i] = if items[i].starts_with('"') {
                pick(rng, STR_TOKENS).to_string()
            } else {
                number(rng, &items[i])
            };
        }
        format!("[{}]", items.join(", "))
    } else if val.starts_with('"') {
        pick(rng, STR_TOKENS).to_string()
    } else if val == "true" || val == "false" {
        if val == "true" {
            "false".into()
        } else {
            "true".into()
        }
    } else if val.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+')
        || val.contains("nan")
        || val.contains("inf")
    {
        number(rng, val)
    } else {
        pick(rng, FLOAT_TOKENS).to_string()
    };
    lines[k] = format!("{key} {new}{comma}");
}

/// One byte-level mutation inside `range` (a flip, a set byte, truncation, a deletion, an
/// insertion, a zeroed run, junk appended).
fn mutate_bytes(rng: &mut Rng, b: &mut Vec<u8>, range: std::ops::Range<usize>) {
    let hi = range.end.min(b.len());
    let lo = range.start.min(hi);
    if hi == lo {
        b.push(rng.random());
        return;
    }
    let at = rng.random_range(lo..hi);
    match rng.random_range(0..8) {
        0 | 1 => b[at] ^= 1 << rng.random_range(0..8),
        2 => b[at] = rng.random(),
        3 => b.truncate(at),
        4 => {
            let end = (at + rng.random_range(1..16)).min(b.len());
            b.drain(at..end);
        }
        5 => {
            let n = rng.random_range(1..8);
            for _ in 0..n {
                b.insert(at, rng.random());
            }
        }
        6 => {
            let end = (at + rng.random_range(1..64)).min(b.len());
            b[at..end].fill(*pick(rng, &[0u8, 0xff]));
        }
        _ => {
            let n = rng.random_range(1..64);
            b.extend((0..n).map(|_| rng.random::<u8>()));
        }
    }
}

// ---------------------------------------------------------------------------------------
// rir
// ---------------------------------------------------------------------------------------

use sneak_sim::{
    Absorption, Bands, Convention, Directivity, HighPass, Hybrid, Mic, Occluder, RandomIsm,
    RirOptions, RirSet, RirWorkspace, Room, Source,
};

fn rir_bands(rng: &mut Rng, w: f64) -> Bands {
    Bands(std::array::from_fn(|_| {
        if chance(rng, w / 4.0) {
            wild(rng)
        } else {
            rng.random::<f64>()
        }
    }))
}

fn rir_absorption(rng: &mut Rng, w: f64) -> Absorption {
    if chance(rng, w) {
        return Absorption::Scalar(*pick(
            rng,
            &[
                f64::NAN,
                -0.1,
                1.1,
                1.0 + 1e-12,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -1e-300,
            ],
        ));
    }
    match rng.random_range(0..10) {
        0..=6 => Absorption::Scalar(match rng.random_range(0..12) {
            0 => 0.0,
            1 => 1.0,
            2 => -0.0,
            3 => 1.0 - 1e-15,
            _ => rng.random::<f64>(),
        }),
        _ => Absorption::Bands(rir_bands(rng, w)),
    }
}

fn rir_dim(rng: &mut Rng, w: f64) -> f64 {
    if chance(rng, w) {
        *pick(
            rng,
            &[
                0.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                5e-324,
                1.3e-309,
                0.1 - 1e-12,
                0.099_999_999,
                1e4 + 1.0,
                1e308,
                f64::MIN_POSITIVE,
                1e5,
                -0.0,
                1e-3,
            ],
        )
    } else if chance(rng, 0.05) {
        *pick(rng, &[0.1, 0.1 + 1e-15, 0.100_001, 1e4, 1e3, 0.2, 100.0])
    } else {
        log_uniform(rng, 0.1, 30.0)
    }
}

fn rir_point(rng: &mut Rng, size: [f64; 3], w: f64) -> [f64; 3] {
    if chance(rng, w) {
        return match rng.random_range(0..3) {
            0 => std::array::from_fn(|a| {
                if chance(rng, 0.4) {
                    wild(rng)
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
            1 => std::array::from_fn(|a| {
                if chance(rng, 0.5) {
                    size[a] * (1.0 + 1e-9 + rng.random::<f64>())
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
            _ => std::array::from_fn(|a| {
                if chance(rng, 0.5) {
                    -1e-12
                } else {
                    rng.random::<f64>() * size[a]
                }
            }),
        };
    }
    match rng.random_range(0..20) {
        0..=16 => std::array::from_fn(|a| rng.random::<f64>() * size[a]),
        _ => std::array::from_fn(|a| match rng.random_range(0..3) {
            0 => 0.0,
            1 => size[a],
            _ => rng.random::<f64>() * size[a],
        }),
    }
}

fn unit_vec(rng: &mut Rng) -> [f64; 3] {
    let v: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>() * 2.0 - 1.0);
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt().max(1e-9);
    v.map(|x| x / n)
}

struct RirCase {
    room: Room,
    source: Source,
    mics: Vec<Mic>,
    opts: RirOptions,
}

impl std::fmt::Debug for RirCase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "room.size = {:?}", self.room.size)?;
        writeln!(f, "room.walls = {:?}", self.room.walls)?;
        for (i, o) in self.room.occluders.iter().enumerate() {
            writeln!(
                f,
                "room.occluders[{i}] = pose {:?}, half extents {:?}, transmission {:?}",
                o.pose,
                o.shape.as_cuboid().map(|c| c.half_extents),
                o.transmission
            )?;
        }
        writeln!(f, "source = {:?}", self.source)?;
        for (i, m) in self.mics.iter().enumerate() {
            writeln!(f, "mics[{i}] = {m:?}")?;
        }
        write!(f, "opts = {:?}", self.opts)
    }
}

/// A random case. Half the cases are meant to be valid (w = 0: sane ranges, boundary
/// positions, the smallest legal distances); in the other half each knob is wild with
/// probability w.
fn gen_rir(rng: &mut Rng, budget: f64) -> RirCase {
    let w = if chance(rng, 0.5) { 0.0 } else { 0.04 };
    let size = if chance(rng, 0.2) {
        let d = rir_dim(rng, w);
        [d, d, rir_dim(rng, w)]
    } else {
        [rir_dim(rng, w), rir_dim(rng, w), rir_dim(rng, w)]
    };
    let walls = if chance(rng, 0.4) {
        [rir_absorption(rng, w); 6]
    } else {
        std::array::from_fn(|_| rir_absorption(rng, w))
    };
    let fin = size.map(|l| {
        if l.is_finite() && l > 0.0 {
            l.min(1e4)
        } else {
            5.0
        }
    });
    let mut occluders = Vec::new();
    if chance(rng, 0.3) {
        for _ in 0..rng.random_range(1..4) {
            let center = rir_point(rng, fin, w);
            let he: [f64; 3] = std::array::from_fn(|_| {
                if chance(rng, w) {
                    *pick(
                        rng,
                        &[0.0, -1.0, f64::NAN, f64::INFINITY, 1e39, 1e-40, 1e30],
                    )
                } else {
                    log_uniform(rng, 0.01, 1.5)
                }
            });
            let yaw = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 7.0
            };
            let tr = if chance(rng, 0.5) {
                Bands::splat(rng.random::<f64>())
            } else {
                rir_bands(rng, w)
            };
            occluders.push(Occluder::cuboid(center, he, yaw, tr));
        }
    }
    let room = Room {
        size,
        walls,
        occluders,
    };
    let n_mics = if chance(rng, w) {
        *pick(rng, &[0, 64])
    } else {
        match rng.random_range(0..10) {
            0..=4 => 4,
            5 => 8,
            _ => rng.random_range(1..=8),
        }
    };
    let array_center = rir_point(rng, fin, w);
    let mics: Vec<Mic> = (0..n_mics)
        .map(|_| {
            let position = if chance(rng, 0.6) {
                let d = unit_vec(rng).map(|x| x * rng.random::<f64>() * 0.4);
                std::array::from_fn(|a| (array_center[a] + d[a]).clamp(0.0, fin[a]))
            } else {
                rir_point(rng, fin, w)
            };
            let p = if chance(rng, w) {
                *pick(rng, &[-0.1, 1.1, f64::NAN, f64::INFINITY, -1e-300])
            } else if chance(rng, 0.4) {
                *pick(rng, &[0.0, 0.25, 0.37, 0.5, 0.75, 1.0, -0.0])
            } else {
                rng.random::<f64>()
            };
            let az = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 12.0 - 6.0
            };
            let el = if chance(rng, w) {
                wild(rng)
            } else {
                rng.random::<f64>() * 3.2 - 1.6
            };
            let mut m = Mic::new(position, Directivity { p }, az, el);
            if chance(rng, w) {
                m.gain = wild(rng);
            } else if chance(rng, 0.15) {
                let g = rng.random::<f64>() * 2.0;
                m.gain = *pick(rng, &[0.0, 1e-300, 1e6, g]);
            }
            m
        })
        .collect();
    let mut src = rir_point(rng, fin, w);
    if !mics.is_empty() && chance(rng, 0.15) {
        let m = pick(rng, &mics).position;
        let d = if chance(rng, w * 5.0) {
            *pick(rng, &[0.0, 1e-300, 1e-12, 1e-6, 0.001, 0.009_999_9])
        } else {
            *pick(rng, &[0.010_000_001, 0.010_001, 0.011, 0.02, 0.05])
        };
        let u = unit_vec(rng);
        src = std::array::from_fn(|a| m[a] + u[a] * d);
    }
    if !room.occluders.is_empty() && chance(rng, w * 2.0) {
        let t = room.occluders[0].pose.translation;
        src = [t.x as f64, t.y as f64, t.z as f64];
    }
    let mut source = Source::omni(src);
    if chance(rng, 0.25) {
        let look = if chance(rng, w * 3.0) {
            *pick(
                rng,
                &[
                    [0.0; 3],
                    [f64::NAN, 0.0, 1.0],
                    [1e-300, 0.0, 0.0],
                    [1e200, 1e200, 0.0],
                    [f64::INFINITY, 0.0, 0.0],
                ],
            )
        } else {
            let u = unit_vec(rng);
            let k = *pick(rng, &[1.0, 1e-6, 1e6]);
            u.map(|x| x * k)
        };
        let p = if chance(rng, w) {
            wild(rng)
        } else {
            rng.random::<f64>()
        };
        source.directivity = Some((Directivity { p }, look));
    }
    let fs = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                -1.0,
                f64::NAN,
                f64::INFINITY,
                1.0,
                0.5,
                1e-300,
                1e12,
                1e308,
                3.0,
                1e6,
            ],
        )
    } else {
        match rng.random_range(0..10) {
            0..=6 => *pick(
                rng,
                &[8000.0, 16000.0, 22050.0, 44100.0, 44100.0, 48000.0, 96000.0],
            ),
            _ => log_uniform(rng, 100.0, 200_000.0),
        }
    };
    let c = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                f64::NAN,
                1e-3,
                1.0,
                1e8,
                1e308,
                -343.0,
                f64::INFINITY,
                1e-300,
            ],
        )
    } else {
        match rng.random_range(0..10) {
            0..=6 => 343.0,
            _ => log_uniform(rng, 50.0, 5000.0),
        }
    };
    let f = if fs.is_finite() && fs > 0.0 {
        fs
    } else {
        44100.0
    };
    let length_s = if chance(rng, w * 2.0) {
        *pick(
            rng,
            &[
                0.0,
                f64::NAN,
                1e-9,
                0.49 / f,
                1e3,
                1e308,
                -1.0,
                1e-300,
                f64::INFINITY,
            ],
        )
    } else if chance(rng, 0.05) {
        *pick(rng, &[1.0 / f, 0.5 / f, 2.0 / f, 100.0 / f])
    } else {
        log_uniform(rng, 1e-4, 0.3)
    };
    let max_order = match rng.random_range(0..10) {
        0..=4 => None,
        5..=7 => Some(rng.random_range(0..6)),
        _ => Some(*pick(
            rng,
            &[0, 1, 100, 1000, u32::MAX, u32::MAX - 1, 1 << 31],
        )),
    };
    let fd_taps = if chance(rng, w * 2.0) {
        *pick(rng, &[0, 1, 4097, usize::MAX, 1 << 40])
    } else {
        match rng.random_range(0..10) {
            0..=5 => *pick(rng, &[81, 33, 352, 17]),
            6..=8 => rng.random_range(2..200),
            _ => *pick(rng, &[2, 3, 4, 4095, 4096]),
        }
    };
    let random_ism = if chance(rng, 0.35) {
        let d = if chance(rng, w * 3.0) {
            *pick(rng, &[1.0001, f64::NAN, f64::INFINITY, -1e-9])
        } else if chance(rng, 0.1) {
            *pick(rng, &[0.0, 1.0, -0.0])
        } else {
            rng.random::<f64>() * 0.1
        };
        Some(RandomIsm {
            max_displacement_m: d,
            seed: rng.random(),
        })
    } else {
        None
    };
    let hybrid = if chance(rng, 0.45) {
        let t = if chance(rng, w * 3.0) {
            *pick(rng, &[f64::NAN, -1.0, f64::INFINITY, -1e-300])
        } else if chance(rng, 0.15) {
            *pick(rng, &[0.0, 1e-300, 1e-9, 5.0, 1e300, length_s])
        } else {
            rng.random::<f64>() * length_s.abs().min(1.0)
        };
        Some(Hybrid {
            transition_s: t,
            seed: rng.random(),
        })
    } else {
        None
    };
    let work_budget = if chance(rng, w) {
        *pick(rng, &[0.0, -1.0, f64::NAN, f64::INFINITY, 1e3, 1e-300])
    } else {
        budget
    };
    let opts = RirOptions {
        fs,
        c,
        length_s,
        max_order,
        convention: if chance(rng, 0.5) {
            Convention::RirGenerator
        } else {
            Convention::Pyroomacoustics
        },
        high_pass: if chance(rng, 0.5) {
            HighPass::None
        } else {
            HighPass::AllenBerkley
        },
        fd_taps,
        air_absorption: chance(rng, 0.3),
        random_ism,
        hybrid,
        frequency_dependent: chance(rng, 0.15),
        work_budget,
    };
    RirCase {
        room,
        source,
        mics,
        opts,
    }
}

fn check_rir(set: &RirSet, case: &RirCase) -> Res {
    if set.rirs.len() != case.mics.len() {
        return Res::Bad(format!(
            "{} RIRs for {} mics",
            set.rirs.len(),
            case.mics.len()
        ));
    }
    let n = case.opts.n_samples();
    for (m, r) in set.rirs.iter().enumerate() {
        if r.samples.len() != n {
            return Res::Bad(format!(
                "mic {m}: {} samples, expected {n}",
                r.samples.len()
            ));
        }
        if let Some(k) = r.samples.iter().position(|v| !v.is_finite()) {
            return Res::NonFinite(format!("mic {m} sample {k} = {}", r.samples[k]));
        }
        if !r.direct_delay_samples.is_finite() {
            return Res::NonFinite(format!(
                "mic {m} direct_delay_samples = {}",
                r.direct_delay_samples
            ));
        }
    }
    Res::Ok
}

fn run_rir(rng: &mut Rng, calls: &mut Calls, budget: f64) {
    let case = gen_rir(rng, budget);
    if calls.verbose {
        calls.desc = format!("{case:?}");
        println!("{}", calls.desc);
    }
    let fresh = calls.probe("sneak_sim::compute_rir", || {
        match sneak_sim::compute_rir(&case.room, &case.source, &case.mics, &case.opts) {
            Ok(set) => match check_rir(&set, &case) {
                Res::Ok => {
                    FRESH.with(|f| *f.borrow_mut() = Some(set));
                    Res::Ok
                }
                r => r,
            },
            Err(e) => err(&e),
        }
    });
    if chance(rng, 0.1) {
        let other = gen_rir(rng, budget);
        let fresh_set = FRESH.with(|f| f.borrow_mut().take());
        calls.probe("sneak_sim::compute_rir_into (reused workspace)", || {
            let mut ws = RirWorkspace::new();
            let mut out = RirSet {
                fs: 0.0,
                rirs: Vec::new(),
            };
            let _ = sneak_sim::compute_rir_into(
                &mut ws,
                &other.room,
                &other.source,
                &other.mics,
                &other.opts,
                &mut out,
            );
            match sneak_sim::compute_rir_into(
                &mut ws,
                &case.room,
                &case.source,
                &case.mics,
                &case.opts,
                &mut out,
            ) {
                Ok(()) => match (&fresh, &fresh_set) {
                    (Res::Ok, Some(f)) if *f != out => {
                        Res::Bad("a reused workspace gave a different RIR set".into())
                    }
                    (Res::Ok, _) => check_rir(&out, &case),
                    _ => Res::Bad(format!("accepted after a fresh call gave {fresh:?}")),
                },
                Err(e) => match fresh {
                    Res::Err(..) => err(&e),
                    _ => Res::Bad(format!("refused ({e}) after a fresh call gave {fresh:?}")),
                },
            }
        });
    } else {
        FRESH.with(|f| f.borrow_mut().take());
    }
}

thread_local! {
    static FRESH: RefCell<Option<RirSet>> = const { RefCell::new(None) };
}

// ---------------------------------------------------------------------------------------
// config
// ---------------------------------------------------------------------------------------

/// The first non-finite float in a serialisable value, as a TOML path.
fn first_non_finite<T: serde::Serialize>(v: &T) -> Option<String> {
    fn walk(v: &serde_json::Value, path: &str) -> Option<String> {
        match v {
            serde_json::Value::Null => Some(path.to_string()),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => {
                o.iter().find_map(|(k, x)| walk(x, &format!("{path}.{k}")))
            }
            _ => None,
        }
    }
    // serde_json writes NaN and ±inf as null; Option::None is skipped or null as well, so
    // only report a null that is a float in the TOML form too.
    let j = serde_json::to_value(v).ok()?;
    let t = toml::Value::try_from(v).ok();
    fn toml_bad(v: &toml::Value, path: &str) -> Option<String> {
        match v {
            toml::Value::Float(f) if !f.is_finite() => Some(format!("{path} = {f}")),
            toml::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, x)| toml_bad(x, &format!("{path}[{i}]"))),
            toml::Value::Table(t) => t
                .iter()
                .find_map(|(k, x)| toml_bad(x, &format!("{path}.{k}"))),
            _ => None,
        }
    }
    match t {
        Some(t) => toml_bad(&t, ""),
        None => walk(&j, "").map(|p| format!("{p} = null (NaN or inf?)")),
    }
}

fn run_config(rng: &mut Rng, calls: &mut Calls) {
    static BASE: OnceLock<String> = OnceLock::new();
    let base = BASE.get_or_init(sneak_gen::config::default_config_text);
    let bytes = if chance(rng, 0.03) {
        base.clone().into_bytes()
    } else if chance(rng, 0.05) {
        // A small file of a few random lines of the default.
        let lines: Vec<&str> = base.lines().collect();
        let mut s = String::new();
        for _ in 0..rng.random_range(1..6) {
            s.push_str(lines[rng.random_range(0..lines.len())]);
            s.push('\n');
        }
        mutate_text(rng, &s, '=', TOML_TOKENS)
    } else {
        mutate_text(rng, base, '=', TOML_TOKENS)
    };
    let text = String::from_utf8_lossy(&bytes).into_owned();
    if calls.verbose {
        calls.desc = text.clone();
        println!("---- config ----\n{text}\n----");
    }
    let mut accepted = None;
    calls.probe("sneak_gen::config::GenConfig::from_toml_str", || {
        match sneak_gen::config::GenConfig::from_toml_str(&text, Path::new("fuzz.toml")) {
            Ok(cfg) => {
                let r = match first_non_finite(&cfg) {
                    Some(p) => Res::NonFinite(format!("accepted config holds {p}")),
                    None => Res::Ok,
                };
                accepted = Some(cfg);
                r
            }
            Err(e) => err(&e),
        }
    });
    let Some(cfg) = accepted else { return };
    calls.probe("sneak_gen::config::GenConfig::validate", || {
        match cfg.validate() {
            Ok(()) => Res::Ok,
            Err(e) => Res::Bad(format!("from_toml_str accepted what validate refuses: {e}")),
        }
    });
    calls.probe("sneak_gen::plan::plan", || {
        let plan = sneak_gen::plan::plan(&cfg);
        match plan
            .iter()
            .find(|r| !r.length_s.is_finite() || r.length_s < 0.0)
        {
            Some(r) => Res::NonFinite(format!("recording {} has length_s {}", r.index, r.length_s)),
            None => Res::Ok,
        }
    });
    let seed = rng.random::<u64>();
    calls.probe(
        "sneak_scenes::Scene::sample",
        || match sneak_scenes::Scene::sample(&cfg.scene, seed) {
            Ok(scene) => match first_non_finite(&scene) {
                Some(p) => Res::NonFinite(format!("sampled scene holds {p}")),
                None => Res::Ok,
            },
            Err(e) => err(&e),
        },
    );
}

// ---------------------------------------------------------------------------------------
// layout
// ---------------------------------------------------------------------------------------

fn run_layout(rng: &mut Rng, calls: &mut Calls) {
    use sneak_scenes::{MicLayout, MicPerturbation, RobotPose, StretchGeometry};
    let (_, base) = *pick(rng, &sneak_scenes::layout::PRESETS);
    let bytes = if chance(rng, 0.03) {
        base.as_bytes().to_vec()
    } else {
        mutate_text(rng, base, '=', TOML_TOKENS)
    };
    let text = String::from_utf8_lossy(&bytes).into_owned();
    if calls.verbose {
        calls.desc = text.clone();
        println!("---- layout ----\n{text}\n----");
    }
    let robot = StretchGeometry::RE1;
    let mut accepted = None;
    calls.probe(
        "sneak_scenes::MicLayout::from_toml_str",
        || match MicLayout::from_toml_str(&text, "fuzz.toml", &robot) {
            Ok(l) => {
                let r = match first_non_finite(&l) {
                    Some(p) => Res::NonFinite(format!("accepted layout holds {p}")),
                    None => Res::Ok,
                };
                accepted = Some(l);
                r
            }
            Err(e) => err(&e),
        },
    );
    let Some(layout) = accepted else { return };
    let pose = RobotPose {
        x_m: rng.random::<f64>() * 10.0,
        y_m: rng.random::<f64>() * 10.0,
        yaw_rad: rng.random::<f64>() * 7.0 - 3.5,
    };
    let n = layout.len();
    let jitter = MicPerturbation {
        gains_db: (0..n).map(|_| rng.random::<f64>() * 6.0 - 3.0).collect(),
        position_jitter_m: (0..n)
            .map(|_| std::array::from_fn(|_| rng.random::<f64>() * 0.01))
            .collect(),
        look_jitter_rad: (0..n)
            .map(|_| [rng.random::<f64>() * 0.1, rng.random::<f64>() * 0.1])
            .collect(),
    };
    calls.probe("sneak_scenes::MicLayout::world_mics", || {
        let w = layout.world_mics(pose, &jitter);
        if w.len() != n {
            return Res::Bad(format!("{} world mics for {n} mics", w.len()));
        }
        match first_non_finite(&w) {
            Some(p) => Res::NonFinite(format!("world mics hold {p}")),
            None => Res::Ok,
        }
    });
    calls.probe(
        "sneak_scenes::MicLayout::to_toml_string (round trip)",
        || match layout.to_toml_string() {
            Ok(t) => match MicLayout::from_toml_str(&t, "round-trip.toml", &robot) {
                Ok(back) if back == layout => Res::Ok,
                Ok(_) => Res::Bad("the layout does not round-trip through TOML".into()),
                Err(e) => Res::Bad(format!("its own TOML is refused: {e}")),
            },
            Err(e) => err(&e),
        },
    );
}

// ---------------------------------------------------------------------------------------
// wav
// ---------------------------------------------------------------------------------------

/// A WAV file's bytes, written by hand so that every header field can be anything.
#[allow(clippy::too_many_arguments)]
fn wav_bytes(
    tag: u16,
    channels: u16,
    rate: u32,
    bits: u16,
    data: &[u8],
    extensible: bool,
    list_chunk: bool,
) -> Vec<u8> {
    let block_align = (channels as u32 * bits as u32).div_ceil(8) as u16;
    let byte_rate = rate.wrapping_mul(block_align as u32);
    let mut fmt = Vec::new();
    let tag_field = if extensible { 0xFFFE } else { tag };
    fmt.extend_from_slice(&tag_field.to_le_bytes());
    fmt.extend_from_slice(&channels.to_le_bytes());
    fmt.extend_from_slice(&rate.to_le_bytes());
    fmt.extend_from_slice(&byte_rate.to_le_bytes());
    fmt.extend_from_slice(&block_align.to_le_bytes());
    fmt.extend_from_slice(&bits.to_le_bytes());
    if extensible {
        fmt.extend_from_slice(&22u16.to_le_bytes());
        fmt.extend_from_slice(&bits.to_le_bytes()); // valid bits
        let mask: u32 = if channels >= 32 {
            u32::MAX
        } else {
            (1u32 << channels) - 1
        };
        fmt.extend_from_slice(&mask.to_le_bytes());
        // KSDATAFORMAT_SUBTYPE_PCM / _IEEE_FLOAT: {0000000X-0000-0010-8000-00aa00389b71}
        fmt.extend_from_slice(&(tag as u32).to_le_bytes());
        fmt.extend_from_slice(&[
            0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xaa, 0x00, 0x38, 0x9b, 0x71,
        ]);
    }
    let mut body = Vec::new();
    body.extend_from_slice(b"WAVE");
    body.extend_from_slice(b"fmt ");
    body.extend_from_slice(&(fmt.len() as u32).to_le_bytes());
    body.extend_from_slice(&fmt);
    if list_chunk {
        body.extend_from_slice(b"LIST");
        body.extend_from_slice(&10u32.to_le_bytes());
        body.extend_from_slice(b"INFOISFT\0\0");
    }
    body.extend_from_slice(b"data");
    body.extend_from_slice(&(data.len() as u32).to_le_bytes());
    body.extend_from_slice(data);
    if data.len() % 2 == 1 {
        body.push(0);
    }
    let mut out = Vec::with_capacity(body.len() + 8);
    out.extend_from_slice(b"RIFF");
    out.extend_from_slice(&(body.len() as u32).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

/// What a generated WAV was meant to be, before mutation.
#[derive(Debug, Clone, Copy)]
struct WavSpec {
    channels: u16,
    rate: u32,
    bits: u16,
    float: bool,
    frames: usize,
    extensible: bool,
}

/// A valid WAV of the given spec with random content (float files sometimes hold NaN/inf).
fn gen_valid_wav(rng: &mut Rng, spec: WavSpec, special: bool) -> Vec<u8> {
    let n = spec.frames * spec.channels as usize;
    let bps = (spec.bits as usize).div_ceil(8);
    let mut data = Vec::with_capacity(n * bps);
    for k in 0..n {
        let x = (rng.random::<f64>() * 2.0 - 1.0) * 0.5 * (1.0 + (k as f64 * 0.01).sin());
        if spec.float {
            let v = if special && chance(rng, 0.02) {
                *pick(
                    rng,
                    &[
                        f32::NAN,
                        f32::INFINITY,
                        f32::NEG_INFINITY,
                        f32::MAX,
                        f32::MIN_POSITIVE,
                        1e-45,
                        -0.0,
                        1e30,
                    ],
                )
            } else {
                x as f32
            };
            data.extend_from_slice(&v.to_le_bytes());
        } else {
            let full = (1i64 << (spec.bits - 1)) as f64;
            let v = (x * full).clamp(-full, full - 1.0) as i64;
            let v = if spec.bits == 8 {
                (v + 128) as u64
            } else {
                v as u64
            };
            data.extend_from_slice(&v.to_le_bytes()[..bps]);
        }
    }
    let tag = if spec.float { 3 } else { 1 };
    wav_bytes(
        tag,
        spec.channels,
        spec.rate,
        spec.bits,
        &data,
        spec.extensible,
        chance(rng, 0.1),
    )
}

fn gen_wav_spec(rng: &mut Rng) -> WavSpec {
    let (bits, float) = *pick(
        rng,
        &[
            (32, true),
            (32, true),
            (16, false),
            (24, false),
            (32, false),
            (8, false),
        ],
    );
    let channels = match rng.random_range(0..20) {
        0..=6 => 1,
        7..=13 => 4,
        14..=17 => rng.random_range(1..=8),
        _ => *pick(rng, &[2, 3, 16, 64]),
    };
    let rate = match rng.random_range(0..20) {
        0..=9 => 44100,
        10..=16 => *pick(rng, &[8000, 16000, 22050, 32000, 48000, 96000]),
        _ => *pick(rng, &[1, 7, 100, 1000, 11025, 44101, 192000, 384000]),
    };
    let frames = match rng.random_range(0..10) {
        0 => *pick(rng, &[0, 1, 2, 3]),
        1..=6 => rng.random_range(4..2000),
        _ => rng.random_range(2000..20000),
    };
    WavSpec {
        channels,
        rate,
        bits,
        float,
        frames,
        extensible: chance(rng, 0.1),
    }
}

/// Header and data mutations of a WAV file.
fn mutate_wav(rng: &mut Rng, b: &mut Vec<u8>, spec: WavSpec) {
    let n_mut = 1 + (0..4).take_while(|_| chance(rng, 0.4)).count();
    let fmt_at = 20usize; // offset of the format tag in a canonical header
    for _ in 0..n_mut {
        let set = |b: &mut Vec<u8>, at: usize, v: &[u8]| {
            if b.len() >= at + v.len() {
                b[at..at + v.len()].copy_from_slice(v);
            }
        };
        match rng.random_range(0..13) {
            0 => {
                let at = rng.random_range(0..=b.len());
                b.truncate(at);
            }
            1 => {
                let hdr = 44.min(b.len());
                mutate_bytes(rng, b, 0..hdr);
            }
            2 => {
                let len = b.len();
                mutate_bytes(rng, b, 0..len);
            }
            3 => set(
                b,
                fmt_at + 2,
                &pick(rng, &[0u16, 1, 2, 9, 255, 256, 65535]).to_le_bytes(),
            ),
            4 => set(
                b,
                fmt_at + 4,
                &pick(rng, &[0u32, 1, 7, 44100, 48000, 65536, 1 << 31, u32::MAX]).to_le_bytes(),
            ),
            5 => set(
                b,
                fmt_at + 14,
                &pick(
                    rng,
                    &[0u16, 1, 4, 7, 8, 12, 16, 20, 24, 31, 32, 33, 48, 64, 65535],
                )
                .to_le_bytes(),
            ),
            6 => set(
                b,
                fmt_at + 12,
                &pick(rng, &[0u16, 1, 3, 5, 65535]).to_le_bytes(),
            ),
            7 => set(
                b,
                fmt_at,
                &pick(rng, &[0u16, 1, 2, 3, 6, 7, 0xFFFE, 0xFFFF]).to_le_bytes(),
            ),
            8 => {
                // The data chunk's size: zero, odd, too large, huge.
                if let Some(p) = find(b, b"data") {
                    let real = (b.len() - p - 8) as u32;
                    let v = *pick(
                        rng,
                        &[
                            0,
                            1,
                            real.wrapping_add(1),
                            real.wrapping_sub(1),
                            real.wrapping_mul(2),
                            u32::MAX,
                            u32::MAX - 3,
                            1 << 30,
                        ],
                    );
                    set(b, p + 4, &v.to_le_bytes());
                }
            }
            9 => set(b, 4, &pick(rng, &[0u32, 4, 36, u32::MAX]).to_le_bytes()),
            10 => {
                // NaN/inf patterns over a few samples.
                if let Some(p) = find(b, b"data") {
                    let start = p + 8;
                    if b.len() >= start + 4 {
                        for _ in 0..rng.random_range(1..4) {
                            let at = start + 4 * rng.random_range(0..(b.len() - start) / 4);
                            let pat: u32 = *pick(
                                rng,
                                &[
                                    0x7FC0_0000,
                                    0x7F80_0000,
                                    0xFF80_0000,
                                    0x7FFF_FFFF,
                                    0xFFFF_FFFF,
                                    0x7F7F_FFFF,
                                ],
                            );
                            if at + 4 <= b.len() {
                                b[at..at + 4].copy_from_slice(&pat.to_le_bytes());
                            }
                        }
                    }
                }
            }
            11 => {
                // Wrong rate and channel count together, sizes consistent.
                let ch: u16 = *pick(rng, &[1, 2, 3, 4, 5, 8]);
                let rate: u32 = *pick(rng, &[8000, 22050, 44100, 48000, 1]);
                let bits = spec.bits;
                set(b, fmt_at + 2, &ch.to_le_bytes());
                set(b, fmt_at + 4, &rate.to_le_bytes());
                let ba = (ch as u32 * bits as u32).div_ceil(8);
                set(b, fmt_at + 8, &(rate * ba).to_le_bytes());
                set(b, fmt_at + 12, &(ba as u16).to_le_bytes());
            }
            _ => {
                let n = rng.random_range(1..100);
                b.extend((0..n).map(|_| rng.random::<u8>()));
            }
        }
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn check_channels(chans: &[Vec<f32>]) -> Res {
    if let Some(l) = chans.first().map(Vec::len)
        && chans.iter().any(|c| c.len() != l)
    {
        return Res::Bad("channels of different lengths".into());
    }
    for (c, ch) in chans.iter().enumerate() {
        if let Some(k) = ch.iter().position(|v| !v.is_finite()) {
            return Res::NonFinite(format!("accepted audio: channel {c} frame {k} = {}", ch[k]));
        }
    }
    Res::Ok
}

/// The WAV of one wav input (also used for dataset clips).
fn gen_wav(rng: &mut Rng) -> (Vec<u8>, WavSpec, bool) {
    let spec = gen_wav_spec(rng);
    let mut b = {
        let special = chance(rng, 0.3);
        gen_valid_wav(rng, spec, special)
    };
    let mutated = chance(rng, 0.75);
    if mutated {
        mutate_wav(rng, &mut b, spec);
    }
    (b, spec, mutated)
}

fn run_wav(rng: &mut Rng, calls: &mut Calls, dir: &Path) {
    let (bytes, spec, mutated) = gen_wav(rng);
    if calls.verbose {
        calls.desc = format!(
            "{spec:?} mutated={mutated} {} bytes: header {:02x?}",
            bytes.len(),
            &bytes[..bytes.len().min(80)]
        );
        println!("{}", calls.desc);
    }
    let name = *pick(rng, &["noise.wav", "step.WAV", "a.wav"]);
    let path = dir.join(name);
    if std::fs::write(&path, &bytes).is_err() {
        return;
    }
    calls.probe(
        "sneak_gen::io::read_wav",
        || match sneak_gen::io::read_wav(&path) {
            Ok(a) => check_channels(&a.channels),
            Err(e) => err(&e),
        },
    );
    calls.probe(
        "sneak_train::audio::wav_info",
        || match sneak_train::audio::wav_info(&path) {
            Ok(_) => Res::Ok,
            Err(e) => err(&e),
        },
    );
    calls.probe(
        "sneak_train::audio::read_wav",
        || match sneak_train::audio::read_wav(&path) {
            Ok(a) => check_channels(&a.channels),
            Err(e) => err(&e),
        },
    );
    let fs = *pick(rng, &[44100.0, 44100.0, 48000.0, 16000.0]);
    calls.probe("sneak_footsteps::sound::read_wav_mono", || {
        match sneak_footsteps::sound::read_wav_mono(&path, fs) {
            Ok(s) => check_channels(&[s]),
            Err(e) => err(&e),
        }
    });
    if chance(rng, 0.25) {
        let seed: u64 = rng.random();
        calls.probe("sneak_footsteps::sound::SampleBank::load + draw", || {
            match sneak_footsteps::sound::SampleBank::load(dir, fs) {
                Ok(bank) => {
                    let mut r = Rng::seed_from_u64(seed);
                    for style in sneak_footsteps::Style::ALL {
                        let s = bank.draw(style, &mut r);
                        let c = check_channels(&[s]);
                        if !matches!(c, Res::Ok) {
                            return c;
                        }
                    }
                    Res::Ok
                }
                Err(e) => err(&e),
            }
        });
    }
    if chance(rng, 0.25) {
        let mics = if chance(rng, 0.8) {
            spec.channels as usize
        } else {
            rng.random_range(1..5)
        };
        calls.probe(
            "sneak_gen::noise::NoiseBank::load",
            || match sneak_gen::noise::NoiseBank::load(dir, mics, 44_100) {
                Ok(bank) => {
                    for r in &bank.recordings {
                        let c = check_channels(r);
                        if !matches!(c, Res::Ok) {
                            return c;
                        }
                    }
                    Res::Ok
                }
                Err(e) => err(&e),
            },
        );
    }
}

// ---------------------------------------------------------------------------------------
// dataset
// ---------------------------------------------------------------------------------------

fn base_csv(rng: &mut Rng) -> (String, Vec<String>) {
    let mut s = String::from("path,person,centerpoint_x,depth,emptycond,classes\n");
    let mut paths = Vec::new();
    let room = *pick(rng, &["synth-00", "synth-01", "lab"]);
    for _ in 0..rng.random_range(1..7) {
        let robot = *pick(rng, &["static", "dynamic"]);
        let take = rng.random_range(0..3);
        let idx = rng.random_range(0..200);
        if chance(rng, 0.7) {
            let (style, class) = *pick(
                rng,
                &[("still", 1), ("sneaky", 2), ("normal", 3), ("loud", 4)],
            );
            let p = format!(
                "20240101_{room}_p{}_{style}_{robot}_{take}_{idx}",
                rng.random_range(0..3)
            );
            let _ = writeln!(
                s,
                "{p},1,{:.3},{:.3},20240101_{room}_empty_{robot},{class}",
                rng.random::<f64>() * 1440.0,
                0.3 + rng.random::<f64>() * 5.0
            );
            paths.push(p);
        } else {
            let p = format!("20240101_{room}_empty_{robot}_{take}_{idx}");
            let _ = writeln!(s, "{p},0,-1,-1,20240101_{room}_empty_{robot},0");
            paths.push(p);
        }
    }
    (s, paths)
}

fn clip_wav(rng: &mut Rng) -> Vec<u8> {
    if chance(rng, 0.3) {
        return gen_wav(rng).0;
    }
    let spec = WavSpec {
        channels: 4,
        rate: 44100,
        bits: 32,
        float: true,
        frames: rng.random_range(1..4000),
        extensible: false,
    };
    let special = chance(rng, 0.2);
    gen_valid_wav(rng, spec, special)
}

fn run_dataset(rng: &mut Rng, calls: &mut Calls, dir: &Path) {
    use sneak_train::data::{AugBank, CLIP_SAMPLES, read_clip, read_csv};
    let (csv, paths) = base_csv(rng);
    let bytes = if chance(rng, 0.05) {
        csv.clone().into_bytes()
    } else {
        mutate_text(rng, &csv, ',', CSV_TOKENS)
    };
    if calls.verbose {
        calls.desc = String::from_utf8_lossy(&bytes).into_owned();
        println!("---- data.csv ----\n{}\n----", calls.desc);
    }
    if std::fs::write(dir.join("data.csv"), &bytes).is_err() {
        return;
    }
    for p in paths.iter().take(2) {
        let d = dir.join(p);
        if std::fs::create_dir_all(&d).is_ok() {
            let _ = std::fs::write(d.join("audio.wav"), clip_wav(rng));
        }
    }
    let threshold = if chance(rng, 0.05) {
        *pick(rng, &[f32::NAN, f32::INFINITY, -1.0, 0.0])
    } else {
        1.5
    };
    let mut clips = Vec::new();
    calls.probe("sneak_train::data::read_csv", || {
        match read_csv(dir, threshold) {
            Ok(c) => {
                let bad = c.iter().enumerate().find_map(|(i, k)| {
                    [
                        ("theta", k.theta),
                        ("centerpoint_x", k.centerpoint_x),
                        ("depth", k.depth),
                        ("far", k.far),
                        ("class", k.class),
                    ]
                    .into_iter()
                    .find(|(_, v)| !v.is_finite())
                    .map(|(f, v)| format!("row {}: {f} = {v}", i + 1))
                });
                clips = c;
                match bad {
                    Some(b) => Res::NonFinite(format!("accepted clip: {b}")),
                    None => Res::Ok,
                }
            }
            Err(e) => err(&e),
        }
    });
    let mut to_read: Vec<String> = clips.iter().take(2).map(|c| c.path.clone()).collect();
    if to_read.is_empty() {
        to_read.push(paths[0].clone());
    }
    for p in to_read {
        calls.probe("sneak_train::data::read_clip", || {
            match read_clip(dir, &p) {
                Ok(a) => {
                    if a.channels.iter().any(|c| c.len() != CLIP_SAMPLES) {
                        return Res::Bad(format!(
                            "clip of {} frames, expected {CLIP_SAMPLES}",
                            a.len()
                        ));
                    }
                    check_channels(&a.channels)
                }
                Err(e) => err(&e),
            }
        });
    }
    if chance(rng, 0.1) {
        let empty = dir.join("empty");
        if std::fs::create_dir_all(&empty).is_err() {
            return;
        }
        let aug = "path,length\nroom_empty_static.wav,25.0\n";
        let aug = if chance(rng, 0.8) {
            mutate_text(rng, aug, ',', CSV_TOKENS)
        } else {
            aug.as_bytes().to_vec()
        };
        let _ = std::fs::write(empty.join("empty_aug.csv"), aug);
        let _ = std::fs::write(empty.join("room_empty_static.wav"), clip_wav(rng));
        let kind = sneak_train::features::FeatureKind::default();
        calls.probe("sneak_train::data::AugBank::load", || {
            match AugBank::load(&empty, kind, 4) {
                Ok(Some(b)) => {
                    for p in &b.profiles {
                        if let Some(k) = p.iter().position(|v| !v.is_finite()) {
                            return Res::NonFinite(format!("profile value {k} = {}", p[k]));
                        }
                    }
                    Res::Ok
                }
                Ok(None) => Res::Ok,
                Err(e) => err(&e),
            }
        });
    }
}

// ---------------------------------------------------------------------------------------
// checkpoint
// ---------------------------------------------------------------------------------------

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::{Device, Tensor};
use sneak_train::model::{ModelConfig, ModelKind, Net, NetSpec};

struct Finite(Option<String>);
impl ModuleVisitor for Finite {
    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.0.is_some() {
            return;
        }
        let data = param.val().into_data();
        if let Some((k, v)) = data.iter::<f32>().enumerate().find(|(_, v)| !v.is_finite()) {
            self.0 = Some(format!(
                "a parameter of shape {:?} holds {v} at {k}",
                data.shape()
            ));
        }
    }
}

fn check_net(net: &Net) -> Res {
    let mut f = Finite(None);
    net.visit(&mut f);
    match f.0 {
        Some(m) => Res::NonFinite(format!("loaded weights: {m}")),
        None => Res::Ok,
    }
}

fn small_spec(mics: usize, in_channels: usize) -> NetSpec {
    NetSpec {
        model: ModelConfig {
            kind: ModelKind::Small,
            ..Default::default()
        },
        mics,
        in_channels,
    }
}

/// The base record (small, 2 mics, 2 channels, seed 1) and the run files around it.
struct CkptBase {
    record: Vec<u8>,
    config_json: String,
    net_json: String,
}

fn make_ckpt_base(tmp: &Path) -> CkptBase {
    let d = Device::flex();
    d.seed(1);
    let spec = small_spec(2, 2);
    let net = spec.init(&d);
    let p = tmp.join("base.bpk");
    net.into_record().save(&p).expect("save the base record");
    let record = std::fs::read(&p).expect("read the base record");
    let cfg = sneak_train::config::ExperimentConfig {
        model: spec.model.clone(),
        ..Default::default()
    };
    let meta = sneak_train::training::RunMeta {
        spec,
        features: sneak_train::features::FeatureKind::default(),
        pos_weight: 1.0,
        train_rooms: vec!["synth-00".into()],
        test_rooms: vec!["synth-01".into()],
    };
    CkptBase {
        record,
        config_json: serde_json::to_string_pretty(&cfg).expect("config json"),
        net_json: serde_json::to_string_pretty(&meta).expect("net json"),
    }
}

fn mutate_record(rng: &mut Rng, base: &[u8]) -> Vec<u8> {
    let mut b = base.to_vec();
    match rng.random_range(0..10) {
        0 => b.truncate(rng.random_range(0..b.len())),
        1 => b.clear(),
        2 => {
            b = (0..rng.random_range(1..4096))
                .map(|_| rng.random())
                .collect()
        }
        3..=5 => {
            // The header and tensor table live at the front.
            for _ in 0..rng.random_range(1..6) {
                let hi = 512.min(b.len());
                mutate_bytes(rng, &mut b, 0..hi);
            }
        }
        _ => {
            for _ in 0..rng.random_range(1..8) {
                let len = b.len();
                mutate_bytes(rng, &mut b, 0..len);
            }
        }
    }
    b
}

fn run_checkpoint(rng: &mut Rng, calls: &mut Calls, dir: &Path, base: &CkptBase) {
    let d = Device::flex();
    if chance(rng, 0.5) {
        let bytes = if chance(rng, 0.1) {
            base.record.clone()
        } else {
            mutate_record(rng, &base.record)
        };
        let spec = match rng.random_range(0..10) {
            0 => small_spec(4, 2),
            1 => small_spec(2, 1),
            2 => NetSpec {
                model: ModelConfig {
                    kind: ModelKind::Small,
                    small_widths: vec![16, 16],
                    ..Default::default()
                },
                mics: 2,
                in_channels: 2,
            },
            _ => small_spec(2, 2),
        };
        if calls.verbose {
            calls.desc = format!(
                "record of {} bytes (base {}), into {spec:?}",
                bytes.len(),
                base.record.len()
            );
            println!("{}", calls.desc);
        }
        let p = dir.join("model.bpk");
        if std::fs::write(&p, &bytes).is_err() {
            return;
        }
        calls.probe("sneak_train::training::load_weights", || {
            match sneak_train::training::load_weights(spec.init(&d), &p) {
                Ok(net) => check_net(&net),
                Err(e) => err(&e),
            }
        });
    } else {
        let mut config = base.config_json.clone().into_bytes();
        let mut net = base.net_json.clone().into_bytes();
        let mut record = base.record.clone();
        match rng.random_range(0..10) {
            0..=3 => net = mutate_text(rng, &base.net_json, ':', JSON_TOKENS),
            4..=6 => config = mutate_text(rng, &base.config_json, ':', JSON_TOKENS),
            7 => record = mutate_record(rng, &base.record),
            8 => {
                net = mutate_text(rng, &base.net_json, ':', JSON_TOKENS);
                config = mutate_text(rng, &base.config_json, ':', JSON_TOKENS);
            }
            _ => {}
        }
        let in_ckpt = chance(rng, 0.2);
        if calls.verbose {
            calls.desc = format!(
                "---- net.json ----\n{}\n---- config.json ----\n{}\n---- record {} bytes, in checkpoint/: {in_ckpt}",
                String::from_utf8_lossy(&net),
                String::from_utf8_lossy(&config),
                record.len()
            );
            println!("{}", calls.desc);
        }
        let _ = std::fs::write(dir.join("config.json"), &config);
        let _ = std::fs::write(dir.join("net.json"), &net);
        let w = if in_ckpt {
            let _ = std::fs::create_dir_all(dir.join("checkpoint"));
            dir.join("checkpoint").join("model.bpk")
        } else {
            dir.join("model.bpk")
        };
        let _ = std::fs::write(w, &record);
        calls.probe(
            "sneak_train::training::load_run",
            || match sneak_train::training::load_run(dir, &d) {
                Ok(run) => check_net(&run.net),
                Err(e) => err(&e),
            },
        );
    }
}

// ---------------------------------------------------------------------------------------
// The campaign
// ---------------------------------------------------------------------------------------

#[derive(Default, Clone)]
struct EntryStats {
    calls: u64,
    ok: u64,
    err: u64,
    panics: u64,
    non_finite: u64,
    bad: u64,
    /// Error class → (count, one example).
    classes: BTreeMap<String, (u64, String)>,
}

#[derive(Default, Clone)]
struct TargetStats {
    inputs: u64,
    max_ms: f64,
    total_ms: f64,
    entries: BTreeMap<&'static str, EntryStats>,
}

#[derive(Debug, Clone)]
struct Failure {
    target: Target,
    index: u64,
    entry: &'static str,
    what: String,
}

struct Ctx {
    seed: u64,
    budget: f64,
    tmp: PathBuf,
    ckpt: OnceLock<CkptBase>,
}

fn run_input(ctx: &Ctx, t: Target, i: u64, verbose: bool) -> (Calls, f64) {
    let token = NEXT_TOKEN.fetch_add(1, Ordering::Relaxed);
    let start = Instant::now();
    IN_FLIGHT
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(token, (t, i, start));
    let mut rng = input_rng(ctx.seed, t, i);
    let mut calls = Calls {
        verbose,
        ..Default::default()
    };
    let dir = ctx.tmp.join(format!("{}-{i}", t.name()));
    let harness = catch_unwind(AssertUnwindSafe(|| {
        if t != Target::Rir && t != Target::Config && t != Target::Layout {
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).expect("create the input's folder");
        }
        match t {
            Target::Rir => run_rir(&mut rng, &mut calls, ctx.budget),
            Target::Config => run_config(&mut rng, &mut calls),
            Target::Layout => run_layout(&mut rng, &mut calls),
            Target::Wav => run_wav(&mut rng, &mut calls, &dir),
            Target::Dataset => run_dataset(&mut rng, &mut calls, &dir),
            Target::Checkpoint => {
                let base = ctx.ckpt.get_or_init(|| make_ckpt_base(&ctx.tmp));
                run_checkpoint(&mut rng, &mut calls, &dir, base)
            }
        }
    }));
    if let Err(p) = harness {
        calls
            .list
            .push(("(fuzz harness)", Res::Panic(panic_message(&*p))));
    }
    let _ = std::fs::remove_dir_all(&dir);
    IN_FLIGHT
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .remove(&token);
    DONE.fetch_add(1, Ordering::Relaxed);
    (calls, start.elapsed().as_secs_f64() * 1e3)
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
    let jobs: Vec<(Target, u64)> = {
        // Interleave targets so a slow one does not end up alone at the end.
        let mut v = Vec::with_capacity(total as usize);
        let maxn = counts.iter().map(|c| c.1).max().unwrap_or(0);
        for k in 0..maxn {
            for &(t, n) in &counts {
                // Spread target t's n inputs evenly over 0..maxn.
                let a = k * n / maxn.max(1);
                let b = (k + 1) * n / maxn.max(1);
                for i in a..b {
                    v.push((t, i));
                }
            }
        }
        v
    };
    type Acc = (BTreeMap<Target, TargetStats>, Vec<Failure>);
    let merge = |mut a: Acc, b: Acc| -> Acc {
        for (t, s) in b.0 {
            let e = a.0.entry(t).or_default();
            e.inputs += s.inputs;
            e.max_ms = e.max_ms.max(s.max_ms);
            e.total_ms += s.total_ms;
            for (name, es) in s.entries {
                let x = e.entries.entry(name).or_default();
                x.calls += es.calls;
                x.ok += es.ok;
                x.err += es.err;
                x.panics += es.panics;
                x.non_finite += es.non_finite;
                x.bad += es.bad;
                for (c, (n, ex)) in es.classes {
                    let y = x.classes.entry(c).or_insert((0, ex));
                    y.0 += n;
                }
            }
        }
        a.1.extend(b.1);
        a
    };
    let (stats, mut failures) = jobs
        .par_iter()
        .with_max_len(1)
        .fold(Acc::default, |mut acc, &(t, i)| {
            let (calls, ms) = run_input(&ctx, t, i, false);
            let ts = acc.0.entry(t).or_default();
            ts.inputs += 1;
            ts.max_ms = ts.max_ms.max(ms);
            ts.total_ms += ms;
            for (entry, r) in calls.list {
                let es = ts.entries.entry(entry).or_default();
                es.calls += 1;
                let fail = |what: String| Failure {
                    target: t,
                    index: i,
                    entry,
                    what,
                };
                match r {
                    Res::Ok => es.ok += 1,
                    Res::Err(class, msg) => {
                        es.err += 1;
                        es.classes.entry(class).or_insert((0, msg)).0 += 1;
                    }
                    Res::Panic(m) => {
                        es.panics += 1;
                        acc.1.push(fail(format!("PANIC: {m}")));
                    }
                    Res::NonFinite(m) => {
                        es.non_finite += 1;
                        acc.1.push(fail(format!("NON-FINITE: {m}")));
                    }
                    Res::Bad(m) => {
                        es.bad += 1;
                        acc.1.push(fail(format!("BAD OUTPUT: {m}")));
                    }
                }
            }
            acc
        })
        .reduce(Acc::default, merge);
    let wall = t0.elapsed().as_secs_f64();
    failures.sort_by_key(|f| (f.target, f.index));

    // Report.
    println!();
    println!(
        "{:<10} {:<50} {:>8} {:>8} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "target", "entry point", "inputs", "calls", "ok", "errors", "panic", "nonfin", "bad"
    );
    let mut tot = EntryStats::default();
    let mut tot_inputs = 0;
    for (t, s) in &stats {
        tot_inputs += s.inputs;
        let mut first = true;
        for (name, e) in &s.entries {
            println!(
                "{:<10} {:<50} {:>8} {:>8} {:>8} {:>7} {:>6} {:>6} {:>6}",
                if first { t.name() } else { "" },
                name,
                if first {
                    s.inputs.to_string()
                } else {
                    String::new()
                },
                e.calls,
                e.ok,
                e.err,
                e.panics,
                e.non_finite,
                e.bad
            );
            first = false;
            tot.calls += e.calls;
            tot.ok += e.ok;
            tot.err += e.err;
            tot.panics += e.panics;
            tot.non_finite += e.non_finite;
            tot.bad += e.bad;
            if args.verbose {
                for (c, (n, ex)) in &e.classes {
                    let ex: String = ex.replace('\n', " ⏎ ").chars().take(160).collect();
                    println!("{:<10}   {:>8} × {c}: {ex}", "", n);
                }
            }
        }
        println!(
            "{:<10} {:<50} mean {:.2} ms, slowest {:.0} ms per input",
            "",
            "",
            s.total_ms / s.inputs.max(1) as f64,
            s.max_ms
        );
    }
    println!(
        "{:<10} {:<50} {:>8} {:>8} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "TOTAL", "", tot_inputs, tot.calls, tot.ok, tot.err, tot.panics, tot.non_finite, tot.bad
    );
    println!(
        "hangs (> {:.0} s): 0; wall time {:.1} s on {} threads ({:.0} inputs/s); seed {}",
        args.hang_s,
        wall,
        rayon::current_num_threads(),
        tot_inputs as f64 / wall,
        args.seed
    );
    if !failures.is_empty() {
        println!("\n{} failing calls:", failures.len());
        for f in failures.iter().take(60) {
            println!("  {} #{} {}: {}", f.target.name(), f.index, f.entry, f.what);
            println!(
                "      replay: cargo run --release -p sneak-tests --bin sneak-fuzz -- --seed {} --target {} --only {}",
                args.seed,
                f.target.name(),
                f.index
            );
        }
        if failures.len() > 60 {
            println!("  … and {} more", failures.len() - 60);
        }
        let _ = std::io::stdout().flush();
        std::process::exit(1);
    }
}
