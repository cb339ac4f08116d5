//! [`compute_rir`]: the image-source method of Allen & Berkley (1979) for a shoebox.
//!
//! For every image inside the sphere of radius `c · length_s` around the mic array (see
//! [`crate::details::image`]) and every mic, the arrival at `τ = r/c · fs` (+ the
//! convention's delay) with amplitude `A · Π β_w^{n_w} · D_mic · D_src · T_occ / r` is added
//! through the tabulated windowed-sinc kernel ([`crate::details::fdelay`]). Broadband walls
//! use one lane; per-band walls, occluders or air absorption use eight lanes (seven bands)
//! recombined by the crossover ([`crate::details::crossover`]).
//!
//! **Parallelism and determinism.** The x-images are cut into a fixed number of slabs of
//! about equal work; each slab renders all mics into its own buffer and the buffers are
//! summed in slab order. The partition depends only on the geometry, so the result is
//! bit-identical for any rayon thread count.

use crate::band::{AIR_ATTENUATION_20C, Bands, N_BANDS};
use crate::cost::{MAX_MEMORY_BYTES, RirCost, dist};
use crate::details::crossover::Crossover;
use crate::details::fdelay::FdKernel;
use crate::details::hpf;
use crate::details::image::{AxisImage, axis_images, slab_bounds};
use crate::details::tail::MicDecays;
use crate::error::{Result, SimError};
use crate::hybrid::{LateField, TailPlan};
use crate::mic::Mic;
use crate::options::{HighPass, RirOptions};
use crate::rir::{Rir, RirSet};
use crate::room::Room;
use crate::slab::{Ctx, MicCtx, render_slab};
use crate::source::Source;
use rayon::prelude::*;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Slabs for the broadband (1-lane) render.
const SLABS_SCALAR: usize = 8;
/// Slabs for the per-band (8-lane) render: fewer, since each buffer is 8× larger.
const SLABS_BANDS: usize = 4;
/// Samples of crossover output kept past the last image in hybrid mode (46 ms at 44.1 kHz):
/// the zero-phase band filters ring for ≈ ±20 ms.
const CROSSOVER_RING: usize = 2048;
/// Smallest accepted source–mic distance (m): 1 cm, about a capsule's size. Closer, the
/// point source's 1/r amplitude diverges and a mic's pattern has no meaning.
pub const MIN_SOURCE_MIC_DISTANCE_M: f64 = 0.01;

/// Reusable scratch space for [`compute_rir_into`]: image lists, per-slab buffers, the
/// kernel table and the crossover plans. Keep one per thread in hot loops.
#[derive(Debug, Default)]
pub struct RirWorkspace {
    xs: Vec<AxisImage>,
    ys: Vec<AxisImage>,
    zs: Vec<AxisImage>,
    bounds: Vec<usize>,
    slabs: Vec<Vec<f32>>,
    lanes: Vec<[f32; 8]>,
    air: Vec<[f32; 8]>,
    air_key: Option<[u64; 3]>,
    crossover: Option<Crossover>,
    kernel: Option<Arc<FdKernel>>,
    /// The mics' tail envelopes of the last calls (the same mics hear every source).
    decays: MicDecays,
    tail_time: Duration,
}

impl RirWorkspace {
    /// An empty workspace (buffers grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Time spent on hybrid diffuse tails (planning and adding) by the calls that used this
    /// workspace: `sneak-gen bench` reports it apart from the image sources.
    pub fn tail_time(&self) -> Duration {
        self.tail_time
    }
}

/// One job of [`compute_rir_batch`].
#[derive(Debug, Clone, Copy)]
pub struct RirJob<'a> {
    /// The room.
    pub room: &'a Room,
    /// The source.
    pub source: Source,
    /// The mics.
    pub mics: &'a [Mic],
}

/// Computes the RIR from `source` to every mic of `mics` in `room`.
///
/// ```
/// use sneak_sim::prelude::*;
/// let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.3, SPEED_OF_SOUND_M_S).unwrap();
/// let mics = [Mic::omni([3.0, 2.5, 1.0])];
/// let set = compute_rir(&room, &Source::omni([1.5, 4.0, 1.2]), &mics, &RirOptions::default()).unwrap();
/// assert_eq!(set.rirs[0].samples.len(), 22050);
/// ```
pub fn compute_rir(
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
) -> Result<RirSet> {
    let mut ws = RirWorkspace::new();
    let mut out = RirSet {
        fs_hz: opts.fs_hz,
        rirs: Vec::new(),
    };
    compute_rir_into(&mut ws, room, source, mics, opts, &mut out)?;
    Ok(out)
}

/// Computes many RIR sets in parallel (rayon). The result is identical for any thread count.
pub fn compute_rir_batch(jobs: &[RirJob<'_>], opts: &RirOptions) -> Result<Vec<RirSet>> {
    jobs.par_iter()
        .map_init(RirWorkspace::new, |ws, job| {
            let mut out = RirSet {
                fs_hz: opts.fs_hz,
                rirs: Vec::new(),
            };
            compute_rir_into(ws, job.room, &job.source, job.mics, opts, &mut out).map(|_| out)
        })
        .collect()
}

/// Validates every input, then checks the estimated work against `opts.work_budget`; the
/// first problem found is returned.
pub fn validate(room: &Room, source: &Source, mics: &[Mic], opts: &RirOptions) -> Result<()> {
    validated_cost(room, source, mics, opts).map(|_| ())
}

/// [`validate`], returning the cost estimate it checked (the extent of the images reuses it).
fn validated_cost(
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
) -> Result<RirCost> {
    opts.validate()?;
    room.validate()?;
    source.validate()?;
    room.check_point("source.position_m", source.position_m)?;
    for (i, m) in mics.iter().enumerate() {
        m.validate(&format!("mics[{i}]"))?;
        room.check_point(&format!("mics[{i}].position_m"), m.position_m)?;
        let d = dist(m.position_m, source.position_m);
        if d < MIN_SOURCE_MIC_DISTANCE_M {
            return Err(SimError::SourceAtMic {
                source_position: source.position_m,
                mic: i,
                mic_position: m.position_m,
                distance_m: d,
                min_m: MIN_SOURCE_MIC_DISTANCE_M,
            });
        }
    }
    let cost = RirCost::estimate(room, source, mics, opts);
    if !(cost.work <= opts.work_budget) {
        return Err(SimError::TooLarge {
            field: format!(
                "estimated work ({:.3e} images x {} mics x {} taps x {} lanes + {} samples; \
                 from opts.length_s, opts.fs_hz, opts.c_m_s, room.size_m, mics)",
                cost.images,
                mics.len(),
                cost.fd_taps,
                cost.lanes,
                cost.samples
            ),
            value: cost.work,
            limit: opts.work_budget,
        });
    }
    if !(cost.memory_bytes <= MAX_MEMORY_BYTES) {
        return Err(SimError::TooLarge {
            field: format!(
                "estimated memory in bytes ({} mics x {} samples x {} lanes; from opts.length_s, opts.fs_hz, mics)",
                mics.len(),
                cost.samples,
                cost.lanes
            ),
            value: cost.memory_bytes,
            limit: MAX_MEMORY_BYTES,
        });
    }
    Ok(cost)
}

/// Like [`compute_rir`], reusing `ws` and the sample buffers already in `out`.
///
/// Three steps: [`Extent::of`] decides how far the images reach; [`render_images`] sums them
/// into one buffer per mic (slabs in parallel, reduced in a fixed order); [`finish_mic`] turns
/// each mic's buffer into its RIR (crossover, the hybrid tail of [`crate::hybrid`], high-pass).
pub fn compute_rir_into(
    ws: &mut RirWorkspace,
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
    out: &mut RirSet,
) -> Result<()> {
    compute(ws, room, source, mics, opts, out, None)
}

/// The early part of a hybrid RIR set, and per mic the [`LateField`] its diffuse tail would
/// carry, without drawing the tail: for renderers that synthesise the reverberant field of a
/// stationary source (a fan, an air vent) as noise of that spectrum instead of convolving
/// the source with a long, random tail.
///
/// Each RIR holds the images up to the transition plus the crossover's ringing (≈ 50 ms +
/// 2,048 samples at 44.1 kHz), high-passed like the full RIR; the samples equal the full
/// RIR's up to the transition (the high-pass aside). The tail's mean pulse level, a
/// component far below 125 Hz, is not in the late field. Needs `opts.hybrid`.
pub fn compute_early_rir_into(
    ws: &mut RirWorkspace,
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
    out: &mut RirSet,
    late: &mut Vec<LateField>,
) -> Result<()> {
    if opts.hybrid.is_none() {
        return Err(SimError::MissingOption {
            field: "opts.hybrid",
            reason: "the early part and the late field are split at the hybrid transition",
        });
    }
    late.clear();
    compute(ws, room, source, mics, opts, out, Some(late))
}

fn compute(
    ws: &mut RirWorkspace,
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
    out: &mut RirSet,
    mut late: Option<&mut Vec<LateField>>,
) -> Result<()> {
    let cost = validated_cost(room, source, mics, opts)?;
    out.fs_hz = opts.fs_hz;
    if mics.is_empty() {
        // Nothing to render. The work estimate counts image × mic pairs, so it is 0 here;
        // enumerating the images anyway took 14 s for a 0.7 × 0.12 × 0.3 m room
        // (sneak-fuzz, rir seed 9 input 5261).
        out.rirs.clear();
        return Ok(());
    }
    let ext = Extent::of(room, mics, opts, &cost);
    render_images(ws, &ext, room, source, mics, opts);
    out.rirs.resize_with(mics.len(), || Rir {
        fs_hz: opts.fs_hz,
        samples: Vec::new(),
        direct_delay_samples: 0.0,
    });
    let planning = Instant::now();
    let tail = opts.hybrid.map(|h| {
        let images = (ext.t_end, ext.lanes, ext.delay);
        TailPlan::new(room, source, opts, images, ext.freq_dep, h.seed)
    });
    let RirWorkspace {
        slabs,
        lanes,
        crossover,
        decays,
        tail_time,
        ..
    } = ws;
    if tail.is_some() {
        *tail_time += planning.elapsed();
    }
    let acc = &slabs[0];
    let per_mic = ext.n_buf * ext.lanes;
    for (m, (rir, mic)) in out.rirs.iter_mut().zip(mics).enumerate() {
        let buf = &acc[m * per_mic..(m + 1) * per_mic];
        let late_field = late.as_mut().map(|_| LateField::default());
        let (spent, late_field) = finish_mic(
            rir,
            m,
            mic,
            buf,
            (lanes, crossover, decays),
            &ext,
            source,
            opts,
            tail.as_ref(),
            late_field,
        );
        *tail_time += spent;
        if let (Some(l), Some(f)) = (late.as_mut(), late_field) {
            l.push(f);
        }
    }
    Ok(())
}

/// How far the images of one call reach and how they are stored, from the options alone.
struct Extent {
    /// Output length (samples).
    n: usize,
    /// Samples the images can reach: all of them, or in hybrid mode the transition plus the
    /// kernel's half-width (the tail is added later, straight into the output).
    n_buf: usize,
    /// Arrival time (samples) past which images stop: the end, or the hybrid transition.
    t_end: f64,
    /// fs / c (samples per metre).
    fs_over_c: f64,
    /// The convention's delay (samples).
    delay: f64,
    /// Whether walls, air or options make the response band-dependent (8 lanes).
    freq_dep: bool,
    /// 1 (broadband) or 8 (seven bands + padding).
    lanes: usize,
    /// Centre (m) and radius (m) of the sphere of images kept.
    center: [f64; 3],
    radius: f64,
    /// Rough image × mic count, for the slab count only.
    est: f64,
}

impl Extent {
    /// From the inputs and their [`RirCost`] (which bounds the sphere of images).
    fn of(room: &Room, mics: &[Mic], opts: &RirOptions, cost: &RirCost) -> Extent {
        let n = opts.n_samples();
        let freq_dep = opts.frequency_dependent
            || opts.air_absorption
            || room.is_frequency_dependent()
            || mics.iter().any(|m| m.bands.is_some());
        let t_end = match opts.hybrid {
            Some(h) => (h.transition_s * opts.fs_hz).min(n as f64),
            None => n as f64,
        };
        let n_buf = match opts.hybrid {
            Some(_) => (t_end.ceil().max(0.0) as usize + opts.fd_taps / 2 + 2).min(n),
            None => n,
        };
        let radius = cost.radius_m;
        // The slab partition only needs a rough size (the volume ratio; the work budget was
        // checked in `validate` with a rigorous bound). Kept as is: it fixes the summation order.
        let mut est =
            4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / room.volume() * mics.len() as f64;
        if let Some(o) = opts.max_order {
            // Images of order ≤ N: 1 + 2N(2N² + 3N + 4)/3 (the L1 "diamond").
            let o = o as f64;
            est =
                est.min((1.0 + 2.0 * o * (2.0 * o * o + 3.0 * o + 4.0) / 3.0) * mics.len() as f64);
        }
        Extent {
            n,
            n_buf,
            t_end,
            fs_over_c: opts.fs_hz / opts.c_m_s,
            delay: opts.convention.delay_samples(opts.fd_taps),
            freq_dep,
            lanes: if freq_dep { 8 } else { 1 },
            center: cost.center_m,
            radius,
            est,
        }
    }
}

/// Sums every image into `ws.slabs[0]`: `mics × n_buf × lanes` floats, mic-major.
fn render_images(
    ws: &mut RirWorkspace,
    ext: &Extent,
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
) {
    let Extent {
        n_buf,
        fs_over_c,
        delay,
        lanes,
        center,
        radius,
        ..
    } = *ext;
    let kernel = match &ws.kernel {
        Some(k) if k.taps == opts.fd_taps => k.clone(),
        _ => ws.kernel.insert(FdKernel::shared(opts.fd_taps)).clone(),
    };
    let s = source.position_m;
    let max_order = opts.max_order.unwrap_or(u32::MAX);
    fill_axis_images(ws, room, s, center, radius, max_order);
    let (gx, gy, gz) = axis_gains(room, &ws.xs, &ws.ys, &ws.zs);
    if opts.air_absorption {
        air_table(ws, n_buf, delay, fs_over_c);
    }
    let amp0 = opts.convention.amplitude();
    let ctx = Ctx {
        ys: &ws.ys,
        zs: &ws.zs,
        zabs2: ws
            .zs
            .iter()
            .map(|e| (e.coord - center[2]).powi(2))
            .collect(),
        gx,
        gy,
        gz,
        mics: mics
            .iter()
            .map(|m| MicCtx {
                pos: m.position_m,
                look: m.look(),
                p: m.directivity.p,
                amp: amp0 * m.gain,
                bands: m.bands.map(|b| (b.p, b.gain)),
            })
            .collect(),
        src: s,
        src_dir: source.unit_look().map(|(d, l)| (d.p, l)),
        center,
        r2: radius * radius,
        n: n_buf,
        fs_over_c,
        delay,
        tau_max: ext.t_end,
        max_order,
        jitter: opts
            .random_ism
            .map(|r| (r.max_displacement_m, r.seed))
            .filter(|r| r.0 > 0.0),
        kernel: &kernel,
        room,
        air: if opts.air_absorption { &ws.air } else { &[] },
        lanes,
    };

    // Fewer slabs for small image sets (e.g. hybrid): less buffer zeroing and reduction. The
    // count depends only on the geometry, never on the thread count.
    let max_slabs = if lanes == 1 {
        SLABS_SCALAR
    } else {
        SLABS_BANDS
    };
    let k = ((ext.est / 100_000.0).ceil() as usize).clamp(2, max_slabs);
    slab_bounds(&ws.xs, center[0], ctx.r2, k, &mut ws.bounds);
    let per_slab = mics.len() * n_buf * lanes;
    ws.slabs.resize_with(k, Vec::new);
    render_slabs(&ctx, &ws.xs, &ws.bounds, per_slab, &mut ws.slabs);
    reduce_slabs(&mut ws.slabs);
}

/// The image lists along x, y and z into `ws.xs`, `ws.ys`, `ws.zs`, each cut to the sphere
/// of images kept and to `max_order`.
fn fill_axis_images(
    ws: &mut RirWorkspace,
    room: &Room,
    s: [f64; 3],
    center: [f64; 3],
    radius: f64,
    max_order: u32,
) {
    axis_images(
        s[0],
        room.size_m[0],
        center[0],
        radius,
        max_order,
        &mut ws.xs,
    );
    axis_images(
        s[1],
        room.size_m[1],
        center[1],
        radius,
        max_order,
        &mut ws.ys,
    );
    axis_images(
        s[2],
        room.size_m[2],
        center[2],
        radius,
        max_order,
        &mut ws.zs,
    );
}

/// Per image along one axis, its reflection gain per band.
type AxisGains = Vec<[f64; N_BANDS]>;

/// Per-axis reflection gain per band of each image: the low wall's reflection to the power
/// of its bounces off that wall times the high wall's to the power of its own.
fn axis_gains(
    room: &Room,
    xs: &[AxisImage],
    ys: &[AxisImage],
    zs: &[AxisImage],
) -> (AxisGains, AxisGains, AxisGains) {
    let beta: Vec<Bands> = room.walls.iter().map(|w| w.reflection()).collect();
    let gains = |list: &[AxisImage], a: usize| -> Vec<[f64; N_BANDS]> {
        list.iter()
            .map(|e| {
                std::array::from_fn(|b| {
                    beta[2 * a].0[b].powi(e.n_lo as i32) * beta[2 * a + 1].0[b].powi(e.n_hi as i32)
                })
            })
            .collect()
    };
    (gains(xs, 0), gains(ys, 1), gains(zs, 2))
}

/// Renders each slab of x-images (`bounds[i]..bounds[i + 1]`) into its own zeroed buffer of
/// `per_slab` floats, in parallel.
fn render_slabs(
    ctx: &Ctx<'_>,
    xs: &[AxisImage],
    bounds: &[usize],
    per_slab: usize,
    slabs: &mut [Vec<f32>],
) {
    slabs.par_iter_mut().enumerate().for_each(|(i, buf)| {
        buf.clear();
        buf.resize(per_slab, 0.0);
        render_slab(ctx, &xs[bounds[i]..bounds[i + 1]], bounds[i], buf);
    });
}

/// Fixed-order reduction into slab 0: each chunk adds slabs 1, 2, … in turn, so the sum's
/// order never depends on the thread count.
fn reduce_slabs(slabs: &mut [Vec<f32>]) {
    let (first, rest) = slabs.split_at_mut(1);
    first[0]
        .par_chunks_mut(4096)
        .enumerate()
        .for_each(|(c, chunk)| {
            let off = c * 4096;
            for other in rest.iter() {
                let len = chunk.len();
                for (a, b) in chunk.iter_mut().zip(&other[off..off + len]) {
                    *a += *b;
                }
            }
        });
}

/// Air attenuation by arrival sample into `ws.air` (all mics share r = (τ − delay) c / fs);
/// one-sample resolution is a relative error below m c / (2 fs) ≈ 2e-6 at 8 kHz. Depends on
/// (length, delay, fs/c) only: rebuilt only when one of them changes.
fn air_table(ws: &mut RirWorkspace, n_buf: usize, delay: f64, fs_over_c: f64) {
    let key = [n_buf as u64, delay.to_bits(), fs_over_c.to_bits()];
    if ws.air_key == Some(key) {
        return;
    }
    ws.air.clear();
    let step = 1.0 / fs_over_c;
    ws.air.extend((0..=n_buf).map(|i| {
        let r = (i as f64 - delay).max(0.0) * step;
        let mut a = [0.0f32; 8];
        for (ab, att) in a.iter_mut().zip(&AIR_ATTENUATION_20C.0[..N_BANDS]) {
            *ab = (-0.5 * att * r).exp() as f32;
        }
        a
    }));
    ws.air_key = Some(key);
}

/// Mic `m`'s RIR from its image buffer `buf` (`n_buf × lanes`): one lane as is, or the bands
/// recombined by the crossover (whose zero-phase ringing, ≈ ±20 ms, may run past the last
/// image); then the hybrid tail — or, given `late`, only the tail's [`LateField`], the RIR
/// cut after the images' ringing — and the high-pass. Returns the time the tail took.
#[allow(clippy::too_many_arguments)] // one mic's share of the call: each argument is one input
fn finish_mic(
    rir: &mut Rir,
    m: usize,
    mic: &Mic,
    buf: &[f32],
    (lanes, crossover, decays): (&mut Vec<[f32; 8]>, &mut Option<Crossover>, &mut MicDecays),
    ext: &Extent,
    source: &Source,
    opts: &RirOptions,
    tail: Option<&TailPlan>,
    mut late: Option<LateField>,
) -> (Duration, Option<LateField>) {
    let (n, n_buf) = (ext.n, ext.n_buf);
    rir.fs_hz = opts.fs_hz;
    rir.direct_delay_samples = dist(mic.position_m, source.position_m) * ext.fs_over_c + ext.delay;
    rir.samples.clear();
    rir.samples.resize(n, 0.0);
    if ext.lanes == 1 {
        rir.samples[..n_buf].copy_from_slice(buf);
    } else {
        lanes.clear();
        lanes.extend(buf.chunks_exact(8).map(|c| std::array::from_fn(|l| c[l])));
        if crossover
            .as_ref()
            .is_none_or(|c| !c.fits(n_buf, opts.fs_hz))
        {
            *crossover = Some(Crossover::new(n_buf, opts.fs_hz));
        }
        if let Some(cx) = crossover.as_mut() {
            let end = (n_buf + CROSSOVER_RING).min(n);
            cx.apply(lanes, &mut rir.samples[..end]);
        }
    }
    let adding = Instant::now();
    match (tail, late.as_mut()) {
        (Some(t), Some(l)) => {
            *l = t.late_field(rir, mic, buf, opts, decays);
            rir.samples.truncate((n_buf + CROSSOVER_RING).min(n));
        }
        (Some(t), None) => t.add(rir, m, mic, buf, opts, decays),
        (None, _) => {}
    }
    let tail_time = adding.elapsed();
    if opts.high_pass == HighPass::AllenBerkley {
        hpf::allen_berkley(&mut rir.samples, opts.fs_hz);
    }
    (tail_time, late)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by sneak-fuzz (rir, seed 9, input 5261): with no mics the estimated work is 0,
    /// so the budget let through a request whose ~10⁹ images were then enumerated for
    /// nothing (14 s). It now returns an empty set at once.
    #[test]
    fn no_mics_gives_an_empty_set_without_enumerating_images() {
        let room = Room::shoebox([0.7155, 0.1198, 0.3013], 0.136);
        let opts = RirOptions {
            fs_hz: 96_000.0,
            c_m_s: 1049.5,
            length_s: 0.2795,
            fd_taps: 124,
            work_budget: 2e7,
            ..Default::default()
        };
        let t = std::time::Instant::now();
        let set = compute_rir(&room, &Source::omni([0.1956, 0.0498, 0.0449]), &[], &opts).unwrap();
        assert!(set.rirs.is_empty());
        assert!(t.elapsed().as_secs_f64() < 1.0, "{:?}", t.elapsed());
    }
}
