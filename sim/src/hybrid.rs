//! The diffuse tail of a hybrid RIR ([`crate::Hybrid`]): past the transition time the image
//! sum is replaced by band-limited noise with the room's statistical decay.
//!
//! Per mic and band b, the tail is `√(k · E_b(t)) · w(t)`: `E_b` the energy decay of the
//! room's statistical model ([`DecayMoments`], seen through the mic's pattern), `w` a fixed,
//! unit-power noise sequence per mic ([`TailNoise`]) started at a seeded offset, and `k` a level
//! calibration that matches the exact images' variance over the 20 ms before the transition
//! (the lattice's pulses are not a Poisson train: room modes make the low end cluster). The
//! mean level of the pulse train, 4π A p p_s c r / (V fs) per metre of path r, is added in the
//! lowest band (it is smooth, ≪ 125 Hz).

use crate::band::{AIR_ATTENUATION_20C, N_BANDS};
use crate::details::cache::SharedCache;
use crate::details::tail::DecayMoments;
use crate::details::tail_noise::TailNoise;
use crate::mic::Mic;
use crate::options::RirOptions;
use crate::rir::Rir;
use crate::room::Room;
use crate::source::Source;
use std::sync::Arc;

/// What one call's tails share across its mics: the decay model, the seed, where the tail
/// starts and the source's scale factors.
pub(crate) struct TailPlan {
    moments: Arc<DecayMoments>,
    seed: u64,
    /// First tail sample (the transition, rounded up).
    start: usize,
    /// Lanes (1 or 8) of the image buffers and the convention's delay (samples).
    lanes: usize,
    delay: f64,
    /// 4π c / (V fs) × the source's diffuse energy gain.
    tail_scale: f64,
    /// 4π c / (V fs) × the source's pattern p: mean pulse level per metre of path.
    mean_scale: f64,
}

impl TailPlan {
    /// The plan for `room` and `opts`; `images` = (transition sample, image lanes, delay).
    pub(crate) fn new(
        room: &Room,
        source: &Source,
        opts: &RirOptions,
        (t_end, lanes, delay): (f64, usize, f64),
        freq_dep: bool,
        seed: u64,
    ) -> TailPlan {
        let n = opts.n_samples();
        let refl: [[f64; N_BANDS]; 6] =
            std::array::from_fn(|w| room.walls[w].bands().map(|a| 1.0 - a).0);
        let air = if opts.air_absorption {
            AIR_ATTENUATION_20C.0
        } else {
            [0.0; N_BANDS]
        };
        let start = (t_end.ceil().max(0.0) as usize).min(n);
        // The model also covers a 20 ms calibration window before the transition.
        let wstart = start.saturating_sub((0.02 * opts.fs_hz) as usize);
        let bands = if freq_dep { N_BANDS } else { 1 };
        let key: Vec<u64> = room
            .size_m
            .iter()
            .chain(refl.iter().flatten())
            .chain(air.iter())
            .chain([opts.c_m_s, opts.fs_hz].iter())
            .map(|v| v.to_bits())
            .chain([wstart as u64, n as u64, bands as u64])
            .collect();
        let moments = shared_decay(key, || {
            DecayMoments::new(
                room.size_m,
                &refl,
                &air,
                opts.c_m_s,
                opts.fs_hz,
                wstart,
                n,
                bands,
            )
        });
        let src_gain = source
            .unit_look()
            .map_or(1.0, |(d, _)| d.diffuse_energy_gain());
        let src_p = source.unit_look().map_or(1.0, |(d, _)| d.p);
        let per_metre = 4.0 * std::f64::consts::PI * opts.c_m_s / (room.volume() * opts.fs_hz);
        TailPlan {
            moments,
            seed,
            start,
            lanes,
            delay,
            tail_scale: per_metre * src_gain,
            mean_scale: per_metre * src_p,
        }
    }

    /// Adds mic `m`'s tail to `rir` (whose image part is in place), calibrated on its image
    /// buffer `buf`.
    pub(crate) fn add(&self, rir: &mut Rir, m: usize, mic: &Mic, buf: &[f32], opts: &RirOptions) {
        let (tm, start, lanes) = (&*self.moments, self.start, self.lanes);
        let n = rir.samples.len();
        let fs_over_c = opts.fs_hz / opts.c_m_s;
        let r_of = |i: usize| ((i as f64 - self.delay) / fs_over_c).max(0.0);
        let amp0 = opts.convention.amplitude();
        let look = mic.look();
        let p = mic.directivity.p;
        let scale = self.tail_scale * (amp0 * mic.gain).powi(2);
        let mscale = self.mean_scale * amp0 * mic.gain * p;
        let direct_end = (rir.direct_delay_samples + opts.fd_taps as f64 / 2.0 + 1.0) as usize;
        let w0 = tm.start().max(direct_end);
        let bank = TailNoise::shared(opts.fs_hz, n, m);
        let offset = bank.offset(self.seed, m);
        let out_tail = &mut rir.samples[start..];
        for b in 0..tm.bands() {
            let mean = |i: usize| mscale * r_of(i) * tm.mean_decay(i, b);
            let (mut vi, mut vm) = (0.0, 0.0);
            for i in w0..start {
                vi += (buf[i * lanes + b] as f64 - mean(i)).powi(2);
                vm += scale * tm.energy(i, b, p, &look);
            }
            let k = if start >= w0 + 64 && vm > 0.0 && vi > 0.0 {
                (vi / vm).clamp(0.25, 8.0)
            } else {
                1.0
            };
            let band = (tm.bands() > 1).then_some(b);
            bank.add_enveloped(band, offset, out_tail, |j| {
                (k * scale * tm.energy(start + j, b, p, &look)).sqrt() as f32
            });
        }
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
}

/// A process-wide cache of the last 32 hybrid-tail decay models (a pure function of `key`:
/// room and options only), so every source rendered in one room, on any thread or workspace,
/// shares one computation.
fn shared_decay(key: Vec<u64>, build: impl FnOnce() -> DecayMoments) -> Arc<DecayMoments> {
    static CACHE: SharedCache<Vec<u64>, DecayMoments> = SharedCache::new(32);
    CACHE.get_or_build(key, build)
}
