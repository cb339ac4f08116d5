//! Room events that are not footsteps: the hard negatives of presence.
//!
//! A recorded "empty" room is rarely silent between its steady noises: a door latches, a chair
//! scrapes, someone types next door, something knocks. A presence head trained only on steady
//! empty rooms learns "any transient = a person"; these events, drawn in empty *and* person
//! recordings alike, make it learn what footsteps are instead. Each event is a dry mono signal
//! ([`RoomEvent::signal`]) at a point of the room, heard through an RIR set computed for the
//! robot's pose at its onset, exactly as a footstep is.
//!
//! Events arrive as a Poisson process of `rate_per_min` (drawn per recording); each one's level
//! is its power at the mics over its own duration, averaged over mics, re the room noise (dB),
//! so `level_db = 0` is an event as loud as the background while it lasts.
//!
//! | kind | where | dry sound [est] |
//! |---|---|---|
//! | `door` | a wall, 1 m up (the handle) | latch click (2 ms decay above ~1 kHz), then a thud 40–150 ms later (30–60 ms decay below ~300 Hz) |
//! | `chair` | a free floor point, 5 cm up | 0.2–0.8 s scrape: band-limited noise with 15–60 Hz stick-slip modulation |
//! | `keyboard` | 0.75 m above a free floor point (a desk) | 4–20 key clicks 60–200 ms apart, each with a softer release click |
//! | `knock` | a wall or a cupboard, 0.5–1.5 m up | 2–4 knocks 120–250 ms apart: a 150–600 Hz damped resonance and a click |

use crate::noise::sources::{against_wall, uniform};
use crate::range::Span;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};

/// What made the sound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// A door's latch and thud.
    Door,
    /// A chair scraped over the floor.
    Chair,
    /// Typing on a keyboard.
    Keyboard,
    /// Knocks on a wall or a cupboard.
    Knock,
}

impl EventKind {
    /// Every kind, in declaration order.
    pub const ALL: [EventKind; 4] = [
        EventKind::Door,
        EventKind::Chair,
        EventKind::Keyboard,
        EventKind::Knock,
    ];
}

/// Ranges of the room events, drawn per recording.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RoomEventsConfig {
    /// Mean events per minute of recording, drawn per recording (`[0, 0]` = none).
    pub rate_per_min: Span,
    /// Each event's power at the mics over its duration re the room noise (dB).
    pub level_db: Span,
    /// Kinds to draw from (uniformly).
    pub kinds: Vec<EventKind>,
}

impl Default for RoomEventsConfig {
    fn default() -> Self {
        RoomEventsConfig {
            rate_per_min: Span::new(0.0, 0.0),
            level_db: Span::new(-5.0, 15.0),
            kinds: EventKind::ALL.to_vec(),
        }
    }
}

impl RoomEventsConfig {
    /// Checks the values; errors name the field under `prefix`.
    pub fn validate(&self, prefix: &str) -> crate::Result<()> {
        self.rate_per_min
            .validate_within(&format!("{prefix}.rate_per_min"), 0.0, 600.0)?;
        if self.rate_per_min.hi() > 0.0 && self.kinds.is_empty() {
            return Err(crate::GenError::field(
                format!("{prefix}.kinds"),
                "[]",
                "must list at least one of door, chair, keyboard, knock when rate_per_min allows events",
            ));
        }
        self.level_db
            .validate_within(&format!("{prefix}.level_db"), -60.0, 40.0)
    }

    /// Whether any event can be drawn.
    pub fn enabled(&self) -> bool {
        self.rate_per_min.hi() > 0.0 && !self.kinds.is_empty()
    }
}

/// One drawn event of a recording.
#[derive(Clone, Debug, PartialEq)]
pub struct RoomEvent {
    /// Its kind.
    pub kind: EventKind,
    /// Onset (s from the recording's start).
    pub onset_s: f64,
    /// World position (m).
    pub position_m: [f64; 3],
    /// Power at the mics over its duration re the room noise (dB).
    pub level_db: f64,
    /// The dry sound at 44.1 kHz (peak ≈ 1; the renderer sets the level).
    pub signal: Vec<f32>,
}

/// Draws a recording's events: Poisson arrivals over `length_s`, each placed by its kind in a
/// room of `size_m` where `free(x, y)` says a floor point is clear of furniture and of the robot
/// (floor and desk events take up to 20 tries; an event that finds no place is dropped).
pub fn draw_events<R: Rng + ?Sized>(
    cfg: &RoomEventsConfig,
    length_s: f64,
    size_m: [f64; 3],
    fs_hz: f64,
    free: &dyn Fn([f64; 2]) -> bool,
    rng: &mut R,
) -> Vec<RoomEvent> {
    if !cfg.enabled() || length_s <= 0.0 {
        return Vec::new();
    }
    let rate_per_s = cfg.rate_per_min.draw(rng) / 60.0;
    let mut out = Vec::new();
    if rate_per_s <= 0.0 {
        return out;
    }
    let mut t = 0.0;
    loop {
        // Exponential gaps: −ln(1 − u)/λ with u ∈ [0, 1).
        t += -(1.0 - rng.random::<f64>()).ln() / rate_per_s;
        if t >= length_s {
            return out;
        }
        let kind = cfg.kinds[rng.random_range(0..cfg.kinds.len())];
        let level_db = cfg.level_db.draw(rng);
        let signal = dry_sound(kind, fs_hz, rng);
        if let Some(position_m) = place(kind, size_m, free, rng) {
            out.push(RoomEvent {
                kind,
                onset_s: t,
                position_m,
                level_db,
                signal,
            });
        }
    }
}

/// Where a kind sounds (see the module table); `None` when no free point was found.
fn place<R: Rng + ?Sized>(
    kind: EventKind,
    size_m: [f64; 3],
    free: &dyn Fn([f64; 2]) -> bool,
    rng: &mut R,
) -> Option<[f64; 3]> {
    let [lx, ly, lz] = size_m;
    for _ in 0..20 {
        let p = match kind {
            EventKind::Door => against_wall(rng, size_m, 0.05, 1.0_f64.min(lz - 0.1)),
            EventKind::Knock => {
                let z = uniform(rng, 0.5, 1.5_f64.min(lz - 0.1));
                against_wall(rng, size_m, 0.05, z)
            }
            EventKind::Chair => [
                uniform(rng, 0.2, lx - 0.2),
                uniform(rng, 0.2, ly - 0.2),
                0.05,
            ],
            EventKind::Keyboard => [
                uniform(rng, 0.2, lx - 0.2),
                uniform(rng, 0.2, ly - 0.2),
                0.75,
            ],
        };
        if free([p[0], p[1]]) {
            return Some(p);
        }
    }
    None
}

/// The dry sound of one event of `kind` (see the module table), peak-normalised.
pub fn dry_sound<R: Rng + ?Sized>(kind: EventKind, fs_hz: f64, rng: &mut R) -> Vec<f32> {
    let ms = |t: f64| (t * 1e-3 * fs_hz).round() as usize;
    let mut x = match kind {
        EventKind::Door => {
            let thud_at = ms(uniform(rng, 40.0, 150.0));
            let mut x = vec![0.0; thud_at + ms(300.0)];
            add_click(&mut x, 0, ms(2.0), 1_000.0, 1.0, fs_hz, rng);
            let tau = uniform(rng, 30.0, 60.0);
            let tau_samples = tau * 1e-3 * fs_hz;
            add_burst(
                &mut x,
                thud_at,
                ms(5.0 * tau),
                tau_samples,
                Pass::Low(300.0),
                8.0,
                fs_hz,
                rng,
            );
            x
        }
        EventKind::Chair => scrape(ms(uniform(rng, 200.0, 800.0)), fs_hz, rng),
        EventKind::Keyboard => {
            let keys = rng.random_range(4..=20usize);
            let gaps: Vec<usize> = (0..keys).map(|_| ms(uniform(rng, 60.0, 200.0))).collect();
            let mut x = vec![0.0; gaps.iter().sum::<usize>() + ms(100.0)];
            let mut at = 0;
            for gap in gaps {
                let a = uniform(rng, 0.5, 1.0);
                add_click(&mut x, at, ms(1.5), 2_000.0, a, fs_hz, rng);
                let release = at + ms(uniform(rng, 30.0, 80.0));
                add_click(&mut x, release, ms(1.0), 2_000.0, 0.5 * a, fs_hz, rng);
                at += gap;
            }
            x
        }
        EventKind::Knock => {
            let knocks = rng.random_range(2..=4usize);
            let f0 = uniform(rng, 150.0, 600.0);
            let tau = uniform(rng, 10.0, 30.0);
            let gap = ms(uniform(rng, 120.0, 250.0));
            let mut x = vec![0.0; knocks * gap + ms(6.0 * tau)];
            for k in 0..knocks {
                let a = uniform(rng, 0.6, 1.0);
                add_ring(&mut x, k * gap, ms(6.0 * tau), f0, tau, a, fs_hz);
                add_click(&mut x, k * gap, ms(1.0), 1_500.0, 0.3 * a, fs_hz, rng);
            }
            x
        }
    };
    let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if peak > 0.0 {
        x.iter_mut().for_each(|v| *v /= peak);
    }
    x.into_iter().map(|v| v as f32).collect()
}

/// Which side of its one-pole filter a burst keeps.
#[derive(Clone, Copy)]
enum Pass {
    /// Above the corner (Hz): a click.
    High(f64),
    /// Below the corner (Hz): a thud.
    Low(f64),
}

/// `len` samples from `at` of white noise filtered by `pass`, decaying as `e^{−t/tau}` (`tau`
/// in samples), scaled by `a`.
#[allow(clippy::too_many_arguments)] // a burst's place, shape and level
fn add_burst<R: Rng + ?Sized>(
    x: &mut [f64],
    at: usize,
    len: usize,
    tau: f64,
    pass: Pass,
    a: f64,
    fs: f64,
    rng: &mut R,
) {
    let hz = match pass {
        Pass::High(hz) | Pass::Low(hz) => hz,
    };
    let k = (-2.0 * std::f64::consts::PI * hz / fs).exp();
    let mut lp = 0.0;
    for (t, v) in x.iter_mut().skip(at).take(len).enumerate() {
        let n = 2.0 * rng.random::<f64>() - 1.0;
        lp = k * lp + (1.0 - k) * n;
        let filtered = match pass {
            Pass::High(_) => n - lp,
            Pass::Low(_) => lp,
        };
        *v += a * filtered * (-(t as f64) / tau).exp();
    }
}

/// A click: high-passed noise at `hp_hz` decaying over `tau` samples, 6 `tau` long.
#[allow(clippy::too_many_arguments)] // a click's place, shape and level
fn add_click<R: Rng + ?Sized>(
    x: &mut [f64],
    at: usize,
    tau: usize,
    hp_hz: f64,
    a: f64,
    fs: f64,
    rng: &mut R,
) {
    let tau = tau.max(1);
    add_burst(x, at, 6 * tau, tau as f64, Pass::High(hp_hz), a, fs, rng);
}

/// A damped resonance `a sin(2π f0 t) e^{−t/τ}` of `len` samples from `at`.
fn add_ring(x: &mut [f64], at: usize, len: usize, f0: f64, tau_ms: f64, a: f64, fs: f64) {
    for (t, v) in x.iter_mut().skip(at).take(len).enumerate() {
        let s = t as f64 / fs;
        *v += a * (2.0 * std::f64::consts::PI * f0 * s).sin() * (-s / (tau_ms * 1e-3)).exp();
    }
}

/// A scrape of `len` samples: noise between ~150–400 Hz and ~1.5–4 kHz, modulated by the
/// stick-slip rate (15–60 Hz, its phase jittered), with 30-ms raised-cosine fades.
fn scrape<R: Rng + ?Sized>(len: usize, fs: f64, rng: &mut R) -> Vec<f64> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let (lo, hi) = (uniform(rng, 150.0, 400.0), uniform(rng, 1_500.0, 4_000.0));
    let (k_lo, k_hi) = ((-two_pi * lo / fs).exp(), (-two_pi * hi / fs).exp());
    let rate = uniform(rng, 15.0, 60.0);
    let fade = ((0.03 * fs) as usize).min(len / 2).max(1);
    let (mut a, mut b, mut phase) = (0.0, 0.0, 0.0);
    (0..len)
        .map(|t| {
            let n = 2.0 * rng.random::<f64>() - 1.0;
            a = k_hi * a + (1.0 - k_hi) * n; // low-pass at `hi`
            b = k_lo * b + (1.0 - k_lo) * a; // its part below `lo`, removed
            phase += two_pi * rate * (1.0 + 0.2 * (rng.random::<f64>() - 0.5)) / fs;
            let stick_slip = 0.5 + 0.5 * phase.sin().abs();
            let edge = (t.min(len - 1 - t) as f64 / fade as f64).min(1.0);
            let window = 0.5 - 0.5 * (std::f64::consts::PI * edge).cos();
            (a - b) * stick_slip * window
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn on() -> RoomEventsConfig {
        RoomEventsConfig {
            rate_per_min: Span::new(6.0, 6.0),
            ..RoomEventsConfig::default()
        }
    }

    #[test]
    fn off_by_default_and_poisson_when_on() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let size = [5.0, 4.0, 2.7];
        let none = draw_events(
            &RoomEventsConfig::default(),
            600.0,
            size,
            44_100.0,
            &|_| true,
            &mut rng,
        );
        assert!(none.is_empty());
        // 6 per minute over 100 minutes: 600 expected, Poisson sd ≈ 24.
        let ev = draw_events(&on(), 6_000.0, size, 8_000.0, &|_| true, &mut rng);
        assert!((520..=680).contains(&ev.len()), "{}", ev.len());
        let mut seen = [0usize; 4];
        for e in &ev {
            seen[EventKind::ALL.iter().position(|k| *k == e.kind).unwrap()] += 1;
            let [x, y, z] = e.position_m;
            assert!(x > 0.0 && x < size[0] && y > 0.0 && y < size[1] && z > 0.0 && z < size[2]);
            assert!((-5.0..=15.0).contains(&e.level_db) && e.onset_s < 6_000.0);
        }
        assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
        assert!(ev.windows(2).all(|w| w[0].onset_s < w[1].onset_s));
    }

    #[test]
    fn floor_events_avoid_what_is_not_free_and_walls_hold_doors() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let size = [5.0, 4.0, 2.7];
        // Only the left half of the room is free.
        let ev = draw_events(&on(), 3_000.0, size, 8_000.0, &|p| p[0] < 2.5, &mut rng);
        for e in &ev {
            assert!(e.position_m[0] < 2.5, "{e:?}");
            if e.kind == EventKind::Door {
                let [x, y, _] = e.position_m;
                let wall = x.min(size[0] - x).min(y).min(size[1] - y);
                assert!((wall - 0.05).abs() < 1e-9 && (e.position_m[2] - 1.0).abs() < 1e-9);
            }
        }
        // Nothing free: every event is dropped, none lands in furniture.
        assert!(draw_events(&on(), 600.0, size, 8_000.0, &|_| false, &mut rng).is_empty());
    }

    /// Each kind's sound is what the table says: as long as its parts, peaking at 1, and
    /// coloured in order — key clicks brightest, then the scrape, then the door's thud and the
    /// knock's resonance.
    #[test]
    fn sounds_have_their_kinds_duration_and_colour() {
        let fs = 44_100.0;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut bright = [0.0f64; 4];
        for (k, kind) in EventKind::ALL.into_iter().enumerate() {
            for _ in 0..5 {
                let x = dry_sound(kind, fs, &mut rng);
                let peak = x.iter().fold(0.0f32, |m, v| m.max(v.abs()));
                assert!((peak - 1.0).abs() < 1e-6, "{kind:?}");
                let dur_ms = x.len() as f64 / fs * 1e3;
                let (lo, hi) = match kind {
                    EventKind::Door => (340.0, 451.0),
                    EventKind::Chair => (199.0, 801.0),
                    EventKind::Keyboard => (340.0, 4_101.0),
                    EventKind::Knock => (300.0, 1_181.0),
                };
                assert!((lo..hi).contains(&dur_ms), "{kind:?} {dur_ms} ms");
                // Colour: the energy of sample-to-sample differences re the energy (white: 2).
                let e: f64 = x.iter().map(|v| (*v as f64).powi(2)).sum();
                let d: f64 = x.windows(2).map(|w| ((w[1] - w[0]) as f64).powi(2)).sum();
                bright[k] += d / e / 5.0;
            }
        }
        let [door, chair, keyboard, knock] = bright;
        assert!(keyboard > chair && chair > door.max(knock), "{bright:?}");
        assert!(door.max(knock) < 0.2 && keyboard > 1.0, "{bright:?}");
    }

    #[test]
    fn an_empty_kind_list_with_events_is_refused_by_name() {
        let cfg = RoomEventsConfig {
            kinds: Vec::new(),
            ..on()
        };
        let e = cfg.validate("noise.events").unwrap_err().to_string();
        assert!(e.contains("noise.events.kinds"), "{e}");
        let neg = RoomEventsConfig {
            rate_per_min: Span::new(-1.0, 2.0),
            ..on()
        };
        assert!(
            neg.validate("noise.events")
                .unwrap_err()
                .to_string()
                .contains("rate_per_min")
        );
    }
}
