//! Sample-bank tests: loading WAVs of other rates and formats, resampling with rubato, typed
//! errors naming the file, and reproducible draws. Each test writes its own WAVs into a fresh
//! folder under `std::env::temp_dir()`.

use sneak_footsteps::Style;
use sneak_footsteps::sound::{
    BankConfig, Floor, FootstepSource, SampleBank, Shoe, SoundError, band_energy, read_wav_mono,
    step_rng,
};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const FS_HZ: f64 = 44_100.0;

/// A fresh, empty folder for one test; removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let p = std::env::temp_dir().join(format!("sneak-sound-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn tone(freq_hz: f64, rate_hz: u32, dur_s: f64, amp: f64) -> Vec<f64> {
    let n = (dur_s * f64::from(rate_hz)) as usize;
    (0..n)
        .map(|i| amp * (2.0 * PI * freq_hz * i as f64 / f64::from(rate_hz)).sin())
        .collect()
}

fn write_i16(path: &Path, rate_hz: u32, channels: u16, x: &[f64]) {
    let spec = hound::WavSpec {
        channels,
        sample_rate: rate_hz,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for v in x {
        for _ in 0..channels {
            w.write_sample((v * 32767.0).round() as i16).unwrap();
        }
    }
    w.finalize().unwrap();
}

fn write_f32(path: &Path, rate_hz: u32, x: &[f64]) {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: rate_hz,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for v in x {
        w.write_sample(*v as f32).unwrap();
    }
    w.finalize().unwrap();
}

fn write_i24(path: &Path, rate_hz: u32, x: &[f64]) {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: rate_hz,
        bits_per_sample: 24,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(path, spec).unwrap();
    for v in x {
        w.write_sample((v * 8_388_607.0).round() as i32).unwrap();
    }
    w.finalize().unwrap();
}

/// Frequency of the largest FFT bin, refined by parabolic interpolation on log magnitude.
fn peak_hz(x: &[f32], fs_hz: f64) -> f64 {
    let n = 1 << 16;
    let mut buf: Vec<f64> = x.iter().map(|v| f64::from(*v)).collect();
    // Hann window against leakage.
    let len = buf.len();
    for (i, v) in buf.iter_mut().enumerate() {
        *v *= 0.5 - 0.5 * (2.0 * PI * i as f64 / len as f64).cos();
    }
    buf.resize(n, 0.0);
    let fft = realfft::RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).unwrap();
    let mag: Vec<f64> = spec.iter().map(|c| c.norm().max(1e-30).ln()).collect();
    let k = (1..mag.len() - 1)
        .max_by(|&a, &b| mag[a].total_cmp(&mag[b]))
        .unwrap();
    let (a, b, c) = (mag[k - 1], mag[k], mag[k + 1]);
    let delta = 0.5 * (a - c) / (a - 2.0 * b + c);
    (k as f64 + delta) * fs_hz / n as f64
}

fn exact() -> BankConfig {
    BankConfig {
        gain_jitter_db: 0.0,
        pitch_jitter_semitones: 0.0,
        full_scale_pa: 1.0,
    }
}

#[test]
fn a_1_khz_tone_at_48_khz_16_bit_stays_1_khz_at_44_1_khz() {
    let d = TempDir::new("tone48");
    let path = d.0.join("tone.wav");
    write_i16(&path, 48_000, 1, &tone(1000.0, 48_000, 0.5, 0.5));
    let y = read_wav_mono(&path, FS_HZ).unwrap();
    let f = peak_hz(&y, FS_HZ);
    println!(
        "48 kHz 16-bit 1 kHz tone after resampling: {} samples, peak at {f:.3} Hz",
        y.len()
    );
    assert!((y.len() as i64 - 22_050).abs() <= 1, "length {}", y.len());
    assert!((f - 1000.0).abs() < 0.5, "peak at {f} Hz");
    // The energy stays in the tone's band, and the amplitude is preserved.
    let total = band_energy(&y, FS_HZ, 0.0, f64::INFINITY);
    let in_band = band_energy(&y, FS_HZ, 950.0, 1050.0) / total;
    println!("share of energy within 950–1050 Hz: {in_band:.4}");
    assert!(in_band > 0.99, "{in_band}"); // the rest is the rectangular edges’ leakage
    let mid_peak = y[2000..20_000].iter().fold(0f32, |m, v| m.max(v.abs()));
    assert!((mid_peak - 0.5).abs() < 0.005, "amplitude {mid_peak}");
    // Through a bank with jitter off, a draw is exactly the resampled file (× full_scale_pa).
    let bank = SampleBank::load_with(&d.0, FS_HZ, exact()).unwrap();
    assert_eq!(bank.draw(Style::Normal, &mut step_rng(0, 0, 0)), y);
}

#[test]
fn float_and_24_bit_files_at_other_rates_load_and_resample() {
    let d = TempDir::new("formats");
    write_f32(
        &d.0.join("a_float_22k.wav"),
        22_050,
        &tone(440.0, 22_050, 0.3, 0.25),
    );
    write_i24(
        &d.0.join("b_int24_96k.WAV"),
        96_000,
        &tone(3000.0, 96_000, 0.3, 0.25),
    );
    std::fs::write(d.0.join("notes.txt"), "not a wav").unwrap();
    let a = read_wav_mono(&d.0.join("a_float_22k.wav"), FS_HZ).unwrap();
    let b = read_wav_mono(&d.0.join("b_int24_96k.WAV"), FS_HZ).unwrap();
    assert!((a.len() as i64 - 13_230).abs() <= 1);
    assert!((b.len() as i64 - 13_230).abs() <= 1);
    assert!((peak_hz(&a, FS_HZ) - 440.0).abs() < 0.5);
    assert!((peak_hz(&b, FS_HZ) - 3000.0).abs() < 0.5);
    let bank = SampleBank::load(&d.0, FS_HZ).unwrap();
    assert_eq!(bank.len(), 2, "the .txt is ignored, the .WAV is not");
}

#[test]
fn style_subfolders_are_used_for_their_style_and_the_top_level_for_the_rest() {
    let d = TempDir::new("styles");
    std::fs::create_dir(d.0.join("sneaky")).unwrap();
    write_i16(
        &d.0.join("sneaky").join("s.wav"),
        44_100,
        1,
        &tone(500.0, 44_100, 0.1, 0.1),
    );
    write_i16(
        &d.0.join("any.wav"),
        44_100,
        1,
        &tone(2000.0, 44_100, 0.2, 0.1),
    );
    let bank = SampleBank::load_with(&d.0, FS_HZ, exact()).unwrap();
    assert_eq!(
        (
            bank.len(),
            bank.style_len(Style::Sneaky),
            bank.style_len(Style::Loud)
        ),
        (2, 1, 0)
    );
    for i in 0..10 {
        assert_eq!(bank.draw(Style::Sneaky, &mut step_rng(1, 0, i)).len(), 4410);
        assert_eq!(bank.draw(Style::Loud, &mut step_rng(1, 0, i)).len(), 8820);
    }
}

#[test]
fn draws_are_reproducible_and_jitter_gain_and_pitch_within_their_ranges() {
    let d = TempDir::new("jitter");
    for (k, f) in [800.0, 1200.0, 1600.0].into_iter().enumerate() {
        write_i16(
            &d.0.join(format!("t{k}.wav")),
            48_000,
            1,
            &tone(f, 48_000, 0.25, 0.5),
        );
    }
    let cfg = BankConfig {
        gain_jitter_db: 3.0,
        pitch_jitter_semitones: 1.0,
        full_scale_pa: 0.2,
    };
    let bank = SampleBank::load_with(&d.0, FS_HZ, cfg).unwrap();
    let plain = SampleBank::load_with(&d.0, FS_HZ, exact()).unwrap();
    let originals: Vec<Vec<f32>> = (0..3)
        .map(|k| read_wav_mono(&d.0.join(format!("t{k}.wav")), FS_HZ).unwrap())
        .collect();
    let source = FootstepSource::Bank(bank.clone());
    let mut lens = Vec::new();
    for i in 0..30 {
        let a = bank.draw(Style::Normal, &mut step_rng(9, 2, i));
        // Same rng state, same bytes: again, through a clone, and through FootstepSource.
        assert_eq!(a, bank.draw(Style::Normal, &mut step_rng(9, 2, i)));
        assert_eq!(
            a,
            source.step(
                Style::Normal,
                Floor::Tile,
                Shoe::Socks,
                &mut step_rng(9, 2, i)
            )
        );
        // Which clip was drawn: the plain bank draws the same index from the same stream.
        let k = originals
            .iter()
            .position(|o| *o == plain.draw(Style::Normal, &mut step_rng(9, 2, i)))
            .unwrap();
        let f0 = [800.0, 1200.0, 1600.0][k];
        let speed = originals[k].len() as f64 / a.len() as f64;
        let f = peak_hz(&a, FS_HZ);
        // Pitch and duration change by the same factor, within ±1 semitone.
        assert!(
            (f / f0 / speed - 1.0).abs() < 0.01,
            "draw {i}: f {f:.1} Hz, speed {speed:.4}"
        );
        assert!((2f64.powf(-1.0 / 12.0) - 0.002..=2f64.powf(1.0 / 12.0) + 0.002).contains(&speed));
        // Gain: 0.2 Pa full scale × 0.5 amplitude, ±3 dB.
        let peak = a[a.len() / 4..3 * a.len() / 4]
            .iter()
            .fold(0f32, |m, v| m.max(v.abs()));
        let g_db = 20.0 * (peak / 0.1).log10();
        assert!(g_db.abs() <= 3.1, "draw {i}: gain {g_db:.2} dB");
        lens.push(a.len());
    }
    lens.sort();
    lens.dedup();
    assert!(lens.len() > 20, "pitch jitter varies the length per draw");
}

fn err_of(r: Result<SampleBank, SoundError>) -> SoundError {
    match r {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

#[test]
fn unreadable_or_empty_folders_are_typed_errors_naming_the_folder() {
    let missing =
        std::env::temp_dir().join(format!("sneak-sound-{}-does-not-exist", std::process::id()));
    let e = err_of(SampleBank::load(&missing, FS_HZ));
    assert!(
        matches!(&e, SoundError::ReadDir { dir, .. } if *dir == missing),
        "{e:?}"
    );
    assert!(e.to_string().contains("does-not-exist"), "{e}");

    let d = TempDir::new("empty");
    std::fs::write(d.0.join("readme.md"), "no samples here").unwrap();
    std::fs::create_dir(d.0.join("loud")).unwrap();
    let e = err_of(SampleBank::load(&d.0, FS_HZ));
    assert!(
        matches!(&e, SoundError::EmptyBank { dir } if *dir == d.0),
        "{e:?}"
    );
    assert!(e.to_string().contains("no .wav files"), "{e}");

    // A file given as the folder.
    let f = d.0.join("readme.md");
    assert!(matches!(
        err_of(SampleBank::load(&f, FS_HZ)),
        SoundError::ReadDir { .. }
    ));
}

#[test]
fn corrupt_stereo_and_empty_wavs_are_typed_errors_naming_the_file() {
    // Corrupt: garbage, and a valid file truncated in its data chunk.
    let d = TempDir::new("corrupt");
    let bad = d.0.join("broken.wav");
    std::fs::write(&bad, b"RIFF\x10\x00\x00\x00WAVEjunkjunkjunk").unwrap();
    let e = err_of(SampleBank::load(&d.0, FS_HZ));
    assert!(
        matches!(&e, SoundError::Wav { path, .. } if *path == bad),
        "{e:?}"
    );
    assert!(e.to_string().contains("broken.wav"), "{e}");

    let d = TempDir::new("truncated");
    let t = d.0.join("cut.wav");
    write_i16(&t, 48_000, 1, &tone(1000.0, 48_000, 0.1, 0.5));
    let bytes = std::fs::read(&t).unwrap();
    std::fs::write(&t, &bytes[..30]).unwrap();
    let e = err_of(SampleBank::load(&d.0, FS_HZ));
    assert!(
        matches!(&e, SoundError::Wav { path, .. } if *path == t),
        "{e:?}"
    );

    // Stereo where mono is expected, in a style subfolder.
    let d = TempDir::new("stereo");
    std::fs::create_dir(d.0.join("normal")).unwrap();
    let st = d.0.join("normal").join("both_feet.wav");
    write_i16(&st, 44_100, 2, &tone(1000.0, 44_100, 0.1, 0.5));
    let e = err_of(SampleBank::load(&d.0, FS_HZ));
    assert!(
        matches!(&e, SoundError::NotMono { path, channels: 2 } if *path == st),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("both_feet.wav") && e.to_string().contains("2 channels"),
        "{e}"
    );

    // A header with no samples.
    let d = TempDir::new("nosamples");
    let z = d.0.join("zero.wav");
    write_i16(&z, 44_100, 1, &[]);
    let e = err_of(SampleBank::load(&d.0, FS_HZ));
    assert!(
        matches!(&e, SoundError::EmptyWav { path } if *path == z),
        "{e:?}"
    );
}

#[test]
fn bad_rates_and_configs_are_rejected_before_reading() {
    let d = TempDir::new("badcfg");
    write_i16(
        &d.0.join("x.wav"),
        44_100,
        1,
        &tone(1000.0, 44_100, 0.1, 0.5),
    );
    assert!(matches!(
        err_of(SampleBank::load(&d.0, 44_100.5)),
        SoundError::InvalidSampleRate { .. }
    ));
    let cfg = BankConfig {
        pitch_jitter_semitones: -1.0,
        ..BankConfig::default()
    };
    let e = err_of(SampleBank::load_with(&d.0, FS_HZ, cfg));
    assert!(e.to_string().contains("pitch_jitter_semitones"), "{e}");
}

/// Found by sneak-fuzz (wav target): a float WAV holding NaN/inf loaded into the bank and
/// every draw from it was non-finite; a 16 KB file at 1 Hz took 20 s and 1.4 GB to resample.
#[test]
fn non_finite_or_huge_samples_and_absurd_rates_are_typed_errors_naming_the_file() {
    let dir = TempDir::new("nonfinite");
    let p = dir.0.join("nan.wav");
    write_f32(&p, 44_100, &[0.1, f64::NAN, 0.2]);
    let e = read_wav_mono(&p, FS_HZ).unwrap_err();
    assert!(
        matches!(e, SoundError::NonFiniteWav { index: 1, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("nan.wav"), "{e}");
    let p = dir.0.join("inf.wav");
    write_f32(&p, 48_000, &[f64::INFINITY; 8]);
    assert!(matches!(
        read_wav_mono(&p, FS_HZ),
        Err(SoundError::NonFiniteWav { index: 0, .. })
    ));
    // Found by sneak-fuzz (wav, seed 7, input 343): a finite 3.4e38 overflowed rubato's FFT
    // to NaN and rubato panicked.
    let p = dir.0.join("huge.wav");
    write_f32(&p, 22_050, &[0.1, f64::from(f32::MAX), 0.2]);
    let e = read_wav_mono(&p, FS_HZ).unwrap_err();
    assert!(
        matches!(e, SoundError::SampleOutOfRange { index: 1, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("huge.wav"), "{e}");
    let p = dir.0.join("slow.wav");
    write_i16(&p, 1, 1, &[0.1; 8000]);
    let e = read_wav_mono(&p, FS_HZ).unwrap_err();
    assert!(matches!(e, SoundError::WavRate { rate_hz: 1, .. }), "{e:?}");
    assert!(e.to_string().contains("slow.wav"), "{e}");
}
