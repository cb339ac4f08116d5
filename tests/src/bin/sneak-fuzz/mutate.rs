//! The random helpers and the generic mutations: numbers, text lines and values, bytes.

use crate::tokens::{FLOAT_TOKENS, INT_TOKENS, STR_TOKENS};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// The campaign's rng (one per input, see `campaign::input_rng`).
pub(crate) type Rng = ChaCha8Rng;

pub(crate) fn pick<'a, T>(rng: &mut Rng, xs: &'a [T]) -> &'a T {
    &xs[rng.random_range(0..xs.len())]
}

pub(crate) fn chance(rng: &mut Rng, p: f64) -> bool {
    rng.random_bool(p)
}

/// Floats that break things.
const WILD_F64: &[f64] = &[
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1.0,
    f64::MIN_POSITIVE,
    5e-324,
    1.3e-309,
    1e-300,
    1e-12,
    1e-6,
    0.5,
    2.0,
    1e6,
    1e12,
    1e30,
    1e39,
    1e300,
    f64::MAX,
    f64::MIN,
];

pub(crate) fn wild(rng: &mut Rng) -> f64 {
    *pick(rng, WILD_F64)
}

/// Log-uniform in [lo, hi].
pub(crate) fn log_uniform(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random::<f64>() * (hi.ln() - lo.ln())).exp()
}

/// Replaces the number at a random place in `s` with a perturbed one.
fn mutate_number(rng: &mut Rng, s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() {
            let start = if i > 0 && bytes[i - 1] == b'-' {
                i - 1
            } else {
                i
            };
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_ascii_digit()
                    || bytes[j] == b'.'
                    || bytes[j] == b'e'
                    || bytes[j] == b'E'
                    || ((bytes[j] == b'-' || bytes[j] == b'+')
                        && j > 0
                        && (bytes[j - 1] == b'e' || bytes[j - 1] == b'E')))
            {
                j += 1;
            }
            spans.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    if spans.is_empty() {
        return None;
    }
    let (a, b) = *pick(rng, &spans);
    let old: f64 = s[a..b].parse().unwrap_or(1.0);
    let is_int = !s[a..b].contains(['.', 'e', 'E']);
    let new = match rng.random_range(0..8) {
        0 => -old,
        1 => old * 10f64.powi(rng.random_range(1..12)),
        2 => old / 10f64.powi(rng.random_range(1..12)),
        3 => 0.0,
        4 => old + 1.0,
        5 => old - 1.0,
        6 => old * 10f64.powi(rng.random_range(100..308)),
        _ => old * (0.5 + rng.random::<f64>()),
    };
    let text = if is_int && new.abs() < 1e19 && chance(rng, 0.7) {
        format!("{}", new.round() as i128)
    } else {
        format!("{new:?}")
    };
    Some(format!("{}{}{}", &s[..a], text, &s[b..]))
}

/// Line-, value- and byte-level mutations of a text file. `sep` separates key and value
/// (`=` for TOML, `:` for JSON, `,` splits CSV fields).
pub(crate) fn mutate_text(rng: &mut Rng, base: &str, sep: char, tokens: &[&str]) -> Vec<u8> {
    let mut lines: Vec<String> = base.lines().map(str::to_string).collect();
    let n_mut = if chance(rng, 0.5) {
        1
    } else {
        2 + (0..6).take_while(|_| chance(rng, 0.5)).count()
    };
    let mut bytes_stage = false;
    let mut bytes: Vec<u8> = Vec::new();
    for _ in 0..n_mut {
        if lines.is_empty() {
            lines.push(String::new());
        }
        // Half the single-mutation inputs change one value and keep the file parseable,
        // so that most of them reach validation.
        let op = if n_mut == 1 && chance(rng, 0.5) {
            *pick(rng, &[30, 55])
        } else {
            rng.random_range(0..100)
        };
        let li = rng.random_range(0..lines.len());
        match op {
            0..=7 => {
                lines.remove(li);
            }
            8..=9 if sep != ',' => {
                // A value of the same kind (number, string, array, bool), so that the
                // file still parses and the value reaches validation.
                typed_replace(rng, &mut lines, sep);
            }
            10..=16 => {
                let l = lines[li].clone();
                let at = rng.random_range(0..=lines.len());
                lines.insert(at, l);
            }
            17..=21 => {
                let lj = rng.random_range(0..lines.len());
                lines.swap(li, lj);
            }
            22..=42 if sep != ',' => typed_replace(rng, &mut lines, sep),
            22..=49 => {
                // Replace a value (or, for CSV, one field) with a token.
                let candidates: Vec<usize> = (0..lines.len())
                    .filter(|&k| lines[k].contains(sep) && !lines[k].trim_start().starts_with('#'))
                    .collect();
                if let Some(&k) = candidates.get(rng.random_range(0..candidates.len().max(1))) {
                    let tok = *pick(rng, tokens);
                    if sep == ',' {
                        let mut f: Vec<String> = lines[k].split(',').map(str::to_string).collect();
                        let fi = rng.random_range(0..f.len());
                        f[fi] = tok.to_string();
                        lines[k] = f.join(",");
                    } else if let Some(p) = lines[k].find(sep) {
                        let comma = if lines[k].trim_end().ends_with(',') {
                            ","
                        } else {
                            ""
                        };
                        lines[k] = format!("{}{} {}{}", &lines[k][..p], sep, tok, comma);
                    }
                }
            }
            50..=71 => {
                let candidates: Vec<usize> = (0..lines.len())
                    .filter(|&k| lines[k].bytes().any(|b| b.is_ascii_digit()))
                    .collect();
                if !candidates.is_empty() {
                    let k = *pick(rng, &candidates);
                    if let Some(m) = mutate_number(rng, &lines[k]) {
                        lines[k] = m;
                    }
                }
            }
            72..=75 => {
                // A line from elsewhere in the file, with its value replaced.
                let l = lines[rng.random_range(0..lines.len())].clone();
                let tok = *pick(rng, tokens);
                let new = match l.find(sep) {
                    Some(p) if sep != ',' => format!("{}{} {}", &l[..p], sep, tok),
                    _ => l,
                };
                lines.insert(li, new);
            }
            76..=79 => {
                let extra = *pick(
                    rng,
                    &[
                        "[unknown]",
                        "unknown_key = 1",
                        "[[mics]]",
                        "[scene]",
                        "[rir]",
                        "}",
                        "{",
                        "]",
                        "[",
                        "\"",
                        "\t",
                        "\u{feff}",
                        "\0",
                        "# comment",
                        "a,b,c,d,e,f,g,h",
                        ",,,,,",
                        "\"unterminated",
                        "k = 'single'",
                        "k = \"\"\"multi",
                    ],
                );
                lines.insert(li, extra.to_string());
            }
            _ => {
                if !bytes_stage {
                    bytes = lines.join("\n").into_bytes();
                    bytes.push(b'\n');
                    bytes_stage = true;
                }
                let len = bytes.len();
                mutate_bytes(rng, &mut bytes, 0..len);
            }
        }
    }
    if !bytes_stage {
        let nl = if chance(rng, 0.05) { "\r\n" } else { "\n" };
        bytes = lines.join(nl).into_bytes();
        if chance(rng, 0.9) {
            bytes.extend_from_slice(nl.as_bytes());
        }
    }
    bytes
}

/// Replaces one value (or one element of an array value) by a token of the same kind.
fn typed_replace(rng: &mut Rng, lines: &mut [String], sep: char) {
    let candidates: Vec<usize> = (0..lines.len())
        .filter(|&k| lines[k].contains(sep) && !lines[k].trim_start().starts_with('#'))
        .collect();
    if candidates.is_empty() {
        return;
    }
    let k = *pick(rng, &candidates);
    let Some(p) = lines[k].find(sep) else { return };
    let (key, rest) = lines[k].split_at(p + 1);
    let val = rest.trim();
    let (val, comma) = match val.strip_suffix(',') {
        Some(v) => (v.trim(), ","),
        None => (val, ""),
    };
    let number = |rng: &mut Rng, v: &str| -> String {
        if v.contains(['.', 'e', 'E']) || v.contains("nan") || v.contains("inf") {
            pick(rng, FLOAT_TOKENS).to_string()
        } else if sep == ':' || chance(rng, 0.8) {
            pick(rng, INT_TOKENS).to_string()
        } else {
            pick(rng, FLOAT_TOKENS).to_string()
        }
    };
    let new = if val.starts_with('[') && val.ends_with(']') {
        let inner = &val[1..val.len() - 1];
        let mut items: Vec<String> = inner
            .split(',')
            .map(|x| x.trim().to_string())
            .filter(|x| !x.is_empty())
            .collect();
        if items.is_empty() || chance(rng, 0.15) {
            match rng.random_range(0..3) {
                0 => items.clear(),
                1 => items.push(items.first().cloned().unwrap_or_else(|| "1".into())),
                _ => {
                    items.pop();
                }
            }
        } else {
            let i = rng.random_range(0..items.len());
            items[i] = if items[i].starts_with('"') {
                pick(rng, STR_TOKENS).to_string()
            } else {
                number(rng, &items[i])
            };
        }
        format!("[{}]", items.join(", "))
    } else if val.starts_with('"') {
        pick(rng, STR_TOKENS).to_string()
    } else if val == "true" || val == "false" {
        if val == "true" {
            "false".into()
        } else {
            "true".into()
        }
    } else if val.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+')
        || val.contains("nan")
        || val.contains("inf")
    {
        number(rng, val)
    } else {
        pick(rng, FLOAT_TOKENS).to_string()
    };
    lines[k] = format!("{key} {new}{comma}");
}

/// One byte-level mutation inside `range` (a flip, a set byte, truncation, a deletion, an
/// insertion, a zeroed run, junk appended).
pub(crate) fn mutate_bytes(rng: &mut Rng, b: &mut Vec<u8>, range: std::ops::Range<usize>) {
    let hi = range.end.min(b.len());
    let lo = range.start.min(hi);
    if hi == lo {
        b.push(rng.random());
        return;
    }
    let at = rng.random_range(lo..hi);
    match rng.random_range(0..8) {
        0 | 1 => b[at] ^= 1 << rng.random_range(0..8),
        2 => b[at] = rng.random(),
        3 => b.truncate(at),
        4 => {
            let end = (at + rng.random_range(1..16)).min(b.len());
            b.drain(at..end);
        }
        5 => {
            let n = rng.random_range(1..8);
            for _ in 0..n {
                b.insert(at, rng.random());
            }
        }
        6 => {
            let end = (at + rng.random_range(1..64)).min(b.len());
            b[at..end].fill(*pick(rng, &[0u8, 0xff]));
        }
        _ => {
            let n = rng.random_range(1..64);
            b.extend((0..n).map(|_| rng.random::<u8>()));
        }
    }
}
