//! Round trips and refusals of the one WAV reader and writer.

use super::*;
use crate::atomic::partial_name;

fn audio(channels: Vec<Vec<f32>>, sample_rate: u32) -> Audio {
    Audio {
        channels,
        sample_rate,
    }
}

#[test]
fn wav_round_trip_is_exact_ranges_cut_and_the_write_leaves_no_partial() {
    let dir = tempfile::tempdir().unwrap();
    let a = audio(
        vec![(0..50).map(|i| i as f32 * 0.01).collect(), vec![-1.0; 50]],
        44_100,
    );
    let p = dir.path().join("a").join("audio.wav");
    write_wav(&p, &a).unwrap();
    assert!(!partial_name(&p).exists());
    assert_eq!(read_wav(&p).unwrap(), a);
    let r = read_wav_range(&p, 10, Some(5)).unwrap();
    assert_eq!(r.channels[0], a.channels[0][10..15]);
    assert_eq!(read_wav_range(&p, 60, Some(5)).unwrap().len(), 0);
    assert_eq!(r.window(3, 4).channels[1], vec![-1.0, -1.0, 0.0, 0.0]);
    let info = wav_info(&p).unwrap();
    assert_eq!(
        (info.channels, info.sample_rate, info.frames),
        (2, 44_100, 50)
    );
}

#[test]
fn bulk_encoding_equals_hounds_sample_writer_byte_for_byte() {
    let chans: Vec<Vec<f32>> = (0..4)
        .map(|c| (0..1001).map(|i| (i * 7 + c) as f32 * 1e-3 - 0.5).collect())
        .collect();
    let spec = hound::WavSpec {
        channels: 4,
        sample_rate: 44_100,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let mut cursor = std::io::Cursor::new(Vec::new());
    let mut w = hound::WavWriter::new(&mut cursor, spec).unwrap();
    for i in 0..1001 {
        for ch in &chans {
            w.write_sample(ch[i]).unwrap();
        }
    }
    w.finalize().unwrap();
    assert!(cursor.into_inner() == wav_bytes_f32(&chans, 44_100).unwrap());
    assert!(wav_bytes_f32(&[vec![0.0; 3], vec![0.0; 2]], 44_100).is_err());
    assert!(wav_bytes_f32(&[], 44_100).is_err());
}

#[test]
fn pcm_is_scaled_to_full_scale() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pcm.wav");
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: 16_000,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let mut w = hound::WavWriter::create(&p, spec).unwrap();
    for v in [i16::MIN, 0, 16_384] {
        w.write_sample(v).unwrap();
    }
    w.finalize().unwrap();
    assert_eq!(read_wav(&p).unwrap().channels[0], vec![-1.0, 0.0, 0.5]);
}

#[test]
fn a_non_finite_sample_names_the_file_frame_and_channel() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nan.wav");
    let mut a = audio(vec![vec![0.1; 40], vec![0.2; 40]], 44_100);
    a.channels[1][17] = f32::NAN;
    std::fs::write(&p, wav_bytes_f32(&a.channels, 44_100).unwrap()).unwrap();
    let e = read_wav(&p).unwrap_err();
    assert!(
        matches!(
            e,
            FormatError::NonFinite {
                frame: 17,
                channel: 1,
                ..
            }
        ),
        "{e}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("nan.wav") && msg.contains("frame 17, channel 1") && msg.contains("finite"),
        "{msg}"
    );
    // A range that starts past the bad sample reads fine; one that covers it does not.
    assert!(read_wav_range(&p, 18, None).is_ok());
    assert!(matches!(
        read_wav_range(&p, 10, Some(10)),
        Err(FormatError::NonFinite { frame: 17, .. })
    ));
    a.channels[0][7] = f32::NEG_INFINITY;
    std::fs::write(&p, wav_bytes_f32(&a.channels, 44_100).unwrap()).unwrap();
    let e = read_wav(&p).unwrap_err().to_string();
    assert!(e.contains("frame 7, channel 0") && e.contains("inf"), "{e}");
}

/// Found by sneak-fuzz (wav target, seed 7, input 343): a float WAV holding 3.4e38
/// (finite) reached rubato, whose FFT overflowed to NaN and panicked.
#[test]
fn a_sample_far_beyond_full_scale_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("loud.wav");
    for v in [f32::MAX, -1e30, 1.0001e4] {
        write_wav(&path, &audio(vec![vec![0.1, v, 0.2]], 22_050)).unwrap();
        let err = read_wav(&path).unwrap_err().to_string();
        assert!(
            err.contains("loud.wav") && err.contains("sample 1 of channel 0"),
            "{err}"
        );
    }
    write_wav(&path, &audio(vec![vec![0.1, 1e4, -2.0]], 22_050)).unwrap();
    assert!(read_wav(&path).is_ok());
}

#[test]
fn corrupt_or_empty_wavs_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("noise.wav");
    std::fs::write(&path, b"RIFF nonsense").unwrap();
    let err = read_wav(&path).unwrap_err().to_string();
    assert!(err.contains("noise.wav"), "{err}");
    let err = wav_info(&dir.path().join("gone.wav"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("gone.wav"), "{err}");
    std::fs::write(&path, wav_header_f32(2, 0, 44_100).unwrap()).unwrap();
    let e = read_wav(&path).unwrap_err();
    assert!(matches!(e, FormatError::EmptyWav { .. }), "{e}");
    assert!(e.to_string().contains("noise.wav"), "{e}");
    assert!(read_wav_range(&path, 0, None).unwrap().is_empty());
}

/// The bulk read of float32 and 16-bit files gives what hound's sample reader gives, for any
/// range; a data chunk cut short fails naming the file, as hound's reader does.
#[test]
fn bulk_reads_equal_hounds_sample_reader_and_a_short_file_fails() {
    let dir = tempfile::tempdir().unwrap();
    for (bits, format) in [
        (32, hound::SampleFormat::Float),
        (16, hound::SampleFormat::Int),
    ] {
        let p = dir.path().join(format!("x{bits}.wav"));
        let spec = hound::WavSpec {
            channels: 3,
            sample_rate: 44_100,
            bits_per_sample: bits,
            sample_format: format,
        };
        let mut w = hound::WavWriter::create(&p, spec).unwrap();
        for i in 0..3 * 500i32 {
            let v = ((i * 7919) % 20_011 - 10_005) as f32 / 10_006.0;
            match format {
                hound::SampleFormat::Float => w.write_sample(v).unwrap(),
                hound::SampleFormat::Int => w.write_sample((v * 32_767.0) as i16).unwrap(),
            }
        }
        w.finalize().unwrap();
        let all: Vec<f32> = match format {
            hound::SampleFormat::Float => hound::WavReader::open(&p)
                .unwrap()
                .samples::<f32>()
                .map(|s| s.unwrap())
                .collect(),
            hound::SampleFormat::Int => hound::WavReader::open(&p)
                .unwrap()
                .samples::<i32>()
                .map(|s| s.unwrap() as f32 / 32_768.0)
                .collect(),
        };
        for (start, frames) in [(0, None), (17, Some(101)), (450, Some(100))] {
            let got = read_wav_range(&p, start, frames).unwrap();
            let n = frames.unwrap_or(500).min(500 - start);
            for (c, ch) in got.channels.iter().enumerate() {
                let want: Vec<f32> = (start..start + n).map(|f| all[3 * f + c]).collect();
                assert_eq!(ch.len(), n, "{bits} bits, start {start}");
                assert!(
                    ch.iter()
                        .zip(&want)
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{bits} bits, start {start}, channel {c}"
                );
            }
        }
        // The header still claims 500 frames; the data ends 10 bytes early.
        let bytes = std::fs::read(&p).unwrap();
        let short = dir.path().join(format!("short{bits}.wav"));
        std::fs::write(&short, &bytes[..bytes.len() - 10]).unwrap();
        let e = read_wav(&short).unwrap_err();
        assert!(matches!(e, FormatError::Wav { .. }), "{e}");
        assert!(e.to_string().contains(&format!("short{bits}.wav")), "{e}");
        assert!(read_wav_range(&short, 0, Some(400)).is_ok());
    }
}
