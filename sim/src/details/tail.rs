//! Expected energy decay of a shoebox ISM, used for the hybrid mode's diffuse tail.
//!
//! Images fill space with density 1/V, so in the shell reached at time t (radius r = ct)
//! `4π r² c dt / V` pulses arrive, each of energy `(A g / r)²` (A the convention's
//! amplitude, g the product of reflection coefficients and directivities; a unit
//! band-limited pulse has unit energy). Along direction u a path of length r reflects
//! `r |u_a| / L_a` times on axis a, half on each wall, so its energy decays as
//! `exp(r κ(u))` with `κ(u) = Σ_a |u_a| (ln R_a,lo + ln R_a,hi) / (2 L_a) − m_air`,
//! R = 1 − α the energy reflection. Hence the expected energy per sample at t:
//!
//! `E(t) = 4π c A² G² ⟨S²⟩ / (V fs) · ⟨D²(u) exp(c t κ(u))⟩_u`
//!
//! (the variance of a Poisson pulse train, plus the square of its mean; see
//! [`DecayMoments::mean_decay`]) with D the mic pattern, ⟨S²⟩ the source pattern's diffuse gain and ⟨·⟩_u the mean over
//! directions (a 24×24 equal-area grid on one octant; κ only depends on |u_a|, and the
//! octant-mean of D² is `p² + (1−p)² Σ_a look_a² u_a²`). Unlike a Sabine/Eyring
//! exponential, this keeps the ISM's slower, non-exponential late decay (directions near the
//! long axis meet fewer walls per metre), which is why the full-length ISM shows T20 ≈ 0.6 s
//! in a room whose Sabine RT60 is 0.5 s. The level of the noise part is then calibrated
//! against the exact ISM in the 20 ms before the transition (see `compute.rs`). gpuRIR uses the same idea with a single
//! exponential fitted to a user-given T60.

use crate::band::N_BANDS;
use std::sync::Arc;

/// Grid resolution per octant axis.
const GRID: usize = 24;
/// Envelope evaluated every `STEP` samples, linearly interpolated in between.
const STEP: usize = 64;

/// Direction moments of the decay: `M_k,b(t) = ⟨w_k(u) exp(c t κ_b(u))⟩` with
/// w = (1, u_x², u_y², u_z²), sampled every 64 samples from `start`.
#[derive(Debug, Clone, Default)]
pub struct DecayMoments {
    start: usize,
    n: usize,
    bands: usize,
    /// `[grid point][band][k]`.
    m: Vec<[[f64; 4]; N_BANDS]>,
    /// `⟨exp(c t κ_b(u) / 2)⟩` per grid point and band: the mean amplitude's decay.
    half: Vec<[f64; N_BANDS]>,
}

impl DecayMoments {
    /// Computes the moments for a room of `size` (m), energy reflections
    /// `refl[wall][band]`, air attenuation `air[band]` (1/m), for samples `start..n` at
    /// `fs` with sound speed `c`; `bands` = 1 (broadband, band 0) or 7.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        size: [f64; 3],
        refl: &[[f64; N_BANDS]; 6],
        air: &[f64; N_BANDS],
        c: f64,
        fs: f64,
        start: usize,
        n: usize,
        bands: usize,
    ) -> Self {
        let n_grid = if n > start {
            (n - start).div_ceil(STEP) + 1
        } else {
            0
        };
        let mut m = vec![[[0.0; 4]; N_BANDS]; n_grid];
        let mut half = vec![[0.0; N_BANDS]; n_grid];
        let w = 1.0 / (GRID * GRID) as f64;
        for i in 0..GRID {
            let mu = (i as f64 + 0.5) / GRID as f64;
            let st = (1.0 - mu * mu).sqrt();
            for j in 0..GRID {
                let phi = (j as f64 + 0.5) / GRID as f64 * std::f64::consts::FRAC_PI_2;
                let u = [st * phi.cos(), st * phi.sin(), mu];
                let wk = [w, w * u[0] * u[0], w * u[1] * u[1], w * u[2] * u[2]];
                for b in 0..bands {
                    let mut kappa = -air[b];
                    for a in 0..3 {
                        let ln =
                            refl[2 * a][b].max(1e-300).ln() + refl[2 * a + 1][b].max(1e-300).ln();
                        kappa += u[a] * ln / (2.0 * size[a]);
                    }
                    // Geometric recursion over the grid: one exp per direction and band.
                    let mut e = (kappa * c * start as f64 / fs).exp();
                    let step = (kappa * c * STEP as f64 / fs).exp();
                    let mut eh = (0.5 * kappa * c * start as f64 / fs).exp();
                    let step_h = (0.5 * kappa * c * STEP as f64 / fs).exp();
                    for (g, h) in m.iter_mut().zip(half.iter_mut()) {
                        for k in 0..4 {
                            g[b][k] += wk[k] * e;
                        }
                        h[b] += w * eh;
                        e *= step;
                        eh *= step_h;
                    }
                }
            }
        }
        DecayMoments {
            start,
            n,
            bands,
            m,
            half,
        }
    }

    /// Energy per sample of band `b` at sample `i` (start ≤ i < n), for a mic of pattern
    /// `p` and unit look vector `look`, before the scale factor.
    #[inline]
    pub fn energy(&self, i: usize, b: usize, p: f64, look: &[f64; 3]) -> f64 {
        let x = (i - self.start) as f64 / STEP as f64;
        let g = (x as usize).min(self.m.len().saturating_sub(2));
        let f = x - g as f64;
        let coef = pattern_weights(p, look);
        let at = |g: usize| (0..4).map(|k| coef[k] * self.m[g][b][k]).sum::<f64>();
        if self.m.len() < 2 {
            return self.m.first().map_or(0.0, |_| at(0));
        }
        (1.0 - f) * at(g) + f * at(g + 1)
    }

    /// `⟨exp(c t κ_b(u) / 2)⟩` at sample `i`: with all reflection coefficients positive the
    /// ISM's pulses (≈ 30 per sample at 0.5 s in the anchor room) add up to a slowly
    /// varying mean `ρ ā`, i.e. a DC/low-frequency component that dominates the raw late
    /// energy. The tail reproduces it as `4π r A p p_s / (V fs/c) · ⟨e^{rκ/2}⟩` (ρ the
    /// pulse rate per sample, ā the mean pulse amplitude; the cos term of D averages out).
    #[inline]
    pub fn mean_decay(&self, i: usize, b: usize) -> f64 {
        let x = (i - self.start) as f64 / STEP as f64;
        if self.half.len() < 2 {
            return self.half.first().map_or(0.0, |h| h[b]);
        }
        let g = (x as usize).min(self.half.len() - 2);
        let f = x - g as f64;
        (1.0 - f) * self.half[g][b] + f * self.half[g + 1][b]
    }

    /// [`DecayMoments::energy`] for one mic, its pattern's weights summed once per grid
    /// point: the same values, for the many samples and bands of that mic's tail.
    pub fn for_mic(&self, p: f64, look: &[f64; 3]) -> MicDecay {
        let coef = pattern_weights(p, look);
        let grid = self
            .m
            .iter()
            .map(|g| std::array::from_fn(|b| (0..4).map(|k| coef[k] * g[b][k]).sum::<f64>()))
            .collect();
        MicDecay {
            start: self.start,
            grid,
        }
    }

    /// Number of bands computed (1 or 7).
    pub fn bands(&self) -> usize {
        self.bands
    }

    /// First sample of the tail.
    pub fn start(&self) -> usize {
        self.start
    }

    /// End (exclusive) of the tail.
    pub fn end(&self) -> usize {
        self.n
    }
}

/// Weights of the four moments for a mic of pattern `p` looking along `look`: the octant
/// mean of D² is `p² + (1−p)² Σ_a look_a² u_a²` (module doc).
fn pattern_weights(p: f64, look: &[f64; 3]) -> [f64; 4] {
    let q = 1.0 - p;
    [
        p * p,
        q * q * look[0] * look[0],
        q * q * look[1] * look[1],
        q * q * look[2] * look[2],
    ]
}

/// The envelopes of the last few mics ([`DecayMoments::for_mic`]) by decay model, pattern and
/// look: a recording's mics hear every source and footstep through the same ones, so a
/// workspace keeps them instead of summing each grid again.
#[derive(Debug, Default)]
pub struct MicDecays {
    entries: std::collections::VecDeque<MicDecayEntry>,
}

/// A cached envelope: its model (kept alive, so its address names it), pattern, look.
#[derive(Debug)]
struct MicDecayEntry {
    moments: Arc<DecayMoments>,
    p: u64,
    look: [u64; 3],
    decay: Arc<MicDecay>,
}

impl MicDecays {
    /// Envelopes kept (a standing robot's four mics, or the last four poses' while driving).
    const CAPACITY: usize = 16;

    /// `moments.for_mic(p, look)`, computed once per model, pattern and look.
    pub fn get(&mut self, moments: &Arc<DecayMoments>, p: f64, look: &[f64; 3]) -> Arc<MicDecay> {
        let (pb, lb) = (p.to_bits(), look.map(f64::to_bits));
        if let Some(e) = self
            .entries
            .iter()
            .find(|e| Arc::ptr_eq(&e.moments, moments) && e.p == pb && e.look == lb)
        {
            return e.decay.clone();
        }
        let decay = Arc::new(moments.for_mic(p, look));
        if self.entries.len() == Self::CAPACITY {
            self.entries.pop_front();
        }
        self.entries.push_back(MicDecayEntry {
            moments: moments.clone(),
            p: pb,
            look: lb,
            decay: decay.clone(),
        });
        decay
    }
}

/// One mic's energy envelope per band on the decay model's grid ([`DecayMoments::for_mic`]).
#[derive(Debug, Clone)]
pub struct MicDecay {
    start: usize,
    grid: Vec<[f64; N_BANDS]>,
}

impl MicDecay {
    /// [`DecayMoments::energy`] of this mic at sample `i` (≥ the model's start), band `b`.
    #[inline]
    pub fn energy(&self, i: usize, b: usize) -> f64 {
        let x = (i - self.start) as f64 / STEP as f64;
        let g = (x as usize).min(self.grid.len().saturating_sub(2));
        let f = x - g as f64;
        match self.grid.len() {
            0 => 0.0,
            1 => self.grid[0][b],
            _ => (1.0 - f) * self.grid[g][b] + f * self.grid[g + 1][b],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 5 × 4 × 3 m room, walls absorbing more in the treble, 0.05-s start, 0.6-s end.
    fn model() -> DecayMoments {
        let refl = [std::array::from_fn(|b| 0.9 - 0.08 * b as f64); 6];
        let air = [0.0, 0.0, 0.0, 0.001, 0.002, 0.005, 0.01];
        DecayMoments::new(
            [5.0, 4.0, 3.0],
            &refl,
            &air,
            343.0,
            44_100.0,
            2_205,
            26_460,
            N_BANDS,
        )
    }

    /// The cache gives the envelope `for_mic` computes, once per model, pattern and look, and
    /// forgets the oldest beyond its capacity.
    #[test]
    fn cached_envelopes_are_the_models_and_computed_once() {
        let (a, b) = (Arc::new(model()), Arc::new(model()));
        let mut cache = MicDecays::default();
        let look = [0.6, 0.8, 0.0];
        let first = cache.get(&a, 0.5, &look);
        let fresh = a.for_mic(0.5, &look);
        for i in (2_205..26_460).step_by(101) {
            for band in 0..N_BANDS {
                assert_eq!(first.energy(i, band), fresh.energy(i, band));
            }
        }
        assert!(Arc::ptr_eq(&first, &cache.get(&a, 0.5, &look)));
        // Another model (equal numbers, another object), pattern or look is another entry.
        assert!(!Arc::ptr_eq(&first, &cache.get(&b, 0.5, &look)));
        assert!(!Arc::ptr_eq(&first, &cache.get(&a, 0.4, &look)));
        assert!(!Arc::ptr_eq(&first, &cache.get(&a, 0.5, &[0.8, 0.6, 0.0])));
        for k in 0..MicDecays::CAPACITY {
            cache.get(&a, 0.01 * k as f64, &look);
        }
        assert_eq!(cache.entries.len(), MicDecays::CAPACITY);
        assert!(!Arc::ptr_eq(&first, &cache.get(&a, 0.5, &look)));
    }

    #[test]
    fn a_mics_envelope_is_the_models_energy_at_every_sample() {
        let tm = model();
        let look = [0.6, 0.8, 0.0];
        let mic = tm.for_mic(0.5, &look);
        for i in (2_205..26_460).step_by(37) {
            for b in 0..N_BANDS {
                assert_eq!(
                    mic.energy(i, b),
                    tm.energy(i, b, 0.5, &look),
                    "sample {i}, band {b}"
                );
            }
        }
        // The treble decays faster.
        assert!(mic.energy(20_000, 6) < mic.energy(20_000, 0));
    }
}
