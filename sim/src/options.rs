//! Settings of [`crate::compute_rir`].

use crate::error::{Result, SimError, finite, positive};

/// Default [`RirOptions::work_budget`]: 5·10¹¹ tap-lane operations (a few minutes on two
/// cores; the full 0.5-s anchor room costs ≈ 10⁹; the cost model is in `cost.rs`).
pub const DEFAULT_WORK_BUDGET: f64 = 5.0e11;

/// Amplitude and time origin of an arrival of path length r (m) after n reflections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Convention {
    /// rir-generator (Habets): amplitude `β^n / (4π r)`, arrival at `r/c · fs` samples.
    #[default]
    RirGenerator,
    /// pyroomacoustics: amplitude `β^n / r`, arrival at `r/c · fs + (fd_taps − 1)/2`
    /// samples (40 at the default 81 taps).
    Pyroomacoustics,
}

impl Convention {
    /// Amplitude factor A in `A β^n / r`.
    pub fn amplitude(&self) -> f64 {
        match self {
            Convention::RirGenerator => 1.0 / (4.0 * std::f64::consts::PI),
            Convention::Pyroomacoustics => 1.0,
        }
    }

    /// Global delay (samples) added to every arrival.
    pub fn delay_samples(&self, fd_taps: usize) -> f64 {
        match self {
            Convention::RirGenerator => 0.0,
            Convention::Pyroomacoustics => ((fd_taps.max(1) - 1) / 2) as f64,
        }
    }
}

/// High-pass filter applied to the finished RIR.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HighPass {
    /// None: the raw ISM (which has a DC offset, mean ≈ 2.6e-4 in the anchor room).
    #[default]
    None,
    /// Allen & Berkley (1979)'s causal 2nd-order IIR at 100 Hz, exactly as rir-generator's
    /// `hp_filter=True` (see [`crate::details::hpf`]).
    AllenBerkley,
}

/// Randomised image positions ("random ISM", De Sena et al. 2015) against sweeping echoes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomIsm {
    /// Each coordinate of every image (except the direct path) moves by a uniform draw in
    /// `[−d, d]` (m). pyroomacoustics' default is 0.08 m.
    pub max_displacement_m: f64,
    /// Seed. The draw for an image is a counter-based hash of (seed, image lattice index),
    /// so it does not depend on thread scheduling or on the mics.
    pub seed: u64,
}

/// Hybrid mode: exact images up to `transition_s`, then a diffuse noise tail whose per-band
/// envelope is the ISM's expected energy decay (see [`crate::details::tail`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hybrid {
    /// Time (s) after which images are replaced by the tail.
    pub transition_s: f64,
    /// Seed of the tail noise: mic m reads its octave-band noise bank
    /// ([`crate::details::tail_noise`]) from an offset drawn from (seed, m).
    pub seed: u64,
}

/// Settings of [`crate::compute_rir`]. `Default` is 44.1 kHz, 343 m/s, 0.5 s, no order
/// limit, rir-generator convention, no high-pass, 81 taps, the default work budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RirOptions {
    /// Sample rate (Hz).
    pub fs_hz: f64,
    /// Speed of sound (m/s).
    pub c_m_s: f64,
    /// RIR length (s); the output has `round(length_s · fs)` samples and images are kept
    /// while their arrival time is inside it (a sphere of radius ≈ c · length_s).
    pub length_s: f64,
    /// Optional limit on the reflection order (sum of reflections on all walls).
    pub max_order: Option<u32>,
    /// Amplitude law and time origin.
    pub convention: Convention,
    /// High-pass filter.
    pub high_pass: HighPass,
    /// Length (taps) of the Hann-windowed sinc fractional delay. 81 is pyroomacoustics',
    /// `2 round(0.004 fs)` (352 at 44.1 kHz) is rir-generator's.
    pub fd_taps: usize,
    /// Per-band air absorption by path length ([`crate::AIR_ATTENUATION_20C`]); turns on
    /// the frequency-dependent render.
    pub air_absorption: bool,
    /// Randomised image positions.
    pub random_ism: Option<RandomIsm>,
    /// Exact images then a diffuse tail.
    pub hybrid: Option<Hybrid>,
    /// Force the per-band render even when every wall is broadband. It is used
    /// automatically whenever a wall or occluder has per-band values or air absorption is on.
    pub frequency_dependent: bool,
    /// Largest accepted estimated work ([`crate::RirCost::work`], kernel-tap × band-lane
    /// operations) for one call; a larger request is refused with
    /// [`crate::SimError::TooLarge`] before any work. Default
    /// [`crate::DEFAULT_WORK_BUDGET`] (a few minutes on two cores); raise it for very
    /// long full-ISM RIRs, lower it to cap the cost of untrusted input.
    pub work_budget: f64,
}

impl Default for RirOptions {
    fn default() -> Self {
        RirOptions {
            fs_hz: 44100.0,
            c_m_s: SPEED_OF_SOUND_M_S,
            length_s: 0.5,
            max_order: None,
            convention: Convention::RirGenerator,
            high_pass: HighPass::None,
            fd_taps: 81,
            air_absorption: false,
            random_ism: None,
            hybrid: None,
            frequency_dependent: false,
            work_budget: DEFAULT_WORK_BUDGET,
        }
    }
}

/// Speed of sound in air at about 20 °C (m/s): the default of [`RirOptions::c_m_s`] and the one
/// value every crate downstream assumes (the scenes' T60 targets, the trainer's lag ranges and
/// steering, the fixture's delays). Defined once here, the leaf that simulates propagation.
pub const SPEED_OF_SOUND_M_S: f64 = 343.0;

/// Smallest accepted speed of sound [`RirOptions::c_m_s`] (m/s).
pub const MIN_C_M_S: f64 = 1.0;
/// Largest accepted speed of sound [`RirOptions::c_m_s`] (m/s): 10⁵, beyond any solid. Near
/// `f64::MAX` the hybrid tail's level `4π c / (V fs)` overflows and the RIR turned NaN
/// (sneak-fuzz, rir seed 1 input 23183, `c = 1e308`).
pub const MAX_C_M_S: f64 = 1.0e5;

/// Largest accepted RIR length (samples): 2^24 ≈ 6.3 min at 44.1 kHz.
pub const MAX_SAMPLES: f64 = 16_777_216.0;

impl RirOptions {
    /// rir-generator's exact settings at `fs`: its `2 round(0.004 fs)`-tap kernel, no HPF.
    pub fn rir_generator(fs: f64) -> Self {
        RirOptions {
            fs_hz: fs,
            fd_taps: 2 * (0.004 * fs).round() as usize,
            ..Default::default()
        }
    }

    /// pyroomacoustics' conventions (β^n/r, +40 samples, 81 taps), no HPF.
    pub fn pyroomacoustics(fs: f64) -> Self {
        RirOptions {
            fs_hz: fs,
            convention: Convention::Pyroomacoustics,
            ..Default::default()
        }
    }

    /// Number of output samples, `round(length_s · fs)`.
    pub fn n_samples(&self) -> usize {
        (self.length_s * self.fs_hz).round() as usize
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        positive("opts.fs_hz", self.fs_hz)?;
        positive("opts.c_m_s", self.c_m_s)?;
        if !(MIN_C_M_S..=MAX_C_M_S).contains(&self.c_m_s) {
            return Err(SimError::InvalidField {
                field: "opts.c_m_s".into(),
                value: self.c_m_s,
                reason: "must be within MIN_C_M_S..=MAX_C_M_S = 1..=1e5 m/s",
            });
        }
        positive("opts.length_s", self.length_s)?;
        positive("opts.work_budget", self.work_budget)?;
        let n = self.length_s * self.fs_hz;
        if n > MAX_SAMPLES {
            return Err(SimError::TooLarge {
                field: "opts.length_s * opts.fs_hz".into(),
                value: n,
                limit: MAX_SAMPLES,
            });
        }
        if n < 1.0 {
            return Err(SimError::InvalidField {
                field: "opts.length_s".into(),
                value: self.length_s,
                reason: "must give at least one sample",
            });
        }
        if self.fd_taps < 2 || self.fd_taps > 4096 {
            return Err(SimError::InvalidField {
                field: "opts.fd_taps".into(),
                value: self.fd_taps as f64,
                reason: "must be in [2, 4096]",
            });
        }
        if let Some(r) = &self.random_ism {
            finite("opts.random_ism.max_displacement_m", r.max_displacement_m)?;
            if r.max_displacement_m < 0.0 || r.max_displacement_m > 1.0 {
                return Err(SimError::InvalidField {
                    field: "opts.random_ism.max_displacement_m".into(),
                    value: r.max_displacement_m,
                    reason: "must be in [0, 1] m",
                });
            }
        }
        if let Some(h) = &self.hybrid {
            finite("opts.hybrid.transition_s", h.transition_s)?;
            if h.transition_s < 0.0 {
                return Err(SimError::InvalidField {
                    field: "opts.hybrid.transition_s".into(),
                    value: h.transition_s,
                    reason: "must be >= 0",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by sneak-fuzz (rir, seed 1, input 23183): `c = 1e308` (finite, positive) was
    /// accepted and the hybrid tail made the RIR NaN.
    #[test]
    fn an_unphysical_speed_of_sound_is_refused_by_name() {
        for c in [1e308, 1.0e5 * (1.0 + 1e-12), 0.5] {
            let o = RirOptions {
                c_m_s: c,
                ..Default::default()
            };
            let e = o.validate().unwrap_err().to_string();
            assert!(
                e.contains("opts.c_m_s") && e.contains("MAX_C_M_S"),
                "{c}: {e}"
            );
        }
        for c in [MIN_C_M_S, 343.0, 1480.0, MAX_C_M_S] {
            RirOptions {
                c_m_s: c,
                ..Default::default()
            }
            .validate()
            .unwrap();
        }
    }
}
