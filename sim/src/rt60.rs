//! Reverberation time: Sabine and Eyring theory (both directions) and Schroeder-integrated
//! decay measured from an RIR.
//!
//! Sabine: `T60 = 24 ln(10) V / (c Σ_w S_w α_w)`. Eyring: `T60 = 24 ln(10) V / (−c S ln(1 − ᾱ))`
//! with `ᾱ = Σ_w S_w α_w / S` (V in m³, S in m², c in m/s). Note that a full-length shoebox
//! ISM decays more slowly than both (T20 ≈ 0.58–0.66 s for a Sabine 0.5 s room, see
//! `docs/sim.md`): use them as targets for absorption, not as test oracles for ISM decay.

use crate::band::Bands;
use crate::error::{Result, SimError, positive};
use crate::room::Room;

const K60: f64 = 24.0 * std::f64::consts::LN_10;

/// Sabine reverberation time (s) per band.
pub fn sabine(room: &Room, c: f64) -> Bands {
    let areas = room.wall_areas();
    Bands(std::array::from_fn(|b| {
        let a: f64 = room
            .walls
            .iter()
            .zip(areas)
            .map(|(w, s)| s * w.bands().0[b])
            .sum();
        K60 * room.volume() / (c * a)
    }))
}

/// Eyring reverberation time (s) per band.
pub fn eyring(room: &Room, c: f64) -> Bands {
    let areas = room.wall_areas();
    let s = room.surface();
    Bands(std::array::from_fn(|b| {
        let a: f64 = room
            .walls
            .iter()
            .zip(areas)
            .map(|(w, sw)| sw * w.bands().0[b])
            .sum::<f64>()
            / s;
        K60 * room.volume() / (-c * s * (1.0 - a).ln())
    }))
}

fn check(size: [f64; 3], rt60: f64, c: f64) -> Result<(f64, f64)> {
    for (i, &l) in size.iter().enumerate() {
        positive(format!("size[{i}]"), l)?;
    }
    positive("rt60", rt60)?;
    positive("c", c)?;
    let v = size[0] * size[1] * size[2];
    let s = 2.0 * (size[0] * size[1] + size[0] * size[2] + size[1] * size[2]);
    Ok((v, s))
}

/// Uniform energy absorption α giving the Sabine `rt60` (s): `α = 24 ln(10) V / (c S T60)`.
/// Errors (naming `rt60`) if the room is too large for that RT60 (α > 1).
pub fn absorption_for_rt60_sabine(size: [f64; 3], rt60: f64, c: f64) -> Result<f64> {
    let (v, s) = check(size, rt60, c)?;
    let a = K60 * v / (c * s * rt60);
    if a > 1.0 {
        return Err(SimError::InvalidField {
            field: "rt60".into(),
            value: rt60,
            reason: "too short for this room (Sabine absorption > 1)",
        });
    }
    Ok(a)
}

/// Uniform energy absorption α giving the Eyring `rt60` (s): `α = 1 − exp(−24 ln(10) V / (c S T60))`.
pub fn absorption_for_rt60_eyring(size: [f64; 3], rt60: f64, c: f64) -> Result<f64> {
    let (v, s) = check(size, rt60, c)?;
    Ok(1.0 - (-K60 * v / (c * s * rt60)).exp())
}

/// Decay times (s) measured from an RIR, each extrapolated to 60 dB; NaN when the decay
/// curve does not reach the fit range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decay {
    /// Early decay time: fit from 0 to −10 dB, ×6.
    pub edt_s: f64,
    /// Fit from −5 to −25 dB, ×3.
    pub t20_s: f64,
    /// Fit from −5 to −35 dB, ×2.
    pub t30_s: f64,
}

/// Schroeder backward-integrated energy decay curve in dB (0 dB at the start).
pub fn schroeder_db(rir: &[f32]) -> Vec<f64> {
    let mut e = vec![0.0f64; rir.len()];
    let mut acc = 0.0;
    for i in (0..rir.len()).rev() {
        acc += (rir[i] as f64).powi(2);
        e[i] = acc;
    }
    let total = acc.max(f64::MIN_POSITIVE);
    e.iter()
        .map(|&v| 10.0 * (v / total).max(1e-300).log10())
        .collect()
}

/// Least-squares slope (dB/s) of the decay curve between `hi` and `lo` dB (hi > lo),
/// converted into a 60 dB time.
fn fit(edc: &[f64], fs: f64, hi: f64, lo: f64) -> f64 {
    let Some(i0) = edc.iter().position(|&v| v <= hi) else {
        return f64::NAN;
    };
    let Some(i1) = edc.iter().position(|&v| v <= lo) else {
        return f64::NAN;
    };
    if i1 <= i0 + 1 {
        return f64::NAN;
    }
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    let k = (i1 - i0) as f64;
    for (i, &y) in edc[i0..i1].iter().enumerate() {
        let x = i as f64 / fs;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    let slope = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    if slope < 0.0 { -60.0 / slope } else { f64::NAN }
}

/// EDT, T20 and T30 of `rir` at `fs` (Hz), by Schroeder backward integration and
/// least-squares line fits (ISO 3382 ranges).
pub fn measure(rir: &[f32], fs: f64) -> Decay {
    let edc = schroeder_db(rir);
    Decay {
        edt_s: fit(&edc, fs, 0.0, -10.0),
        t20_s: fit(&edc, fs, -5.0, -25.0),
        t30_s: fit(&edc, fs, -5.0, -35.0),
    }
}

impl Room {
    /// A shoebox whose uniform broadband absorption gives the Sabine reverberation time
    /// `rt60` (s) at sound speed `c` (m/s): α = 24 ln(10) V / (c S T60)
    /// (see [`absorption_for_rt60_sabine`]). Errors if the room is too large for that RT60
    /// (α > 1). (Here, beside the formula it inverts, rather than in `room.rs`.)
    pub fn from_rt60_sabine(size: [f64; 3], rt60: f64, c: f64) -> Result<Self> {
        let a = absorption_for_rt60_sabine(size, rt60, c)?;
        Ok(Room::shoebox(size, a))
    }
}
