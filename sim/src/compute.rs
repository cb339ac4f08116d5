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
use crate::details::tail::DecayMoments;
use crate::details::tail_noise::TailNoise;
use crate::error::{Result, SimError};
use crate::mic::Mic;
use crate::options::{HighPass, RirOptions};
use crate::rir::{Rir, RirSet};
use crate::room::Room;
use crate::slab::{Ctx, MicCtx, render_slab};
use crate::source::Source;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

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
}

impl RirWorkspace {
    /// An empty workspace (buffers grow on first use).
    pub fn new() -> Self {
        Self::default()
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
/// let room = Room::from_rt60_sabine([6.0, 5.0, 3.0], 0.3, 343.0).unwrap();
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
        fs: opts.fs,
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
                fs: opts.fs,
                rirs: Vec::new(),
            };
            compute_rir_into(ws, job.room, &job.source, job.mics, opts, &mut out).map(|_| out)
        })
        .collect()
}

/// Validates every input, then checks the estimated work against `opts.work_budget`; the
/// first problem found is returned.
pub fn validate(room: &Room, source: &Source, mics: &[Mic], opts: &RirOptions) -> Result<()> {
    opts.validate()?;
    room.validate()?;
    source.validate()?;
    room.check_point("source.position", source.position)?;
    for (i, m) in mics.iter().enumerate() {
        m.validate(&format!("mics[{i}]"))?;
        room.check_point(&format!("mics[{i}].position"), m.position)?;
        let d = dist(m.position, source.position);
        if d < MIN_SOURCE_MIC_DISTANCE_M {
            return Err(SimError::SourceAtMic {
                source_position: source.position,
                mic: i,
                mic_position: m.position,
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
                 from opts.length_s, opts.fs, opts.c, room.size, mics)",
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
                "estimated memory in bytes ({} mics x {} samples x {} lanes; from opts.length_s, opts.fs, mics)",
                mics.len(),
                cost.samples,
                cost.lanes
            ),
            value: cost.memory_bytes,
            limit: MAX_MEMORY_BYTES,
        });
    }
    Ok(())
}

/// Like [`compute_rir`], reusing `ws` and the sample buffers already in `out`.
pub fn compute_rir_into(
    ws: &mut RirWorkspace,
    room: &Room,
    source: &Source,
    mics: &[Mic],
    opts: &RirOptions,
    out: &mut RirSet,
) -> Result<()> {
    validate(room, source, mics, opts)?;
    if mics.is_empty() {
        // Nothing to render. The work estimate counts image × mic pairs, so it is 0 here;
        // enumerating the images anyway took 14 s for a 0.7 × 0.12 × 0.3 m room
        // (sneak-fuzz, rir seed 9 input 5261).
        out.fs = opts.fs;
        out.rirs.clear();
        return Ok(());
    }
    let n = opts.n_samples();
    let fs_over_c = opts.fs / opts.c;
    let delay = opts.convention.delay_samples(opts.fd_taps);
    let amp0 = opts.convention.amplitude();
    let freq_dep = opts.frequency_dependent || opts.air_absorption || room.is_frequency_dependent();
    let lanes = if freq_dep { 8 } else { 1 };

    // Images stop at the end of the RIR, or at the hybrid transition.
    let t_end = match opts.hybrid {
        Some(h) => (h.transition_s * opts.fs).min(n as f64),
        None => n as f64,
    };
    // Samples the images can reach: all of them, or in hybrid mode the transition plus the
    // kernel's half-width (the tail is added later, straight into the output).
    let n_buf = match opts.hybrid {
        Some(_) => (t_end.ceil().max(0.0) as usize + opts.fd_taps / 2 + 2).min(n),
        None => n,
    };
    let cost = RirCost::estimate(room, source, mics, opts);
    let (center, radius) = (cost.center_m, cost.radius_m);
    let jitter = opts
        .random_ism
        .map(|r| (r.max_displacement_m, r.seed))
        .filter(|r| r.0 > 0.0);
    // The slab partition only needs a rough size (the volume ratio; the work budget was
    // checked in `validate` with a rigorous bound). Kept as is: it fixes the summation order.
    let mut est =
        4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / room.volume() * mics.len() as f64;
    if let Some(o) = opts.max_order {
        // Images of order ≤ N: 1 + 2N(2N² + 3N + 4)/3 (the L1 "diamond").
        let o = o as f64;
        est = est.min((1.0 + 2.0 * o * (2.0 * o * o + 3.0 * o + 4.0) / 3.0) * mics.len() as f64);
    }

    if ws.kernel.as_ref().is_none_or(|k| k.taps != opts.fd_taps) {
        ws.kernel = Some(FdKernel::shared(opts.fd_taps));
    }
    let kernel = ws
        .kernel
        .clone()
        .unwrap_or_else(|| FdKernel::shared(opts.fd_taps));
    let s = source.position;
    let max_order = opts.max_order.unwrap_or(u32::MAX);
    axis_images(s[0], room.size[0], center[0], radius, max_order, &mut ws.xs);
    axis_images(s[1], room.size[1], center[1], radius, max_order, &mut ws.ys);
    axis_images(s[2], room.size[2], center[2], radius, max_order, &mut ws.zs);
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
    let (gx, gy, gz) = (gains(&ws.xs, 0), gains(&ws.ys, 1), gains(&ws.zs, 2));

    // Air attenuation by arrival sample (all mics share r = (τ − delay) c / fs); one-sample
    // resolution is a relative error below m c / (2 fs) ≈ 2e-6 at 8 kHz.
    if opts.air_absorption {
        // Depends on (length, delay, fs/c) only: rebuilt only when one of them changes.
        let key = [n_buf as u64, delay.to_bits(), fs_over_c.to_bits()];
        if ws.air_key != Some(key) {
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
    }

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
                pos: m.position,
                look: m.look(),
                p: m.directivity.p,
                amp: amp0 * m.gain,
            })
            .collect(),
        src: s,
        src_dir: source.unit_look().map(|(d, l)| (d.p, l)),
        center,
        r2: radius * radius,
        n: n_buf,
        fs_over_c,
        delay,
        tau_max: t_end,
        max_order: opts.max_order.unwrap_or(u32::MAX),
        jitter,
        kernel: &kernel,
        room,
        air: if opts.air_absorption { &ws.air } else { &[] },
        lanes,
    };

    // Fewer slabs for small image sets (e.g. hybrid): less buffer zeroing and reduction. The
    // count depends only on the geometry, never on the thread count.
    let k = ((est / 100_000.0).ceil() as usize).clamp(
        2,
        if lanes == 1 {
            SLABS_SCALAR
        } else {
            SLABS_BANDS
        },
    );
    slab_bounds(&ws.xs, center[0], ctx.r2, k, &mut ws.bounds);
    let per_slab = mics.len() * n_buf * lanes;
    ws.slabs.resize_with(k, Vec::new);
    let xs = &ws.xs;
    let bounds = &ws.bounds;
    ws.slabs.par_iter_mut().enumerate().for_each(|(i, buf)| {
        buf.clear();
        buf.resize(per_slab, 0.0);
        render_slab(&ctx, &xs[bounds[i]..bounds[i + 1]], bounds[i], buf);
    });

    // Fixed-order reduction into slab 0.
    let (first, rest) = ws.slabs.split_at_mut(1);
    let acc = &mut first[0];
    acc.par_chunks_mut(4096).enumerate().for_each(|(c, chunk)| {
        let off = c * 4096;
        for other in rest.iter() {
            let len = chunk.len();
            for (a, b) in chunk.iter_mut().zip(&other[off..off + len]) {
                *a += *b;
            }
        }
    });

    // Output buffers.
    out.fs = opts.fs;
    out.rirs.resize_with(mics.len(), || Rir {
        fs: opts.fs,
        samples: Vec::new(),
        direct_delay_samples: 0.0,
    });
    let tail = opts.hybrid.map(|h| {
        let refl: [[f64; N_BANDS]; 6] =
            std::array::from_fn(|w| room.walls[w].bands().map(|a| 1.0 - a).0);
        let air = if opts.air_absorption {
            AIR_ATTENUATION_20C.0
        } else {
            [0.0; N_BANDS]
        };
        let start = (t_end.ceil().max(0.0) as usize).min(n);
        // The model also covers a 20 ms calibration window before the transition.
        let wstart = start.saturating_sub((0.02 * opts.fs) as usize);
        let bands = if freq_dep { N_BANDS } else { 1 };
        let key: Vec<u64> = room
            .size
            .iter()
            .chain(refl.iter().flatten())
            .chain(air.iter())
            .chain([opts.c, opts.fs].iter())
            .map(|v| v.to_bits())
            .chain([wstart as u64, n as u64, bands as u64])
            .collect();
        let moments = shared_decay(&key, || {
            DecayMoments::new(room.size, &refl, &air, opts.c, opts.fs, wstart, n, bands)
        });
        (moments, h.seed, start)
    });
    let src_gain = source
        .unit_look()
        .map_or(1.0, |(d, _)| d.diffuse_energy_gain());
    let src_p = source.unit_look().map_or(1.0, |(d, _)| d.p);
    let tail_scale = 4.0 * std::f64::consts::PI * opts.c / (room.volume() * opts.fs) * src_gain;
    // Mean pulse-train level per metre of path: 4π A p p_s c / (V fs).
    let mean_scale = 4.0 * std::f64::consts::PI * opts.c / (room.volume() * opts.fs) * src_p;
    let r_of = |i: usize| ((i as f64 - delay) / fs_over_c).max(0.0);

    for (m, (rir, mic)) in out.rirs.iter_mut().zip(mics).enumerate() {
        rir.fs = opts.fs;
        rir.direct_delay_samples = dist(mic.position, s) * fs_over_c + delay;
        rir.samples.clear();
        rir.samples.resize(n, 0.0);
        let buf = &acc[m * n_buf * lanes..(m + 1) * n_buf * lanes];
        // The images: one lane as is, or the bands recombined by the crossover (whose
        // zero-phase ringing, ≈ ±20 ms, may run past the last image).
        if lanes == 1 {
            rir.samples[..n_buf].copy_from_slice(buf);
        } else {
            ws.lanes.clear();
            ws.lanes
                .extend(buf.chunks_exact(8).map(|c| std::array::from_fn(|l| c[l])));
            if ws
                .crossover
                .as_ref()
                .is_none_or(|c| !c.fits(n_buf, opts.fs))
            {
                ws.crossover = Some(Crossover::new(n_buf, opts.fs));
            }
            if let Some(cx) = ws.crossover.as_mut() {
                let end = (n_buf + CROSSOVER_RING).min(n);
                cx.apply(&ws.lanes, &mut rir.samples[..end]);
            }
        }
        if let Some((tm, seed, start)) = &tail {
            let look = mic.look();
            let p = mic.directivity.p;
            let scale = tail_scale * (amp0 * mic.gain).powi(2);
            let mscale = mean_scale * amp0 * mic.gain * p;
            let direct_end = (rir.direct_delay_samples + opts.fd_taps as f64 / 2.0 + 1.0) as usize;
            let w0 = tm.start().max(direct_end);
            let bank = TailNoise::shared(opts.fs, n, m);
            let offset = bank.offset(*seed, m);
            let out_tail = &mut rir.samples[*start..];
            for b in 0..tm.bands() {
                let mean = |i: usize| mscale * r_of(i) * tm.mean_decay(i, b);
                // Level calibration: the lattice's pulses are not a Poisson train (room
                // modes make the low end cluster), so match the exact ISM's variance in the
                // 20 ms before the transition; the decay shape stays the model's.
                let (mut vi, mut vm) = (0.0, 0.0);
                for i in w0..*start {
                    vi += (buf[i * lanes + b] as f64 - mean(i)).powi(2);
                    vm += scale * tm.energy(i, b, p, &look);
                }
                let k = if *start >= w0 + 64 && vm > 0.0 && vi > 0.0 {
                    (vi / vm).clamp(0.25, 8.0)
                } else {
                    1.0
                };
                let band = (tm.bands() > 1).then_some(b);
                bank.add_enveloped(band, offset, out_tail, |j| {
                    (k * scale * tm.energy(start + j, b, p, &look)).sqrt() as f32
                });
            }
            // The mean pulse level is smooth (≪ 125 Hz): only the lowest band passes it.
            let mean0 = |i: usize| mscale * r_of(i) * tm.mean_decay(i, 0);
            for (q, chunk) in out_tail.chunks_mut(64).enumerate() {
                let i0 = start + 64 * q;
                let (m0, m1) = (mean0(i0), mean0(i0 + chunk.len() - 1));
                let d = (m1 - m0) / (chunk.len() as f64 - 1.0).max(1.0);
                for (t, o) in chunk.iter_mut().enumerate() {
                    *o += (m0 + d * t as f64) as f32;
                }
            }
        }
        if opts.high_pass == HighPass::AllenBerkley {
            hpf::allen_berkley(&mut rir.samples, opts.fs);
        }
    }
    Ok(())
}

/// A process-wide cache of the last few hybrid-tail decay models (a pure function of `key`:
/// room and options only), so every source rendered in one room, on any thread or workspace,
/// shares one computation. Built outside the lock: models of different rooms build in parallel.
fn shared_decay(key: &[u64], build: impl FnOnce() -> DecayMoments) -> Arc<DecayMoments> {
    type Cache = Vec<(Vec<u64>, Arc<DecayMoments>)>;
    static CACHE: Mutex<Cache> = Mutex::new(Vec::new());
    let hit = CACHE
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, m)| m.clone());
    if let Some(m) = hit {
        return m;
    }
    let m = Arc::new(build());
    let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
    if cache.len() >= 32 {
        cache.remove(0);
    }
    cache.push((key.to_vec(), m.clone()));
    m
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
            fs: 96_000.0,
            c: 1049.5,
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
