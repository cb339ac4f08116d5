//! [`SampleBank`]: recorded footsteps, resampled once with rubato, drawn with gain and pitch
//! jitter.

use super::error::{Result, SoundError};
use crate::Style;
use rand::{Rng, RngExt};
use rubato::audioadapter_buffers::direct::InterleavedSlice;
use rubato::{Async, FixedAsync, Resampler, SincInterpolationParameters, WindowFunction};
use serde::{Deserialize, Serialize};
use sneak_format::FormatError;
use std::path::{Path, PathBuf};

/// How a [`SampleBank`] turns a recording into a step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BankConfig {
    /// Per-draw gain jitter, ± dB (uniform). Default 3.
    pub gain_jitter_db: f32,
    /// Per-draw pitch jitter, ± semitones (uniform; resampling, so the duration changes by the
    /// same factor). Default 1. 0 disables resampling at draw time.
    pub pitch_jitter_semitones: f32,
    /// Sound pressure at 1 m, Pa, that a digital full-scale sample (1.0) stands for. Default
    /// 0.2 Pa (80 dB SPL), so that a recording peaking at −12 dBFS plays at ≈ 68 dB SPL peak.
    pub full_scale_pa: f32,
}

impl Default for BankConfig {
    fn default() -> Self {
        BankConfig {
            gain_jitter_db: 3.0,
            pitch_jitter_semitones: 1.0,
            full_scale_pa: 0.2,
        }
    }
}

impl BankConfig {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        if !(self.gain_jitter_db.is_finite() && (0.0..=20.0).contains(&self.gain_jitter_db)) {
            return Err(SoundError::config(
                "gain_jitter_db",
                self.gain_jitter_db,
                "must lie in 0..=20 dB",
            ));
        }
        if !(self.pitch_jitter_semitones.is_finite()
            && (0.0..=12.0).contains(&self.pitch_jitter_semitones))
        {
            return Err(SoundError::config(
                "pitch_jitter_semitones",
                self.pitch_jitter_semitones,
                "must lie in 0..=12 semitones",
            ));
        }
        if !(self.full_scale_pa.is_finite() && self.full_scale_pa > 0.0) {
            return Err(SoundError::config(
                "full_scale_pa",
                self.full_scale_pa,
                "must be a positive pressure in Pa",
            ));
        }
        Ok(())
    }
}

/// Lowest sample rate accepted in a footstep WAV file (Hz): the resampler's
/// ([`sneak_format::resample::MIN_RATE_HZ`]). Below it a short file stands for hours of audio,
/// and resampling it to the bank's rate takes minutes and gigabytes.
pub const MIN_WAV_RATE_HZ: u32 = sneak_format::resample::MIN_RATE_HZ;
/// Highest sample rate accepted in a footstep WAV file (Hz); rubato's FFT sizes grow with it.
pub const MAX_WAV_RATE_HZ: u32 = sneak_format::resample::MAX_RATE_HZ;

/// One recording, at the bank's rate, in digital units (full scale 1.0).
#[derive(Clone, Debug)]
struct Clip {
    samples: Vec<f32>,
}

/// A folder of recorded footstep WAVs.
///
/// Layout: `.wav` files (any case of the extension) at the top of the folder form the general
/// pool; files in subfolders named after a style (`still/`, `sneaky/`, `normal/`, `loud/`)
/// form that style's pool. Other files and folders are ignored; files are read in name order.
/// Every file must be mono PCM (8/16/24/32-bit integer or 32-bit float) at any rate; it is
/// resampled once at load to the bank's rate with rubato's synchronous FFT resampler.
///
/// [`draw`](SampleBank::draw) picks a clip from the style's pool (the general pool when that
/// is empty, every clip when both are), applies a uniform gain jitter and a pitch jitter
/// (rubato's asynchronous sinc resampler), and returns Pa at 1 m via
/// [`BankConfig::full_scale_pa`].
#[derive(Clone, Debug)]
pub struct SampleBank {
    dir: PathBuf,
    fs_hz: f64,
    cfg: BankConfig,
    general: Vec<Clip>,
    by_style: [Vec<Clip>; 4],
}

impl SampleBank {
    /// Loads `dir` with [`BankConfig::default`], resampling to `fs_hz`.
    ///
    /// - Allocates: every clip.
    pub fn load(dir: &Path, fs_hz: f64) -> Result<SampleBank> {
        SampleBank::load_with(dir, fs_hz, BankConfig::default())
    }

    /// Loads `dir`, resampling to `fs_hz` (an integer rate, 8 kHz to 384 kHz).
    ///
    /// Errors: [`SoundError::ReadDir`] (folder unreadable), [`SoundError::EmptyBank`] (no WAV),
    /// [`SoundError::Wav`] (corrupt or unsupported file), [`SoundError::NotMono`],
    /// [`SoundError::EmptyWav`], [`SoundError::WavRate`] (a file's rate outside
    /// [`MIN_WAV_RATE_HZ`]..=[`MAX_WAV_RATE_HZ`]), [`SoundError::NonFiniteWav`] (a NaN/inf
    /// sample), [`SoundError::SampleOutOfRange`], [`SoundError::Resample`], [`SoundError::InvalidConfig`],
    /// [`SoundError::InvalidSampleRate`]; each names the file or field.
    ///
    /// - Allocates: every clip.
    pub fn load_with(dir: &Path, fs_hz: f64, cfg: BankConfig) -> Result<SampleBank> {
        cfg.validate()?;
        check_rate(fs_hz)?;
        let general = load_folder(dir, fs_hz)?;
        let mut by_style: [Vec<Clip>; 4] = Default::default();
        for style in Style::ALL {
            let sub = dir.join(style.name());
            if sub.is_dir() {
                by_style[style_slot(style)] = load_folder(&sub, fs_hz)?;
            }
        }
        let bank = SampleBank {
            dir: dir.to_path_buf(),
            fs_hz,
            cfg,
            general,
            by_style,
        };
        if bank.is_empty() {
            return Err(SoundError::EmptyBank {
                dir: dir.to_path_buf(),
            });
        }
        Ok(bank)
    }

    /// The folder it was loaded from.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The rate of every clip and draw, Hz.
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The draw settings.
    pub fn config(&self) -> &BankConfig {
        &self.cfg
    }

    /// Number of clips in all pools.
    pub fn len(&self) -> usize {
        self.general.len() + self.by_style.iter().map(Vec::len).sum::<usize>()
    }

    /// Always false for a loaded bank (loading fails on an empty folder).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of clips in `style`'s own subfolder.
    pub fn style_len(&self, style: Style) -> usize {
        self.by_style[style_slot(style)].len()
    }

    /// One step for `style`: a random clip with gain and pitch jitter, in Pa at 1 m.
    ///
    /// The same `rng` state gives the same samples. Draw order: clip index, gain, pitch.
    ///
    /// - Allocates: the output (and a resampler when pitch jitter is on).
    pub fn draw<R: Rng + ?Sized>(&self, style: Style, rng: &mut R) -> Vec<f32> {
        let own = &self.by_style[style_slot(style)];
        let clip = if !own.is_empty() {
            &own[rng.random_range(0..own.len())]
        } else if !self.general.is_empty() {
            &self.general[rng.random_range(0..self.general.len())]
        } else {
            let mut k = rng.random_range(0..self.len());
            let mut found = None;
            for pool in &self.by_style {
                if k < pool.len() {
                    found = Some(&pool[k]);
                    break;
                }
                k -= pool.len();
            }
            found.expect("k < len() and the general pool is empty")
        };
        let gain_db = if self.cfg.gain_jitter_db > 0.0 {
            rng.random_range(-self.cfg.gain_jitter_db..=self.cfg.gain_jitter_db)
        } else {
            0.0
        };
        let semis = if self.cfg.pitch_jitter_semitones > 0.0 {
            rng.random_range(-self.cfg.pitch_jitter_semitones..=self.cfg.pitch_jitter_semitones)
        } else {
            0.0
        };
        let gain = self.cfg.full_scale_pa * 10f32.powf(gain_db / 20.0);
        let mut out = if semis != 0.0 {
            pitch_shift(&clip.samples, f64::from(semis))
        } else {
            clip.samples.clone()
        };
        for v in &mut out {
            *v *= gain;
        }
        out
    }
}

fn style_slot(style: Style) -> usize {
    usize::from(style.class_index() - 1)
}

fn check_rate(fs_hz: f64) -> Result<()> {
    if fs_hz.is_finite() && fs_hz.fract() == 0.0 && (8_000.0..=384_000.0).contains(&fs_hz) {
        Ok(())
    } else {
        Err(SoundError::InvalidSampleRate {
            fs_hz,
            reason: "a sample bank needs an integer rate in 8000..=384000 Hz",
        })
    }
}

/// Reads every `.wav` directly in `dir`, in name order.
fn load_folder(dir: &Path, fs_hz: f64) -> Result<Vec<Clip>> {
    let entries = std::fs::read_dir(dir).map_err(|source| SoundError::ReadDir {
        dir: dir.to_path_buf(),
        source,
    })?;
    let mut paths = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| SoundError::ReadDir {
            dir: dir.to_path_buf(),
            source,
        })?;
        let path = entry.path();
        let is_wav = path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("wav"));
        if is_wav && path.is_file() {
            paths.push(path);
        }
    }
    paths.sort();
    paths
        .into_iter()
        .map(|p| read_wav_mono(&p, fs_hz).map(|samples| Clip { samples }))
        .collect()
}

/// Reads one mono WAV (8/16/24/32-bit integer or 32-bit float) with sneak-format's reader and
/// resamples it to `fs_hz` with its FFT resampler ([`sneak_format::resample::resample`]; its
/// delay is trimmed, so the output lines up with the input and has `ceil(len · fs_hz / rate)`
/// samples). Integer samples are scaled to ±1 full scale. The file's rate must lie in
/// [`MIN_WAV_RATE_HZ`]..=[`MAX_WAV_RATE_HZ`] and every sample be finite and within
/// ±[`sneak_format::wav::MAX_ABS_SAMPLE`].
///
/// - Allocates: the samples.
pub fn read_wav_mono(path: &Path, fs_hz: f64) -> Result<Vec<f32>> {
    check_rate(fs_hz)?;
    let p = || path.to_path_buf();
    let info = sneak_format::wav_info(path).map_err(|e| SoundError::Wav {
        path: p(),
        source: Box::new(e),
    })?;
    if info.channels != 1 {
        return Err(SoundError::NotMono {
            path: p(),
            channels: u16::try_from(info.channels).unwrap_or(u16::MAX),
        });
    }
    if !(MIN_WAV_RATE_HZ..=MAX_WAV_RATE_HZ).contains(&info.sample_rate) {
        return Err(SoundError::WavRate {
            path: p(),
            rate_hz: info.sample_rate,
        });
    }
    let audio = sneak_format::read_wav(path).map_err(|e| match e {
        FormatError::EmptyWav { .. } => SoundError::EmptyWav { path: p() },
        FormatError::NonFinite { frame, value, .. } => SoundError::NonFiniteWav {
            path: p(),
            index: frame,
            value,
        },
        FormatError::OutOfRange { frame, value, .. } => SoundError::SampleOutOfRange {
            path: p(),
            index: frame,
            value,
        },
        e => SoundError::Wav {
            path: p(),
            source: Box::new(e),
        },
    })?;
    let rate = audio.sample_rate;
    let samples = audio.channels.into_iter().next().unwrap_or_default();
    // check_rate made fs_hz a whole number of Hz in 8000..=384000.
    let target = fs_hz as u32;
    if rate == target {
        return Ok(samples);
    }
    let mut out =
        sneak_format::resample::resample(&[samples], rate, target, path).map_err(|e| {
            SoundError::Resample {
                path: p(),
                from_hz: f64::from(rate),
                to_hz: fs_hz,
                source: Box::new(e),
            }
        })?;
    Ok(out.pop().unwrap_or_default())
}

/// Plays `x` `2^(semitones/12)` times faster (higher and shorter) with rubato's asynchronous
/// sinc resampler (128-tap BlackmanHarris2 sinc, cubic interpolation).
fn pitch_shift(x: &[f32], semitones: f64) -> Vec<f32> {
    let ratio = 2f64.powf(-semitones / 12.0);
    let params = SincInterpolationParameters::new(128, WindowFunction::BlackmanHarris2);
    let mut r = Async::<f32>::new_sinc(ratio, 1.0, &params, 1024, 1, FixedAsync::Input).expect(
        "ratio within 2^(±1) and valid sinc parameters (BankConfig::validate bounds the jitter)",
    );
    let input = InterleavedSlice::new(x, 1, x.len()).expect("a mono slice of its own length");
    r.process_all(&input, x.len(), None)
        .expect("buffers sized by process_all")
        .take_data()
}
