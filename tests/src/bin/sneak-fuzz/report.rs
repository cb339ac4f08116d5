//! What the calls of one input did (`Res`, `Calls`), the quiet panic hook, the hang
//! watchdog and the final per-target table.

use crate::campaign::{EntryStats, Failure, Target, TargetStats};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// What one call of an entry point did.
#[derive(Debug, Clone)]
pub(crate) enum Res {
    Ok,
    /// A typed error: (class, message).
    Err(String, String),
    Panic(String),
    NonFinite(String),
    Bad(String),
}

/// The calls made for one input.
#[derive(Default)]
pub(crate) struct Calls {
    pub(crate) list: Vec<(&'static str, Res)>,
    pub(crate) verbose: bool,
    /// Human description of the input (only filled with --only).
    pub(crate) desc: String,
}

impl Calls {
    /// Runs `f` under catch_unwind and records its result as entry point `entry`.
    pub(crate) fn probe(&mut self, entry: &'static str, f: impl FnOnce() -> Res) -> Res {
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
pub(crate) fn err<E: std::fmt::Debug + std::fmt::Display>(e: &E) -> Res {
    let dbg = format!("{e:?}");
    let class: String = dbg.split(['{', '(', ' ']).next().unwrap_or("?").to_string();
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

pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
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

pub(crate) fn install_quiet_panic_hook() {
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
pub(crate) static IN_FLIGHT: Mutex<BTreeMap<u64, (Target, u64, Instant)>> =
    Mutex::new(BTreeMap::new());
pub(crate) static NEXT_TOKEN: AtomicU64 = AtomicU64::new(0);
pub(crate) static DONE: AtomicU64 = AtomicU64::new(0);
pub(crate) static SEED: OnceLock<u64> = OnceLock::new();

pub(crate) fn start_watchdog(hang: Duration, total: u64) {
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

/// Prints the per-target table, the totals and the failing calls with their replay commands.
pub(crate) fn print_report(
    stats: &BTreeMap<Target, TargetStats>,
    failures: &[Failure],
    seed: u64,
    hang_s: f64,
    wall: f64,
    verbose: bool,
) {
    println!();
    println!(
        "{:<10} {:<50} {:>8} {:>8} {:>8} {:>7} {:>6} {:>6} {:>6}",
        "target", "entry point", "inputs", "calls", "ok", "errors", "panic", "nonfin", "bad"
    );
    let mut tot = EntryStats::default();
    let mut tot_inputs = 0;
    for (t, s) in stats {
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
            if verbose {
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
        hang_s,
        wall,
        rayon::current_num_threads(),
        tot_inputs as f64 / wall,
        seed
    );
    if !failures.is_empty() {
        println!("\n{} failing calls:", failures.len());
        for f in failures.iter().take(60) {
            println!("  {} #{} {}: {}", f.target.name(), f.index, f.entry, f.what);
            println!(
                "      replay: cargo run --release -p sneak-tests --bin sneak-fuzz -- --seed {} --target {} --only {}",
                seed,
                f.target.name(),
                f.index
            );
        }
        if failures.len() > 60 {
            println!("  … and {} more", failures.len() - 60);
        }
    }
}
