//! Fuzzes the WAV readers of footsteps, gen and train with hand-written, mutated WAV files.

use crate::mutate::{Rng, chance, mutate_bytes, pick};
use crate::report::{Calls, Res, err};
use rand::{RngExt, SeedableRng};
use std::path::Path;

/// A WAV file's bytes, written by hand so that every header field can be anything.
#[allow(clippy::too_many_arguments)]
fn wav_bytes(
    tag: u16,
    channels: u16,
    rate: u32,
    bits: u16,
    data: &[u8],
    extensible: bool,
    list_chunk: bool,
) -> Vec<u8> {
    let block_align = (channels as u32 * bits as u32).div_ceil(8) as u16;
    let byte_rate = rate.wrapping_mul(block_align as u32);
    let mut fmt = Vec::new();
    let tag_field = if extensible { 0xFFFE } else { tag };
    fmt.extend_from_slice(&tag_field.to_le_bytes());
    fmt.extend_from_slice(&channels.to_le_bytes());
    fmt.extend_from_slice(&rate.to_le_bytes());
    fmt.extend_from_slice(&byte_rate.to_le_bytes());
    fmt.extend_from_slice(&block_align.to_le_bytes());
    fmt.extend_from_slice(&bits.to_le_bytes());
    if extensible {
        fmt.extend_from_slice(&22u16.to_le_bytes());
        fmt.extend_from_slice(&bits.to_le_bytes()); // valid bits
        let mask: u32 = if channels >= 32 {
            u32::MAX
        } else {
            (1u32 << channels) - 1
        };
        fmt.extend_from_slice(&mask.to_le_bytes());
        // KSDATAFORMAT_SUBTYPE_PCM / _IEEE_FLOAT: {0000000X-0000-0010-8000-00aa00389b71}
        fmt.extend_from_slice(&(tag as u32).to_le_bytes());
        fmt.extend_from_slice(&[
            0x00, 0x00, 0x10, 0x00, 0x80, 0x00, 0x00, 0xaa, 0x00, 0x38, 0x9b, 0x71,
        ]);
    }
    let mut body = Vec::new();
    body.extend_from_slice(b"WAVE");
    body.extend_from_slice(b"fmt ");
    body.extend_from_slice(&(fmt.len() as u32).to_le_bytes());
    body.extend_from_slice(&fmt);
    if list_chunk {
        body.extend_from_slice(b"LIST");
        body.extend_from_slice(&10u32.to_le_bytes());
        body.extend_from_slice(b"INFOISFT\0\0");
    }
    body.extend_from_slice(b"data");
    body.extend_from_slice(&(data.len() as u32).to_le_bytes());
    body.extend_from_slice(data);
    if data.len() % 2 == 1 {
        body.push(0);
    }
    let mut out = Vec::with_capacity(body.len() + 8);
    out.extend_from_slice(b"RIFF");
    out.extend_from_slice(&(body.len() as u32).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

/// What a generated WAV was meant to be, before mutation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WavSpec {
    pub(crate) channels: u16,
    pub(crate) rate: u32,
    pub(crate) bits: u16,
    pub(crate) float: bool,
    pub(crate) frames: usize,
    pub(crate) extensible: bool,
}

/// A valid WAV of the given spec with random content (float files sometimes hold NaN/inf).
pub(crate) fn gen_valid_wav(rng: &mut Rng, spec: WavSpec, special: bool) -> Vec<u8> {
    let n = spec.frames * spec.channels as usize;
    let bps = (spec.bits as usize).div_ceil(8);
    let mut data = Vec::with_capacity(n * bps);
    for k in 0..n {
        let x = (rng.random::<f64>() * 2.0 - 1.0) * 0.5 * (1.0 + (k as f64 * 0.01).sin());
        if spec.float {
            let v = if special && chance(rng, 0.02) {
                *pick(
                    rng,
                    &[
                        f32::NAN,
                        f32::INFINITY,
                        f32::NEG_INFINITY,
                        f32::MAX,
                        f32::MIN_POSITIVE,
                        1e-45,
                        -0.0,
                        1e30,
                    ],
                )
            } else {
                x as f32
            };
            data.extend_from_slice(&v.to_le_bytes());
        } else {
            let full = (1i64 << (spec.bits - 1)) as f64;
            let v = (x * full).clamp(-full, full - 1.0) as i64;
            let v = if spec.bits == 8 {
                (v + 128) as u64
            } else {
                v as u64
            };
            data.extend_from_slice(&v.to_le_bytes()[..bps]);
        }
    }
    let tag = if spec.float { 3 } else { 1 };
    wav_bytes(
        tag,
        spec.channels,
        spec.rate,
        spec.bits,
        &data,
        spec.extensible,
        chance(rng, 0.1),
    )
}

fn gen_wav_spec(rng: &mut Rng) -> WavSpec {
    let (bits, float) = *pick(
        rng,
        &[
            (32, true),
            (32, true),
            (16, false),
            (24, false),
            (32, false),
            (8, false),
        ],
    );
    let channels = match rng.random_range(0..20) {
        0..=6 => 1,
        7..=13 => 4,
        14..=17 => rng.random_range(1..=8),
        _ => *pick(rng, &[2, 3, 16, 64]),
    };
    let rate = match rng.random_range(0..20) {
        0..=9 => 44100,
        10..=16 => *pick(rng, &[8000, 16000, 22050, 32000, 48000, 96000]),
        _ => *pick(rng, &[1, 7, 100, 1000, 11025, 44101, 192000, 384000]),
    };
    let frames = match rng.random_range(0..10) {
        0 => *pick(rng, &[0, 1, 2, 3]),
        1..=6 => rng.random_range(4..2000),
        _ => rng.random_range(2000..20000),
    };
    WavSpec {
        channels,
        rate,
        bits,
        float,
        frames,
        extensible: chance(rng, 0.1),
    }
}

/// Header and data mutations of a WAV file.
fn mutate_wav(rng: &mut Rng, b: &mut Vec<u8>, spec: WavSpec) {
    let n_mut = 1 + (0..4).take_while(|_| chance(rng, 0.4)).count();
    let fmt_at = 20usize; // offset of the format tag in a canonical header
    for _ in 0..n_mut {
        let set = |b: &mut Vec<u8>, at: usize, v: &[u8]| {
            if b.len() >= at + v.len() {
                b[at..at + v.len()].copy_from_slice(v);
            }
        };
        match rng.random_range(0..13) {
            0 => {
                let at = rng.random_range(0..=b.len());
                b.truncate(at);
            }
            1 => {
                let hdr = 44.min(b.len());
                mutate_bytes(rng, b, 0..hdr);
            }
            2 => {
                let len = b.len();
                mutate_bytes(rng, b, 0..len);
            }
            3 => set(
                b,
                fmt_at + 2,
                &pick(rng, &[0u16, 1, 2, 9, 255, 256, 65535]).to_le_bytes(),
            ),
            4 => set(
                b,
                fmt_at + 4,
                &pick(rng, &[0u32, 1, 7, 44100, 48000, 65536, 1 << 31, u32::MAX]).to_le_bytes(),
            ),
            5 => set(
                b,
                fmt_at + 14,
                &pick(
                    rng,
                    &[0u16, 1, 4, 7, 8, 12, 16, 20, 24, 31, 32, 33, 48, 64, 65535],
                )
                .to_le_bytes(),
            ),
            6 => set(
                b,
                fmt_at + 12,
                &pick(rng, &[0u16, 1, 3, 5, 65535]).to_le_bytes(),
            ),
            7 => set(
                b,
                fmt_at,
                &pick(rng, &[0u16, 1, 2, 3, 6, 7, 0xFFFE, 0xFFFF]).to_le_bytes(),
            ),
            8 => {
                // The data chunk's size: zero, odd, too large, huge.
                if let Some(p) = find(b, b"data") {
                    let real = (b.len() - p - 8) as u32;
                    let v = *pick(
                        rng,
                        &[
                            0,
                            1,
                            real.wrapping_add(1),
                            real.wrapping_sub(1),
                            real.wrapping_mul(2),
                            u32::MAX,
                            u32::MAX - 3,
                            1 << 30,
                        ],
                    );
                    set(b, p + 4, &v.to_le_bytes());
                }
            }
            9 => set(b, 4, &pick(rng, &[0u32, 4, 36, u32::MAX]).to_le_bytes()),
            10 => {
                // NaN/inf patterns over a few samples.
                if let Some(p) = find(b, b"data") {
                    let start = p + 8;
                    if b.len() >= start + 4 {
                        for _ in 0..rng.random_range(1..4) {
                            let at = start + 4 * rng.random_range(0..(b.len() - start) / 4);
                            let pat: u32 = *pick(
                                rng,
                                &[
                                    0x7FC0_0000,
                                    0x7F80_0000,
                                    0xFF80_0000,
                                    0x7FFF_FFFF,
                                    0xFFFF_FFFF,
                                    0x7F7F_FFFF,
                                ],
                            );
                            if at + 4 <= b.len() {
                                b[at..at + 4].copy_from_slice(&pat.to_le_bytes());
                            }
                        }
                    }
                }
            }
            11 => {
                // Wrong rate and channel count together, sizes consistent.
                let ch: u16 = *pick(rng, &[1, 2, 3, 4, 5, 8]);
                let rate: u32 = *pick(rng, &[8000, 22050, 44100, 48000, 1]);
                let bits = spec.bits;
                set(b, fmt_at + 2, &ch.to_le_bytes());
                set(b, fmt_at + 4, &rate.to_le_bytes());
                let ba = (ch as u32 * bits as u32).div_ceil(8);
                set(b, fmt_at + 8, &(rate * ba).to_le_bytes());
                set(b, fmt_at + 12, &(ba as u16).to_le_bytes());
            }
            _ => {
                let n = rng.random_range(1..100);
                b.extend((0..n).map(|_| rng.random::<u8>()));
            }
        }
    }
}

pub(crate) fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

pub(crate) fn check_channels(chans: &[Vec<f32>]) -> Res {
    if let Some(l) = chans.first().map(Vec::len)
        && chans.iter().any(|c| c.len() != l)
    {
        return Res::Bad("channels of different lengths".into());
    }
    for (c, ch) in chans.iter().enumerate() {
        if let Some(k) = ch.iter().position(|v| !v.is_finite()) {
            return Res::NonFinite(format!("accepted audio: channel {c} frame {k} = {}", ch[k]));
        }
    }
    Res::Ok
}

/// The WAV of one wav input (also used for dataset clips).
pub(crate) fn gen_wav(rng: &mut Rng) -> (Vec<u8>, WavSpec, bool) {
    let spec = gen_wav_spec(rng);
    let mut b = {
        let special = chance(rng, 0.3);
        gen_valid_wav(rng, spec, special)
    };
    let mutated = chance(rng, 0.75);
    if mutated {
        mutate_wav(rng, &mut b, spec);
    }
    (b, spec, mutated)
}

pub(crate) fn run_wav(rng: &mut Rng, calls: &mut Calls, dir: &Path) {
    let (bytes, spec, mutated) = gen_wav(rng);
    if calls.verbose {
        calls.desc = format!(
            "{spec:?} mutated={mutated} {} bytes: header {:02x?}",
            bytes.len(),
            &bytes[..bytes.len().min(80)]
        );
        println!("{}", calls.desc);
    }
    let name = *pick(rng, &["noise.wav", "step.WAV", "a.wav"]);
    let path = dir.join(name);
    if std::fs::write(&path, &bytes).is_err() {
        return;
    }
    // The one WAV reader (sneak-format): sneak-gen, sneak-train and the sample bank read through it.
    calls.probe("sneak_format::read_wav", || {
        match sneak_format::read_wav(&path) {
            Ok(a) => check_channels(&a.channels),
            Err(e) => err(&e),
        }
    });
    calls.probe("sneak_format::wav_info", || {
        match sneak_format::wav_info(&path) {
            Ok(_) => Res::Ok,
            Err(e) => err(&e),
        }
    });
    let fs = *pick(rng, &[44100.0, 44100.0, 48000.0, 16000.0]);
    calls.probe("sneak_footsteps::sound::read_wav_mono", || {
        match sneak_footsteps::sound::read_wav_mono(&path, fs) {
            Ok(s) => check_channels(&[s]),
            Err(e) => err(&e),
        }
    });
    if chance(rng, 0.25) {
        let seed: u64 = rng.random();
        calls.probe("sneak_footsteps::sound::SampleBank::load + draw", || {
            match sneak_footsteps::sound::SampleBank::load(dir, fs) {
                Ok(bank) => {
                    let mut r = Rng::seed_from_u64(seed);
                    for style in sneak_footsteps::Style::ALL {
                        let s = bank.draw(style, &mut r);
                        let c = check_channels(&[s]);
                        if !matches!(c, Res::Ok) {
                            return c;
                        }
                    }
                    Res::Ok
                }
                Err(e) => err(&e),
            }
        });
    }
    if chance(rng, 0.25) {
        let mics = if chance(rng, 0.8) {
            spec.channels as usize
        } else {
            rng.random_range(1..5)
        };
        calls.probe(
            "sneak_gen::noise::NoiseBank::load",
            || match sneak_gen::noise::NoiseBank::load(dir, mics, 44_100) {
                Ok(bank) => {
                    for r in &bank.recordings {
                        let c = check_channels(r);
                        if !matches!(c, Res::Ok) {
                            return c;
                        }
                    }
                    Res::Ok
                }
                Err(e) => err(&e),
            },
        );
    }
}
