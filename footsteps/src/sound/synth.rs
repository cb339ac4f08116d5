//! [`FootstepSynth`]: one stochastic footstep from a GRF-shaped sequence of sub-events.

use super::analysis::db_spl_to_pa;
use super::config::SynthConfig;
use super::error::{Result, SoundError};
use super::filter::{Biquad, BiquadKind, Resonator};
use super::material::{Floor, FloorAcoustics, Shoe, ShoeAcoustics};
use crate::Style;
use rand::{Rng, RngExt};
use rand_distr::StandardNormal;
use std::f64::consts::PI;

/// Length of the raised-cosine fade at the end of every step, s.
const FADE_S: f64 = 0.005;
/// Butterworth Q.
const Q_BW: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A procedural footstep synthesiser (sub-event model of the reference notes §1.2, after
/// Turchet et al. and Farnell).
///
/// One step is, on a time line that starts after a short random onset:
/// 1. **Heel strike** at `t = onset`: a half-sine force pulse (duration from the shoe, scaled by
///    the style's `contact_scale`) drives the floor's modal resonators; hard soles add a
///    high-passed noise click that rigid floors pass. Scaled to its peak level.
/// 2. **Toe / flat-foot slap** at `t = onset + heel_toe_gap`: the same impact at `toe_rel_db`.
/// 3. **Scuff**: Gaussian noise band-passed by the floor (and dulled by soft shoes), under a
///    `sin^1.5` envelope (4th-order high-pass, 2nd-order low-pass) with a slow random texture; it starts within the first 40 % of the
///    heel–toe gap and lasts `scuff_duration_s`. Scaled to its RMS level.
/// 4. Sometimes a **squeak** (stick-slip chirp at 1–2.8 kHz, sneakers on smooth floors).
///
/// The floor's surface low-pass (carpet: 4th order at 1.2 kHz) then filters the whole step.
/// Every level, time, mode frequency and band corner is drawn from the `rng` per step.
///
/// Output: sound pressure in Pa at 1 m, free field (see the module docs), at `fs_hz`.
#[derive(Clone, Debug)]
pub struct FootstepSynth {
    cfg: SynthConfig,
    fs_hz: f64,
}

impl FootstepSynth {
    /// A synthesiser rendering at `fs_hz` (8 kHz to 384 kHz; the project uses 44 100).
    ///
    /// Fails with [`SoundError::InvalidConfig`] naming the first bad field, or
    /// [`SoundError::InvalidSampleRate`].
    ///
    /// - Allocates: nothing beyond moving `cfg` in.
    ///
    /// ```
    /// use rand::SeedableRng;
    /// use sneak_footsteps::Style;
    /// use sneak_footsteps::sound::{FootstepSynth, SynthConfig, Floor, Shoe};
    /// let synth = FootstepSynth::new(SynthConfig::default(), 44_100.0).unwrap();
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    /// let step = synth.synthesize(Style::Normal, Floor::Wood, Shoe::Sneaker, &mut rng);
    /// let dur_s = step.len() as f64 / 44_100.0;
    /// assert!((0.1..=0.4).contains(&dur_s));
    /// ```
    pub fn new(cfg: SynthConfig, fs_hz: f64) -> Result<FootstepSynth> {
        cfg.validate()?;
        if !(fs_hz.is_finite() && (8_000.0..=384_000.0).contains(&fs_hz)) {
            return Err(SoundError::InvalidSampleRate {
                fs_hz,
                reason: "must lie in 8000..=384000 Hz",
            });
        }
        Ok(FootstepSynth { cfg, fs_hz })
    }

    /// The configuration.
    pub fn config(&self) -> &SynthConfig {
        &self.cfg
    }

    /// The output sample rate, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Renders one step of `style` on `floor` in `shoe`.
    ///
    /// Returns sound pressure in Pa at 1 m (not normalised), 0.1–0.4 s long with the default
    /// configuration, starting with 2–10 ms of silence and ending in a 5 ms fade. The result
    /// depends only on the arguments and the state of `rng` (draw it per step from
    /// [`step_rng`](super::step_rng) so that a step does not depend on the steps before it).
    ///
    /// - Allocates: the output and a few scratch buffers of at most the output's length.
    pub fn synthesize<R: Rng + ?Sized>(
        &self,
        style: Style,
        floor: Floor,
        shoe: Shoe,
        rng: &mut R,
    ) -> Vec<f32> {
        let cfg = &self.cfg;
        let mix = cfg.mix(style);
        let fl = floor.acoustics();
        let sh = shoe.acoustics();
        let fs = self.fs_hz;

        // --- Timing.
        let onset_s = uniform(rng, cfg.onset_s);
        let gap_s = uniform(rng, mix.heel_toe_gap_s);
        let scuff_dur_s = uniform(rng, mix.scuff_duration_s);
        let scuff_start_s = onset_s + rng.random_range(0.0..=0.4) * gap_s;
        let heel_contact_s = uniform(rng, sh.contact_s) * mix.contact_scale;
        let toe_contact_s = heel_contact_s * rng.random_range(0.8..=1.2);

        // --- Levels.
        let step_db = jitter(rng, cfg.step_jitter_db);
        let heel_db = mix.heel_peak_db + fl.impact_gain_db + sh.impact_gain_db + step_db;
        let toe_db = heel_db + mix.toe_rel_db + jitter(rng, cfg.component_jitter_db);
        let heel_db = heel_db + jitter(rng, cfg.component_jitter_db);
        let scuff_db = mix.scuff_rms_db
            + fl.scuff_gain_db
            + sh.scuff_gain_db
            + step_db
            + jitter(rng, cfg.component_jitter_db);

        // --- Layout.
        let tail_s = fl.modes.iter().map(|m| m.t60_s).fold(0.02, f64::max);
        let end_s =
            (onset_s + gap_s + toe_contact_s + tail_s).max(scuff_start_s + scuff_dur_s) + FADE_S;
        let len = (end_s * fs).ceil() as usize;
        let mut out = vec![0f32; len];

        // --- Sub-events.
        let imp = ImpactParams {
            fl,
            sh,
            mode_jitter: cfg.mode_jitter,
            tail_s,
        };
        self.add_impact(
            &mut out,
            onset_s,
            heel_contact_s,
            db_spl_to_pa(heel_db),
            &imp,
            rng,
        );
        self.add_impact(
            &mut out,
            onset_s + gap_s,
            toe_contact_s,
            db_spl_to_pa(toe_db),
            &imp,
            rng,
        );
        let lp_hz = fl.scuff_lp_hz
            * sh.scuff_lp_scale
            * (1.0 + rng.random_range(-cfg.band_jitter..=cfg.band_jitter));
        let hp_hz = fl.scuff_hp_hz * (1.0 + rng.random_range(-cfg.band_jitter..=cfg.band_jitter));
        let scuff_pa = db_spl_to_pa(scuff_db);
        self.add_scuff(
            &mut out,
            scuff_start_s,
            scuff_dur_s,
            hp_hz,
            lp_hz.max(hp_hz * 1.5),
            scuff_pa,
            rng,
        );
        let squeak_roll: f32 = rng.random();
        if squeak_roll < fl.squeak * sh.squeak {
            self.add_squeak(&mut out, scuff_start_s, scuff_dur_s, scuff_pa, rng);
        }

        // --- Surface absorption and the end fade.
        if let Some(fc) = fl.hf_cut_hz {
            Biquad::new(BiquadKind::Lowpass, fc, Q_BW, fs).process(&mut out);
            Biquad::new(BiquadKind::Lowpass, fc, Q_BW, fs).process(&mut out);
        }
        let fade = ((FADE_S * fs) as usize).min(len);
        for (i, s) in out[len - fade..].iter_mut().enumerate() {
            *s *= (0.5 * (1.0 + (PI * (i as f64 + 1.0) / fade as f64).cos())) as f32;
        }
        out
    }

    /// Adds one impact (heel or toe) with peak `peak_pa`, starting at `t0_s`.
    fn add_impact<R: Rng + ?Sized>(
        &self,
        out: &mut [f32],
        t0_s: f64,
        contact_s: f64,
        peak_pa: f32,
        p: &ImpactParams,
        rng: &mut R,
    ) {
        let fs = self.fs_hz;
        let start = (t0_s * fs).round() as usize;
        if start >= out.len() {
            return;
        }
        let n = ((contact_s + p.tail_s) * fs).ceil() as usize;
        let n = n.min(out.len() - start);
        let n_contact = ((contact_s * fs).round() as usize).max(1);
        // Half-sine force pulse.
        let force = |i: usize| {
            if i < n_contact {
                (PI * (i as f64 + 0.5) / n_contact as f64).sin() as f32
            } else {
                0.0
            }
        };
        let mut modal = vec![0f32; n];
        for mode in p.fl.modes {
            let f_hz = mode.freq_hz * (1.0 + rng.random_range(-p.mode_jitter..=p.mode_jitter));
            let t60_s = mode.t60_s * rng.random_range(0.8..=1.2);
            let g = mode.gain * rng.random_range(0.7f32..=1.3);
            if f_hz >= 0.45 * fs {
                continue;
            }
            let mut r = Resonator::new(f_hz, t60_s, fs);
            for (i, y) in modal.iter_mut().enumerate() {
                *y += g * r.tick(force(i));
            }
        }
        normalise_peak(&mut modal);
        let click_gain = p.sh.click_rel * p.fl.hardness;
        if click_gain > 0.0 {
            let tau_s = rng.random_range(0.0003..=0.0006);
            let n_click = ((5.0 * tau_s * fs) as usize).min(n);
            let mut click: Vec<f32> = (0..n_click)
                .map(|i| gauss(rng) * (-(i as f64) / (tau_s * fs)).exp() as f32)
                .collect();
            Biquad::new(BiquadKind::Highpass, 2000.0, Q_BW, fs).process(&mut click);
            normalise_peak(&mut click);
            for (y, c) in modal.iter_mut().zip(&click) {
                *y += click_gain * c;
            }
        }
        normalise_peak(&mut modal);
        for (o, y) in out[start..start + n].iter_mut().zip(&modal) {
            *o += peak_pa * y;
        }
    }

    /// Adds the scuff (friction noise) with RMS `rms_pa` over its duration.
    #[allow(clippy::too_many_arguments)]
    fn add_scuff<R: Rng + ?Sized>(
        &self,
        out: &mut [f32],
        t0_s: f64,
        dur_s: f64,
        hp_hz: f64,
        lp_hz: f64,
        rms_pa: f32,
        rng: &mut R,
    ) {
        let fs = self.fs_hz;
        let start = (t0_s * fs).round() as usize;
        if start >= out.len() {
            return;
        }
        let n = ((dur_s * fs).round() as usize).min(out.len() - start);
        if n == 0 {
            return;
        }
        // 4th-order high-pass: friction noise lives above ~500 Hz (Ekimov & Sabatier 2006).
        let mut hp = Biquad::new(BiquadKind::Highpass, hp_hz, Q_BW, fs);
        let mut hp2 = Biquad::new(BiquadKind::Highpass, hp_hz, Q_BW, fs);
        let mut lp = Biquad::new(BiquadKind::Lowpass, lp_hz, Q_BW, fs);
        // Slow texture: low-passed noise at ~30 Hz, normalised, as an amplitude modulation.
        let mut tex_lp = Biquad::new(BiquadKind::Lowpass, 30.0, Q_BW, fs);
        let mut tex: Vec<f32> = (0..n).map(|_| tex_lp.tick(gauss(rng))).collect();
        let tex_rms = rms(&tex).max(1e-12);
        for t in &mut tex {
            *t /= tex_rms;
        }
        let mut s: Vec<f32> = (0..n)
            .map(|i| {
                let u = (i as f64 + 0.5) / n as f64;
                let env = (PI * u).sin().powf(1.5) as f32 * (1.0 + 0.6 * tex[i]).max(0.0);
                lp.tick(hp2.tick(hp.tick(gauss(rng)))) * env
            })
            .collect();
        let r = rms(&s);
        if r > 0.0 {
            for v in &mut s {
                *v *= rms_pa / r;
            }
        }
        for (o, v) in out[start..start + n].iter_mut().zip(&s) {
            *o += v;
        }
    }

    /// Adds a stick-slip squeak inside the scuff span, peak 1–2.5 × the scuff RMS.
    fn add_squeak<R: Rng + ?Sized>(
        &self,
        out: &mut [f32],
        t0_s: f64,
        scuff_dur_s: f64,
        scuff_pa: f32,
        rng: &mut R,
    ) {
        let fs = self.fs_hz;
        let f0_hz = rng.random_range(1000.0..=2800.0);
        let glide = rng.random_range(-0.1..=0.1);
        let dur_s = rng.random_range(0.02..=0.06f64).min(scuff_dur_s);
        let at_s = t0_s + rng.random_range(0.0..=1.0) * (scuff_dur_s - dur_s);
        let amp = scuff_pa * rng.random_range(1.0f32..=2.5);
        let start = (at_s * fs).round() as usize;
        let n = ((dur_s * fs) as usize).min(out.len().saturating_sub(start));
        let mut phase = 0.0f64;
        for i in 0..n {
            let u = i as f64 / n as f64;
            let f = f0_hz * (1.0 + glide * u);
            phase += 2.0 * PI * f / fs;
            let w = 0.5 * (1.0 - (2.0 * PI * u).cos());
            let v =
                (phase.sin() + 0.5 * (2.0 * phase).sin() + 0.25 * (3.0 * phase).sin()) / 1.75 * w;
            if 3.0 * f < 0.45 * fs {
                out[start + i] += amp * v as f32;
            }
        }
    }
}

struct ImpactParams<'a> {
    fl: &'a FloorAcoustics,
    sh: &'a ShoeAcoustics,
    mode_jitter: f64,
    tail_s: f64,
}

fn uniform<R: Rng + ?Sized>(rng: &mut R, r: [f64; 2]) -> f64 {
    if r[1] > r[0] {
        rng.random_range(r[0]..=r[1])
    } else {
        r[0]
    }
}

fn jitter<R: Rng + ?Sized>(rng: &mut R, pm_db: f32) -> f32 {
    if pm_db > 0.0 {
        rng.random_range(-pm_db..=pm_db)
    } else {
        0.0
    }
}

pub(crate) fn gauss<R: Rng + ?Sized>(rng: &mut R) -> f32 {
    rng.sample(StandardNormal)
}

pub(crate) fn rms(x: &[f32]) -> f32 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>() / x.len() as f64).sqrt() as f32
}

fn normalise_peak(x: &mut [f32]) {
    let p = x.iter().fold(0f32, |m, v| m.max(v.abs()));
    if p > 0.0 {
        for v in x {
            *v /= p;
        }
    }
}
