//! Spectrogram features, exactly as the original (`dataset.py`), plus one set of our own.
//!
//! **`paper`** (2 channels per mic). The clip is first scaled by one RMS gain to 0.02 (all
//! channels together, [`crate::audio::normalize_rms`]). Then, per mic, a centred STFT with
//! n_fft 512, a periodic Hann window of 512, hop 128 and zero padding of 256 on each side gives
//! 257 bins × 345 frames for 44 100 samples (librosa 0.10 `stft(center=True, pad_mode="constant")`).
//! Channel 0 is `librosa.amplitude_to_db(real(X), ref=np.max)`:
//! 20·log10(max(|Re X|, 1e-5) / max(max|Re X|, 1e-5)), floored at (its maximum − 80 dB), so in
//! [−80, 0]; the reference is per clip and per mic. Channel 1 is the linear Im X.
//!
//! **`logmag-ipd`** (ours, 3 channels per mic, for the ablations). Channel 0 is the log magnitude
//! |X| in dB relative to the loudest bin of *all* mics (so inter-mic level differences survive),
//! floored at −80 dB and mapped to [0, 1] by (dB + 80)/80. Channels 1 and 2 are cos and sin of the
//! inter-mic phase difference φ_i − φ_{(i+1) mod M} (a ring of mic pairs; for one mic both are
//! cos 0 = 1 and sin 0 = 0). All channels are bounded, unlike the paper's raw Im.
//!
//! Feature maps are stored row-major as `[mic][channel][bin][frame]` in one `Vec<f32>`.
//!
//! The transform itself, its sizes and frame count are `sneak-doa`'s `stft` ([`Stft`],
//! re-exported here), which GCC-PHAT and the per-mic levels start from too.

pub use sneak_doa::stft;

pub use stft::{AMIN, HOP, N_BINS, N_FFT, Stft, TOP_DB, n_frames};

use serde::{Deserialize, Serialize};

/// Which feature set.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Hash, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FeatureKind {
    /// The original's: dB of |Re X| (per-mic reference) and linear Im X.
    #[default]
    Paper,
    /// Ours: global-reference log magnitude plus cos/sin of ring inter-mic phase differences.
    LogmagIpd,
    /// Energy-weighted GCC-PHAT of every mic pair over the array's lag range, in time segments
    /// ([`crate::gcc::GccSegments`]); needs the layout, so it is computed by
    /// [`crate::featurizer::Featurizer`], not by [`compute`].
    GccPhat,
    /// [`FeatureKind::GccPhat`] steered to a grid of azimuths × elevations
    /// ([`crate::srp::SrpMap`]): a function of direction, not of mic pairs.
    SrpPhat,
}

impl FeatureKind {
    /// Channels per mic (2 or 3).
    pub fn channels(self) -> usize {
        match self {
            FeatureKind::Paper => 2,
            FeatureKind::LogmagIpd => 3,
            FeatureKind::GccPhat => 1,
            FeatureKind::SrpPhat => crate::srp::ELEVATIONS_DEG.len(),
        }
    }
    /// Every kind, in declaration order.
    pub const ALL: [FeatureKind; 4] = [
        FeatureKind::Paper,
        FeatureKind::LogmagIpd,
        FeatureKind::GccPhat,
        FeatureKind::SrpPhat,
    ];

    /// The kind's name in configs and on the command line (its serde name).
    pub fn name(self) -> &'static str {
        match self {
            FeatureKind::Paper => "paper",
            FeatureKind::LogmagIpd => "logmag-ipd",
            FeatureKind::GccPhat => "gcc-phat",
            FeatureKind::SrpPhat => "srp-phat",
        }
    }

    /// Parses a [`FeatureKind::name`]: `paper` / `logmag-ipd` / `gcc-phat` / `srp-phat`.
    pub fn parse(s: &str) -> Option<Self> {
        FeatureKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// Shape of one clip's feature map: mics, channels per mic, bins, frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FeatureShape {
    /// Mics.
    pub mics: usize,
    /// Channels per mic.
    pub channels: usize,
    /// Frequency bins (257).
    pub bins: usize,
    /// Frames (345 for 1 s).
    pub frames: usize,
}

impl FeatureShape {
    /// For `mics` mics, `kind` features and clips of `samples` samples.
    pub fn new(mics: usize, kind: FeatureKind, samples: usize) -> Self {
        FeatureShape {
            mics,
            channels: kind.channels(),
            bins: N_BINS,
            frames: n_frames(samples),
        }
    }
    /// Total floats.
    pub fn len(&self) -> usize {
        self.mics * self.channels * self.bins * self.frames
    }
    /// True for a zero-sized shape.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
/// librosa `amplitude_to_db(a, ref=np.max, amin=1e-5, top_db=80)` in place on magnitudes.
fn amplitude_to_db_ref_max(mag: &mut [f32], reference: f32) {
    let r = 20.0 * reference.max(AMIN).log10();
    let mut mx = f32::NEG_INFINITY;
    for v in mag.iter_mut() {
        *v = 20.0 * v.max(AMIN).log10() - r;
        mx = mx.max(*v);
    }
    let floor = mx - TOP_DB;
    for v in mag.iter_mut() {
        *v = v.max(floor);
    }
}

/// Features of RMS-normalised audio (normalise first with [`crate::audio::normalize_rms`]).
/// Returns `[mic][channel][bin][frame]`; empty for [`FeatureKind::GccPhat`], which needs the
/// layout ([`crate::featurizer::Featurizer`]).
pub fn compute(kind: FeatureKind, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
    if matches!(kind, FeatureKind::GccPhat | FeatureKind::SrpPhat) {
        return Vec::new();
    }
    let m = channels.len();
    let n = channels.first().map_or(0, Vec::len);
    let shape = FeatureShape::new(m, kind, n);
    let plane = shape.bins * shape.frames;
    let mut out = vec![0.0; shape.len()];
    let spectra: Vec<(Vec<f32>, Vec<f32>)> = channels.iter().map(|c| stft.process(c)).collect();
    match kind {
        FeatureKind::GccPhat | FeatureKind::SrpPhat => {}
        FeatureKind::Paper => {
            for (i, (re, im)) in spectra.iter().enumerate() {
                let base = i * 2 * plane;
                let mut mag: Vec<f32> = re.iter().map(|v| v.abs()).collect();
                let mx = mag.iter().cloned().fold(0.0f32, f32::max);
                amplitude_to_db_ref_max(&mut mag, mx);
                out[base..base + plane].copy_from_slice(&mag);
                out[base + plane..base + 2 * plane].copy_from_slice(im);
            }
        }
        FeatureKind::LogmagIpd => {
            let mut gmax = 0.0f32;
            for (re, im) in &spectra {
                for (a, b) in re.iter().zip(im) {
                    gmax = gmax.max(a.hypot(*b));
                }
            }
            let r = 20.0 * gmax.max(AMIN).log10();
            for i in 0..m {
                let (re, im) = &spectra[i];
                let (re2, im2) = &spectra[(i + 1) % m];
                let base = i * 3 * plane;
                for p in 0..plane {
                    let db = (20.0 * re[p].hypot(im[p]).max(AMIN).log10() - r).max(-TOP_DB);
                    out[base + p] = (db + TOP_DB) / TOP_DB;
                    let d = im[p].atan2(re[p]) - im2[p].atan2(re2[p]);
                    out[base + plane + p] = d.cos();
                    out[base + 2 * plane + p] = d.sin();
                }
            }
        }
    }
    out
}

/// Normalises a copy of `channels` to RMS 0.02 and computes its features.
pub fn features_of(kind: FeatureKind, channels: &[Vec<f32>], stft: &mut Stft) -> Vec<f32> {
    let mut c = channels.to_vec();
    crate::audio::normalize_rms(&mut c);
    compute(kind, &c, stft)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(v: &[f32], s: FeatureShape, mic: usize, ch: usize, bin: usize, frame: usize) -> f32 {
        v[((mic * s.channels + ch) * s.bins + bin) * s.frames + frame]
    }

    #[test]
    fn names_are_the_serde_names_and_parse_back() {
        for k in FeatureKind::ALL {
            assert_eq!(
                serde_json::to_string(&k).unwrap(),
                format!("\"{}\"", k.name())
            );
            assert_eq!(FeatureKind::parse(k.name()), Some(k));
        }
        assert_eq!(FeatureKind::parse("mfcc"), None);
    }

    #[test]
    fn shape_is_2_257_345_per_mic() {
        let x = vec![vec![0.1f32; 44100]; 4];
        let f = features_of(FeatureKind::Paper, &x, &mut Stft::new());
        let s = FeatureShape::new(4, FeatureKind::Paper, 44100);
        assert_eq!((s.channels, s.bins, s.frames), (2, 257, 345));
        assert_eq!(f.len(), 4 * 2 * 257 * 345);
        let s3 = FeatureShape::new(4, FeatureKind::LogmagIpd, 44100);
        assert_eq!(
            features_of(FeatureKind::LogmagIpd, &x, &mut Stft::new()).len(),
            s3.len()
        );
    }

    /// Hand-checked: a constant signal. A periodic Hann window of N sums to N/2 and its DFT is
    /// N/2 at bin 0 and −N/4 at bins ±1, zero elsewhere. So, in a frame fully inside the clip,
    /// |Re| is 256·a at bin 0 (the maximum: 0 dB), 128·a at bin 1 (20·log10(1/2) = −6.02 dB) and
    /// ~0 elsewhere (floored at −80 dB); Im is 0.
    #[test]
    fn constant_signal_hand_checked() {
        let x = vec![vec![0.3f32; 44100]];
        let s = FeatureShape::new(1, FeatureKind::Paper, 44100);
        let f = features_of(FeatureKind::Paper, &x, &mut Stft::new());
        let t = 100;
        assert!(at(&f, s, 0, 0, 0, t).abs() < 1e-3);
        assert!((at(&f, s, 0, 0, 1, t) + 6.0206).abs() < 1e-3);
        assert!((at(&f, s, 0, 0, 5, t) + 80.0).abs() < 1e-3);
        assert!(at(&f, s, 0, 1, 0, t).abs() < 1e-4);
        // Edge frame 0 is half zero padding: smaller, but finite and >= -80.
        assert!(at(&f, s, 0, 0, 0, 0) < 0.0 && at(&f, s, 0, 0, 0, 0) >= -80.0);
    }

    /// Hand-checked: sin(2π·64·n/512) of amplitude A. Frame starts are multiples of 128 − 256,
    /// so every inner frame sees the same phase, and X[64] = −i·(N/4)·A = −128·A·i. After RMS
    /// normalisation to 0.02, A = 0.02·√2, so Im X[64] = −128·0.028284 = −3.6204.
    #[test]
    fn sine_imaginary_part_hand_checked() {
        let x: Vec<f32> = (0..44100)
            .map(|n| (2.0 * std::f64::consts::PI * 64.0 * n as f64 / 512.0).sin() as f32)
            .collect();
        let s = FeatureShape::new(1, FeatureKind::Paper, 44100);
        let f = features_of(FeatureKind::Paper, &[x], &mut Stft::new());
        let im = at(&f, s, 0, 1, 64, 150);
        assert!((im + 128.0 * 0.02 * 2f32.sqrt()).abs() < 2e-3, "{im}");
        // Re at bin 64 is ~0, so channel 0 there is at the floor, well below the Im peak.
        assert!(at(&f, s, 0, 0, 64, 150) < -40.0);
    }

    #[test]
    fn logmag_keeps_inter_mic_level() {
        let a: Vec<f32> = (0..44100)
            .map(|n| ((n * 7919) % 1000) as f32 / 1000.0 - 0.5)
            .collect();
        let b: Vec<f32> = a.iter().map(|v| v * 0.5).collect();
        let s = FeatureShape::new(2, FeatureKind::LogmagIpd, 44100);
        let f = features_of(FeatureKind::LogmagIpd, &[a, b], &mut Stft::new());
        let d = (at(&f, s, 0, 0, 40, 100) - at(&f, s, 1, 0, 40, 100)) * 80.0;
        assert!((d - 6.0206).abs() < 0.01, "{d}");
        assert!((at(&f, s, 0, 1, 40, 100) - 1.0).abs() < 1e-4); // same phase: cos 0
    }
}
