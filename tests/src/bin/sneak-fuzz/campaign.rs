//! The campaign's inputs: the targets, the rng of each input, running one input under the
//! harness and folding all of them into per-target statistics.

use crate::checkpoint::{CkptBase, make_ckpt_base, run_checkpoint};
use crate::config::run_config;
use crate::dataset::run_dataset;
use crate::layout::run_layout;
use crate::mutate::Rng;
use crate::report::{Calls, DONE, IN_FLIGHT, NEXT_TOKEN, Res, panic_message};
use crate::rir::run_rir;
use crate::wav::run_wav;
use rand::SeedableRng;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::OnceLock;
use std::sync::atomic::Ordering;
use std::time::Instant;

#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Target {
    Rir,
    Config,
    Layout,
    Wav,
    Dataset,
    Checkpoint,
}

impl Target {
    pub(crate) const ALL: [Target; 6] = [
        Target::Rir,
        Target::Config,
        Target::Layout,
        Target::Wav,
        Target::Dataset,
        Target::Checkpoint,
    ];
    pub(crate) fn name(self) -> &'static str {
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
    pub(crate) fn weight(self) -> u64 {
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

/// The rng of input `i` of target `t`: a function of (seed, t, i) only.
fn input_rng(seed: u64, t: Target, i: u64) -> Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&t.id().to_le_bytes());
    key[16..24].copy_from_slice(&i.to_le_bytes());
    key[24..].copy_from_slice(b"sneakfuz");
    Rng::from_seed(key)
}

#[derive(Default, Clone)]
pub(crate) struct EntryStats {
    pub(crate) calls: u64,
    pub(crate) ok: u64,
    pub(crate) err: u64,
    pub(crate) panics: u64,
    pub(crate) non_finite: u64,
    pub(crate) bad: u64,
    /// Error class → (count, one example).
    pub(crate) classes: BTreeMap<String, (u64, String)>,
}

#[derive(Default, Clone)]
pub(crate) struct TargetStats {
    pub(crate) inputs: u64,
    pub(crate) max_ms: f64,
    pub(crate) total_ms: f64,
    pub(crate) entries: BTreeMap<&'static str, EntryStats>,
}

#[derive(Debug, Clone)]
pub(crate) struct Failure {
    pub(crate) target: Target,
    pub(crate) index: u64,
    pub(crate) entry: &'static str,
    pub(crate) what: String,
}

pub(crate) struct Ctx {
    pub(crate) seed: u64,
    pub(crate) budget: f64,
    pub(crate) tmp: PathBuf,
    pub(crate) ckpt: OnceLock<CkptBase>,
}

pub(crate) fn run_input(ctx: &Ctx, t: Target, i: u64, verbose: bool) -> (Calls, f64) {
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

/// Runs `counts` inputs per target on the rayon pool, interleaved, and gathers the
/// statistics and the failures (sorted by target and index).
pub(crate) fn run_campaign(
    ctx: &Ctx,
    counts: &[(Target, u64)],
    total: u64,
) -> (BTreeMap<Target, TargetStats>, Vec<Failure>) {
    let jobs: Vec<(Target, u64)> = {
        // Interleave targets so a slow one does not end up alone at the end.
        let mut v = Vec::with_capacity(total as usize);
        let maxn = counts.iter().map(|c| c.1).max().unwrap_or(0);
        for k in 0..maxn {
            for &(t, n) in counts {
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
            let (calls, ms) = run_input(ctx, t, i, false);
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
    failures.sort_by_key(|f| (f.target, f.index));
    (stats, failures)
}
