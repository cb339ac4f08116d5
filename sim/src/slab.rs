//! The image loop: renders one slab of images into a per-slab buffer.
//!
//! For each (x, y) column of the sorted image lists the z-images inside the sphere are a
//! prefix; their coordinates, gains and mirror signs are gathered structure-of-arrays, then per
//! mic the distances, delays, 1/r law and both directivities are computed in one vectorisable
//! pass (f64, 4-wide under AVX2), and each arrival is added through the tabulated kernel.
//! The whole loop is compiled twice (portable and `target_feature(enable = "avx2")`) with the
//! same IEEE operations, so both builds give identical bits.

use crate::band::N_BANDS;
use crate::details::fdelay::FdKernel;
use crate::details::image::{AxisImage, unit_signed};
use crate::room::Room;
use sneak_seed::mix;
/// Per-mic constants of the inner loop.
#[derive(Clone, Copy)]
pub(crate) struct MicCtx {
    pub(crate) pos: [f64; 3],
    pub(crate) look: [f64; 3],
    pub(crate) p: f64,
    pub(crate) amp: f64,
    /// Per-band (p, gain) of a real capsule ([`crate::CapsuleBands`]); only with 8 lanes.
    pub(crate) bands: Option<([f64; N_BANDS], [f64; N_BANDS])>,
}

/// Everything the slab renderer reads.
pub(crate) struct Ctx<'a> {
    pub(crate) ys: &'a [AxisImage],
    pub(crate) zs: &'a [AxisImage],
    /// Squared distance of each z-image to the centre (ascending).
    pub(crate) zabs2: Vec<f64>,
    /// Per-axis reflection gain per band, indexed like the image lists.
    pub(crate) gx: Vec<[f64; N_BANDS]>,
    pub(crate) gy: Vec<[f64; N_BANDS]>,
    pub(crate) gz: Vec<[f64; N_BANDS]>,
    pub(crate) mics: Vec<MicCtx>,
    pub(crate) src: [f64; 3],
    pub(crate) src_dir: Option<(f64, [f64; 3])>,
    pub(crate) center: [f64; 3],
    pub(crate) r2: f64,
    pub(crate) n: usize,
    pub(crate) fs_over_c: f64,
    pub(crate) delay: f64,
    pub(crate) tau_max: f64,
    pub(crate) max_order: u32,
    pub(crate) jitter: Option<(f64, u64)>,
    pub(crate) kernel: &'a FdKernel,
    pub(crate) room: &'a Room,
    pub(crate) air: &'a [[f32; 8]],
    pub(crate) lanes: usize,
}

/// Scratch for one (x, y) column of images: structure-of-arrays so that distances,
/// delays and amplitudes of a whole column vectorise (f64 sqrt/div 4-wide under AVX2).
#[derive(Default)]
struct Column {
    px: Vec<f64>,
    py: Vec<f64>,
    pz: Vec<f64>,
    g: Vec<f64>,
    mz: Vec<f64>,
    iz: Vec<u32>,
    order: Vec<u32>,
    tau: Vec<f64>,
    amp: Vec<f64>,
    /// cos of the arrival angle at the mic (capsules with per-band patterns only).
    cos: Vec<f64>,
}

/// Renders the images whose x-entry is in `xs` (entries `first_index..` of the x list)
/// into `buf` (`mics × n × lanes`).
pub(crate) fn render_slab(ctx: &Ctx<'_>, xs: &[AxisImage], first_index: usize, buf: &mut [f32]) {
    let mut col = Column::default();
    #[cfg(target_arch = "x86_64")]
    if ctx.kernel.simd() {
        // SAFETY: AVX2 presence was checked when the kernel was built. The AVX2 build
        // performs the same IEEE operations (no FMA contraction), so results are identical.
        unsafe { render_slab_avx2(ctx, xs, first_index, buf, &mut col) };
        return;
    }
    render_slab_body(ctx, xs, first_index, buf, &mut col)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn render_slab_avx2(
    ctx: &Ctx<'_>,
    xs: &[AxisImage],
    first_index: usize,
    buf: &mut [f32],
    col: &mut Column,
) {
    render_slab_body(ctx, xs, first_index, buf, col)
}

/// The slab's image loop, shared by the AVX2 and the portable build.
///
/// Over 100 lines on purpose: it is the hot inner loop, inlined whole into
/// [`render_slab_avx2`] so that the compiler vectorises it under AVX2; cutting it into helpers
/// would put call boundaries (or a second layer of `#[inline(always)]` + `target_feature`
/// plumbing) inside the loop and risk losing that path, for no gain in clarity.
#[inline(always)]
fn render_slab_body(
    ctx: &Ctx<'_>,
    xs: &[AxisImage],
    first_index: usize,
    buf: &mut [f32],
    col: &mut Column,
) {
    let n = ctx.n;
    let lanes = ctx.lanes;
    let has_occluders = !ctx.room.occluders.is_empty();
    let (sp, slook) = ctx.src_dir.unwrap_or((1.0, [0.0; 3]));
    // Broadband: all mics per column (4 × n floats stay in L2). Per-band: one mic at a time,
    // since each mic's 8-lane buffer alone is 32 bytes per sample.
    let groups = if lanes == 1 { 1 } else { ctx.mics.len() };
    for group in 0..groups {
        let mic_range = if lanes == 1 {
            0..ctx.mics.len()
        } else {
            group..group + 1
        };
        for (jx, ex) in xs.iter().enumerate() {
            let dx = ex.coord - ctx.center[0];
            let dx2 = dx * dx;
            if dx2 >= ctx.r2 {
                break;
            }
            let ix = first_index + jx;
            let mx = 1.0 - 2.0 * ex.q as f64;
            for (iy, ey) in ctx.ys.iter().enumerate() {
                let dy = ey.coord - ctx.center[1];
                let dxy2 = dx2 + dy * dy;
                if dxy2 >= ctx.r2 {
                    break;
                }
                if ex.order + ey.order > ctx.max_order {
                    continue;
                }
                let my = 1.0 - 2.0 * ey.q as f64;
                // The column's z-images inside the sphere: a prefix of the sorted z list.
                let lim = ctx.r2 - dxy2;
                let count = ctx.zabs2.partition_point(|&a| a < lim);
                let gxy = ctx.gx[ix][0] * ctx.gy[iy][0];
                col.px.clear();
                col.py.clear();
                col.pz.clear();
                col.g.clear();
                col.mz.clear();
                col.iz.clear();
                col.order.clear();
                for (iz, ez) in ctx.zs[..count].iter().enumerate() {
                    let order = ex.order + ey.order + ez.order;
                    if order > ctx.max_order {
                        continue;
                    }
                    let g = gxy * ctx.gz[iz][0];
                    if lanes == 1 && g == 0.0 {
                        continue;
                    }
                    let mut img = [ex.coord, ey.coord, ez.coord];
                    if let Some((d, seed)) = ctx.jitter
                        && order > 0
                    {
                        let key = image_key(seed, ex, ey, ez);
                        img[0] += d * unit_signed(key);
                        img[1] += d * unit_signed(mix(key));
                        img[2] += d * unit_signed(mix(mix(key)));
                    }
                    col.px.push(img[0]);
                    col.py.push(img[1]);
                    col.pz.push(img[2]);
                    col.g.push(g);
                    col.mz.push(1.0 - 2.0 * ez.q as f64);
                    col.iz.push(iz as u32);
                    col.order.push(order);
                }
                let len = col.px.len();
                col.tau.resize(len, 0.0);
                col.amp.resize(len, 0.0);
                col.cos.resize(len, 0.0);
                for mi in mic_range.clone() {
                    let mic = &ctx.mics[mi];
                    // Vectorised part: distance, delay, 1/r law and both directivities. A capsule
                    // with per-band patterns takes its pattern band by band below: its broadband
                    // factor is then exactly 1 (p = 1, q = 0).
                    let (p, q) = if mic.bands.is_some() {
                        (1.0, 0.0)
                    } else {
                        (mic.p, 1.0 - mic.p)
                    };
                    let sq = 1.0 - sp;
                    for k in 0..len {
                        let d0 = col.px[k] - mic.pos[0];
                        let d1 = col.py[k] - mic.pos[1];
                        let d2 = col.pz[k] - mic.pos[2];
                        let r = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
                        let inv = 1.0 / r;
                        let cos = (mic.look[0] * d0 + mic.look[1] * d1 + mic.look[2] * d2) * inv;
                        // Emission direction: image→mic, mirrored back into the real room.
                        let cos_s =
                            -(slook[0] * d0 * mx + slook[1] * d1 * my + slook[2] * d2 * col.mz[k])
                                * inv;
                        col.tau[k] = r * ctx.fs_over_c + ctx.delay;
                        col.amp[k] = mic.amp * inv * col.g[k] * (p + q * cos) * (sp + sq * cos_s);
                        col.cos[k] = cos;
                    }
                    let out = &mut buf[mi * n * lanes..(mi + 1) * n * lanes];
                    for k in 0..len {
                        let tau = col.tau[k];
                        let a = col.amp[k];
                        if !(tau < ctx.tau_max) || !a.is_finite() {
                            continue;
                        }
                        let iz = col.iz[k] as usize;
                        let occ = if has_occluders && col.order[k] <= 1 {
                            occlusion(
                                ctx,
                                [col.px[k], col.py[k], col.pz[k]],
                                [ex, &ctx.ys[iy], &ctx.zs[iz]],
                                mic.pos,
                            )
                        } else {
                            [1.0; N_BANDS]
                        };
                        if lanes == 1 {
                            ctx.kernel.add_inline(out, tau, (a * occ[0]) as f32);
                        } else {
                            // `a` holds band 0's wall gain; per band, swap it for band b's.
                            let a0 = a / col.g[k];
                            let (gx, gy, gz) = (&ctx.gx[ix], &ctx.gy[iy], &ctx.gz[iz]);
                            let air = ctx.air.get((tau as usize).min(n)).copied();
                            let mut amp = [0.0f32; 8];
                            for b in 0..N_BANDS {
                                let air_b = air.map_or(1.0, |v| v[b] as f64);
                                amp[b] = (a0 * gx[b] * gy[b] * gz[b] * occ[b] * air_b) as f32;
                            }
                            if let Some((bp, bg)) = &mic.bands {
                                let c = col.cos[k];
                                for b in 0..N_BANDS {
                                    amp[b] *= (bg[b] * (bp[b] + (1.0 - bp[b]) * c)) as f32;
                                }
                            }
                            if a0.is_finite() {
                                ctx.kernel.add_lanes(as_lanes(out), tau, &amp);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Hash of an image's lattice indices (for random ISM).
#[inline]
fn image_key(seed: u64, ex: &AxisImage, ey: &AxisImage, ez: &AxisImage) -> u64 {
    let k = |e: &AxisImage| ((e.m as i64 as u64) << 1) | e.q as u64;
    sneak_seed::derive(seed, crate::seed::RANDOM_ISM, &[k(ex), k(ey), k(ez)])
}

/// Views an `n × 8` float buffer as `n` lanes of 8.
fn as_lanes(x: &mut [f32]) -> &mut [[f32; 8]] {
    let (chunks, _) = x.as_chunks_mut::<8>();
    chunks
}

/// Per-band amplitude transmission of the path to an order ≤ 1 image (see
/// [`crate::Occluder`]).
fn occlusion(ctx: &Ctx<'_>, img: [f64; 3], e: [&AxisImage; 3], mic: [f64; 3]) -> [f64; N_BANDS] {
    let mut t = [1.0; N_BANDS];
    let mut legs: [([f64; 3], [f64; 3]); 2] = [(ctx.src, mic); 2];
    let mut n_legs = 1;
    if let Some(a) = (0..3).find(|&a| e[a].order == 1) {
        // Reflection point: where image→mic crosses the wall plane (0 or L).
        let wall = if e[a].m == 0 { 0.0 } else { ctx.room.size_m[a] };
        let den = mic[a] - img[a];
        let u = if den.abs() > 1e-12 {
            ((wall - img[a]) / den).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p = [
            img[0] + u * (mic[0] - img[0]),
            img[1] + u * (mic[1] - img[1]),
            img[2] + u * (mic[2] - img[2]),
        ];
        legs = [(ctx.src, p), (p, mic)];
        n_legs = 2;
    }
    for o in &ctx.room.occluders {
        for &(a, b) in &legs[..n_legs] {
            if o.blocks(a, b) {
                for (tb, ob) in t.iter_mut().zip(&o.transmission.0) {
                    *tb *= ob.sqrt();
                }
            }
        }
    }
    t
}
