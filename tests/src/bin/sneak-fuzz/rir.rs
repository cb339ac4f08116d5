//! Fuzzes `sneak_sim::compute_rir` and `compute_rir_into` (reused workspace) on generated rooms.

use crate::mutate::{Rng, chance};
use crate::report::{Calls, Res, err};
use crate::rir_gen::gen_rir;
use sneak_sim::{Mic, RirOptions, RirSet, RirWorkspace, Room, Source};
use std::cell::RefCell;

pub(crate) struct RirCase {
    pub(crate) room: Room,
    pub(crate) source: Source,
    pub(crate) mics: Vec<Mic>,
    pub(crate) opts: RirOptions,
}

impl std::fmt::Debug for RirCase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "room.size_m = {:?}", self.room.size_m)?;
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

pub(crate) fn run_rir(rng: &mut Rng, calls: &mut Calls, budget: f64) {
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
                fs_hz: 0.0,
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
