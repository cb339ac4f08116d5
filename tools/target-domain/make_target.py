#!/usr/bin/env python3
"""A target domain that sneak did not make: a Robot-Kidnapper-layout dataset rendered with
pyroomacoustics in non-shoebox rooms, with recorded footstep samples (Debian's minetest-data,
see fetch_footsteps.sh) and noise sources of this script's own.

    make_target.py generate --out DIR [--rooms 6] [--minutes 4] [--test-rooms 2]
                            [--test-minutes 2] [--seed 1] [--layout FILE] [--write-layout]
    make_target.py subset --data DIR --minutes M --out DIR2

`generate` writes DIR/data.csv, DIR/<clip>/audio.wav (float32, 44.1 kHz, 44100 x mics),
DIR/empty/<key>.wav + DIR/empty/empty_aug.csv, and (with --write-layout) DIR/meta/layout.json.
Like the recorded dataset it writes no layout unless asked. The last --test-rooms rooms get
--test-minutes of person audio, the others --minutes. Every room and every take draws from its
own seeded stream, so a room's first k takes do not depend on --minutes: `subset` keeps the
first takes of each training room up to M minutes (a nested budget), links their clip folders
and keeps the test rooms whole.

What it models and what it does not: README.md beside this file.
"""

import argparse
import csv
import glob
import json
import math
import os
import sys

import numpy as np
import pyroomacoustics as pra
import soundfile as sf
from pyroomacoustics.directivities import Cardioid, DirectionVector
from scipy.signal import fftconvolve, resample_poly, sosfilt, butter

FS = 44100
CLIP = FS  # 1-s clips
HOP = FS // 4  # 4 Hz grid
DATE = "20250301"
STYLES = ("still", "sneaky", "normal", "loud")
CLASSES = {"still": 1, "sneaky": 2, "normal": 3, "loud": 4}
# Walking speed (m/s) and footstep level (dB re normal) per style.
SPEED = {"still": (0.0, 0.0), "sneaky": (0.4, 0.7), "normal": (0.9, 1.3), "loud": (1.1, 1.5)}
STEP_DB = {"still": -18.0, "sneaky": -12.0, "normal": 0.0, "loud": 6.0}
# Person-to-noise ratio per style (dB), drawn per take: mean person power over the take
# (mic average) / noise power, as the recorded dataset's loudness ordering.
PNR_DB = {"still": (-15, -3), "sneaky": (-9, 3), "normal": (-4, 9), "loud": (1, 14)}
STYLE_SHARE = {"still": 0.1, "sneaky": 0.3, "normal": 0.3, "loud": 0.3}

FLOORS = ["linoleum_on_concrete", "concrete_floor", "carpet_thin", "wood_16mm", "ceramic_tiles",
          "carpet_tufted_9.5mm", "marble_floor"]
WALLS = ["plasterboard", "brickwork", "rough_concrete", "gypsum_board", "wooden_lining",
         "glass_window", "smooth_brickwork_flush_pointing", "limestone_wall"]
CEILINGS = ["ceiling_plasterboard", "ceiling_fissured_tile", "ceiling_perforated_gypsum_board",
            "hard_surface", "ceiling_fibre_absorber"]
# Which recorded footstep family each floor sounds like; soft floors low-pass the step.
FLOOR_STEPS = {"linoleum_on_concrete": ("hard", None), "concrete_floor": ("hard", None),
               "carpet_thin": ("hard", 1500.0), "wood_16mm": ("wood", None),
               "ceramic_tiles": ("hard", None), "carpet_tufted_9.5mm": ("wood", 900.0),
               "marble_floor": ("metal", None)}

STRETCH4 = {"name": "stretch4", "mics": [
    {"position_m": [0.12, 0.12, 0.95], "pattern": "cardioid", "look_azimuth_deg": 45.0},
    {"position_m": [0.12, -0.12, 0.95], "pattern": "cardioid", "look_azimuth_deg": -45.0},
    {"position_m": [-0.12, 0.12, 0.95], "pattern": "cardioid", "look_azimuth_deg": 135.0},
    {"position_m": [-0.12, -0.12, 0.95], "pattern": "cardioid", "look_azimuth_deg": -135.0}]}


def rng_for(seed, *path):
    """A seeded stream per (seed, path): independent of how many other streams were used."""
    return np.random.default_rng(np.random.SeedSequence([seed, *path]))


# ---------------------------------------------------------------- geometry

def room_polygon(rng):
    """An extruded floor plan that is not a box: an L-shape, a room with an alcove, or a T."""
    a, b = rng.uniform(5.0, 9.0), rng.uniform(4.0, 7.5)
    kind = rng.choice(["L", "alcove", "T"])
    if kind == "L":
        cx, cy = rng.uniform(0.35, 0.6) * a, rng.uniform(0.35, 0.6) * b
        pts = [(0, 0), (a, 0), (a, cy), (cx, cy), (cx, b), (0, b)]
    elif kind == "alcove":
        w, d = rng.uniform(1.2, 2.5), rng.uniform(0.8, 1.8)
        x0 = rng.uniform(0.5, a - w - 0.5)
        pts = [(0, 0), (a, 0), (a, b), (x0 + w, b), (x0 + w, b + d), (x0, b + d), (x0, b), (0, b)]
    else:
        w = rng.uniform(0.3, 0.5) * a
        x0 = (a - w) / 2
        d = rng.uniform(1.5, 3.0)
        pts = [(0, 0), (a, 0), (a, b), (x0 + w, b), (x0 + w, b + d), (x0, b + d), (x0, b), (0, b)]
    return str(kind), np.array(pts, dtype=float)


def inside(poly, p, margin=0.0):
    """Point-in-polygon (ray casting) with at least `margin` metres to every edge."""
    x, y = p
    n = len(poly)
    ins = False
    for i in range(n):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            ins = not ins
    if not ins:
        return False
    return margin <= 0 or edge_distance(poly, p) >= margin


def edge_distance(poly, p):
    p = np.asarray(p, dtype=float)
    best = np.inf
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        best = min(best, np.linalg.norm(p - (a + t * (b - a))))
    return best


def free_point(rng, poly, margin, avoid=(), avoid_r=0.0, tries=2000):
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    for _ in range(tries):
        p = rng.uniform(lo, hi)
        if inside(poly, p, margin) and all(np.linalg.norm(p - q) >= avoid_r for q in avoid):
            return p
    raise RuntimeError("no free point found")


def segment_free(poly, a, b, margin, robot, robot_r):
    for t in np.linspace(0, 1, 12):
        p = a + t * (b - a)
        if not inside(poly, p, margin) or np.linalg.norm(p - robot) < robot_r:
            return False
    return True


# ---------------------------------------------------------------- the rig and the robot

def load_layout(path):
    if path is None:
        return STRETCH4
    if path.endswith(".json"):
        with open(path) as f:
            return json.load(f)
    import tomllib
    with open(path, "rb") as f:
        return tomllib.load(f)


def mic_poses(layout, robot_xy, yaw):
    """World positions (3 x M) and look azimuths (deg) of the mics for a robot pose."""
    c, s = math.cos(yaw), math.sin(yaw)
    pos, look = [], []
    for m in layout["mics"]:
        x, y, z = m["position_m"]
        pos.append([robot_xy[0] + c * x - s * y, robot_xy[1] + s * x + c * y, z])
        look.append(math.degrees(yaw) + m.get("look_azimuth_deg", 0.0))
    return np.array(pos).T, look


def directivities(layout, look):
    out = []
    for m, az in zip(layout["mics"], look):
        pat = m.get("pattern", "cardioid")
        if pat == "omni":
            out.append(None)
            continue
        out.append(Cardioid(DirectionVector(azimuth=az, colatitude=90.0 - m.get("look_elevation_deg", 0.0),
                                            degrees=True)))
    return out


# ---------------------------------------------------------------- acoustics

class Room:
    """One room: its floor plan, materials and pyroomacoustics' image-source model."""

    def __init__(self, seed, index):
        rng = rng_for(seed, index, 0)
        self.kind, self.poly = room_polygon(rng)
        self.height = rng.uniform(2.5, 3.3)
        self.floor = str(rng.choice(FLOORS))
        self.walls = [str(rng.choice(WALLS)) for _ in range(len(self.poly))]
        self.ceiling = str(rng.choice(CEILINGS))
        self.max_order = int(rng.integers(3, 6))
        self.scatter = float(rng.uniform(0.05, 0.3))
        self.tail_rt60 = None

    def pra_room(self):
        mats = [pra.Material(w, self.scatter) for w in self.walls]
        r = pra.Room.from_corners(self.poly.T, fs=FS, max_order=self.max_order,
                                  materials=mats, air_absorption=True)
        r.extrude(self.height, materials={"floor": pra.Material(self.floor, self.scatter),
                                          "ceiling": pra.Material(self.ceiling, self.scatter)})
        return r

    def rirs(self, layout, robot_xy, yaw, sources, rng):
        """RIRs [source][mic] for point sources seen by the rig at this pose, each with a
        diffuse exponential tail past the image-source order (Sabine T60 of the room)."""
        r = self.pra_room()
        pos, look = mic_poses(layout, robot_xy, yaw)
        r.add_microphone_array(pos, directivity=directivities(layout, look))
        for s in sources:
            r.add_source(list(s))
        r.compute_rir()
        if self.tail_rt60 is None:
            self.tail_rt60 = float(np.clip(r.rt60_theory(formula="sabine"), 0.15, 1.5))
        out = []
        for si in range(len(sources)):
            out.append([self._with_tail(np.asarray(r.rir[m][si]), rng) for m in range(pos.shape[1])])
        return out

    def _with_tail(self, h, rng):
        n = len(h)
        t60 = self.tail_rt60
        tail_n = int(t60 * FS)
        start = int(0.6 * n)
        env = np.exp(-6.9 * np.arange(tail_n) / (t60 * FS))
        ref = np.sqrt(np.mean(h[start:] ** 2) + 1e-20)
        tail = rng.standard_normal(tail_n) * env * ref
        out = np.zeros(start + tail_n)
        out[:n] += h
        out[start:] += tail * np.linspace(0, 1, tail_n).clip(0, 0.05) / 0.05
        return out


# ---------------------------------------------------------------- signals

def colored_noise(rng, n, tilt_db_oct):
    """Gaussian noise with a spectral tilt (dB per octave)."""
    spec = rng.standard_normal(n // 2 + 1) + 1j * rng.standard_normal(n // 2 + 1)
    f = np.fft.rfftfreq(n, 1 / FS)
    f[0] = f[1]
    spec *= (f / 1000.0) ** (tilt_db_oct / 6.02)
    x = np.fft.irfft(spec, n)
    return x / (np.std(x) + 1e-12)


def hvac_noise(rng, n):
    """A stationary room source: tilted noise, a low rumble and mains-harmonic hum."""
    x = colored_noise(rng, n, rng.uniform(-6, -2))
    t = np.arange(n) / FS
    mains = rng.choice([50.0, 60.0])
    for k in (2, 4, 6):
        x += rng.uniform(0.05, 0.3) * np.sin(2 * np.pi * mains * k * t + rng.uniform(0, 6.28))
    return x / np.std(x)


def fan_noise(rng, n):
    """The robot's fan: band-passed noise with a blade-pass tone and harmonics."""
    sos = butter(2, [rng.uniform(300, 600), rng.uniform(1500, 4000)], btype="band", fs=FS, output="sos")
    x = sosfilt(sos, rng.standard_normal(n))
    x /= np.std(x) + 1e-12
    t = np.arange(n) / FS
    bpf = rng.uniform(120, 350)
    for k in (1, 2, 3):
        x += rng.uniform(0.1, 0.5) / k * np.sin(2 * np.pi * bpf * k * t + rng.uniform(0, 6.28))
    return x / np.std(x)


class Footsteps:
    """The recorded footstep bank, by floor family."""

    def __init__(self, folder):
        self.bank = {}
        files = sorted(glob.glob(os.path.join(folder, "*.ogg")) + glob.glob(os.path.join(folder, "*.wav")))
        if not files:
            sys.exit(f"error: no footstep samples in {folder}: run fetch_footsteps.sh first")
        for f in files:
            x, fs = sf.read(f, always_2d=True)
            x = x.mean(axis=1)
            if fs != FS:
                x = resample_poly(x, FS, fs)
            fam = next((k for k in ("hard", "wood", "metal") if f"_{k}_" in os.path.basename(f)), "hard")
            # Minetest's files hold one or several steps: split on the envelope.
            for step in split_steps(x):
                self.bank.setdefault(fam, []).append(step / (np.max(np.abs(step)) + 1e-12))
        self.all = [s for v in self.bank.values() for s in v]

    def draw(self, rng, family, lowpass_hz):
        pool = self.bank.get(family) or self.all
        x = pool[rng.integers(len(pool))]
        rate = rng.uniform(0.9, 1.1)  # pitch/length variety
        x = resample_poly(x, 100, int(round(100 * rate)))
        if lowpass_hz:
            x = sosfilt(butter(2, lowpass_hz, fs=FS, output="sos"), x)
        return x


def split_steps(x, min_gap_s=0.08):
    env = np.convolve(np.abs(x), np.ones(256) / 256, mode="same")
    on = env > 0.05 * env.max()
    steps, i, n = [], 0, len(x)
    while i < n:
        if on[i]:
            j = i
            while j < n and (on[j] or np.any(on[j:min(n, j + int(min_gap_s * FS))])):
                j += int(0.01 * FS)
            a, b = max(0, i - 64), min(n, j)
            if b - a > 0.03 * FS:
                steps.append(x[a:b].copy())
            i = j
        else:
            i += 1
    return steps or [x]


# ---------------------------------------------------------------- takes

def robot_path(rng, room, dynamic, dur):
    """(xy(t), yaw(t)) of the robot: standing, or driving slowly on a straight line."""
    xy0 = free_point(rng, room.poly, 1.0)
    yaw0 = rng.uniform(0, 2 * np.pi)
    if not dynamic:
        return (lambda t: xy0), (lambda t: yaw0)
    for _ in range(200):
        speed = rng.uniform(0.1, 0.25)
        heading = rng.uniform(0, 2 * np.pi)
        end = xy0 + speed * dur * np.array([np.cos(heading), np.sin(heading)])
        if segment_free(room.poly, xy0, end, 0.7, np.array([1e9, 1e9]), 0.0):
            wz = rng.uniform(-0.1, 0.1)
            d = end - xy0
            return (lambda t: xy0 + d * min(t / dur, 1.0)), (lambda t: yaw0 + wz * t)
    return (lambda t: xy0), (lambda t: yaw0)


def walk(rng, room, style, dur, robot_xy):
    """Footstep times and floor positions, and the person's position at any time."""
    speed = rng.uniform(*SPEED[style]) if style != "still" else 0.0
    # Waypoints around the robot at log-normal distances (median 1.7 m, as recorded).
    pts = [free_point(rng, room.poly, 0.4, avoid=[robot_xy(0)], avoid_r=0.7)]
    while len(pts) < 64:
        for _ in range(100):
            r = float(np.clip(np.exp(rng.normal(np.log(1.8), 0.45)), 0.7, 5.5))
            phi = rng.uniform(0, 2 * np.pi)
            q = robot_xy(0) + r * np.array([np.cos(phi), np.sin(phi)])
            if segment_free(room.poly, pts[-1], q, 0.35, robot_xy(0), 0.6):
                pts.append(q)
                break
        else:
            break
    seg = [np.linalg.norm(b - a) for a, b in zip(pts, pts[1:])]
    cum = np.concatenate([[0], np.cumsum(seg)])

    def where(t):
        if speed == 0.0 or len(pts) == 1:
            return pts[0]
        s = min(speed * t, cum[-1])
        k = min(np.searchsorted(cum, s, side="right") - 1, len(seg) - 1)
        f = (s - cum[k]) / max(seg[k], 1e-9)
        return pts[k] + f * (pts[k + 1] - pts[k])

    steps = []
    if style == "still":
        # A standing person shifts their weight now and then.
        t = rng.uniform(1.0, 4.0)
        while t < dur - 0.3:
            steps.append((t, where(t)))
            t += rng.uniform(2.0, 6.0)
    else:
        interval = 0.7 / speed * rng.uniform(0.9, 1.1) if speed > 0 else 1.0
        t, side = rng.uniform(0.05, 0.4), 1.0
        while t < dur - 0.2:
            p = where(t)
            q = where(t + 0.05)
            d = q - p
            nrm = np.array([-d[1], d[0]]) / (np.linalg.norm(d) + 1e-9)
            steps.append((t, p + side * 0.09 * nrm))
            side = -side
            t += interval * rng.uniform(0.93, 1.07)
    return steps, where


def render_take(room, layout, bank, seed, room_i, take_i, style, dynamic, dur, empty=False):
    """One recording: audio (M x N) and, for a person, the label function."""
    rng = rng_for(seed, room_i, 1, take_i)
    n = int(dur * FS)
    m = len(layout["mics"])
    rxy, ryaw = robot_path(rng, room, dynamic, dur)
    # Noise: a room source (per room: fixed position) and the robot's fan at its base.
    nrng = rng_for(seed, room_i, 2)
    src_xy = free_point(nrng, room.poly, 0.3)
    src = [src_xy[0], src_xy[1], nrng.uniform(0.3, room.height - 0.3)]
    blocks = max(1, int(np.ceil(dur / 2.0))) if dynamic else 1
    bn = int(np.ceil(n / blocks))
    room_sig, fan_sig = hvac_noise(rng, n), fan_noise(rng, n)
    noise = np.zeros((m, n + FS * 2))
    src_gain_db = nrng.uniform(-3, 6)  # room source re the fan
    for b in range(blocks):
        t = (b + 0.5) * bn / FS
        xy, yaw = rxy(t), ryaw(t)
        fan = [xy[0] - 0.1 * math.cos(yaw), xy[1] - 0.1 * math.sin(yaw), 0.2]
        h = room.rirs(layout, xy, yaw, [src, fan], rng)
        a, e = b * bn, min(n, (b + 1) * bn)
        for mi in range(m):
            noise[mi, a:a + (e - a) + len(h[0][mi]) - 1] += fftconvolve(room_sig[a:e], h[0][mi]) * 10 ** (src_gain_db / 20)
            noise[mi, a:a + (e - a) + len(h[1][mi]) - 1] += fftconvolve(fan_sig[a:e], h[1][mi])
    noise = noise[:, :n]
    noise /= np.sqrt(np.mean(noise ** 2)) + 1e-12
    person = np.zeros((m, n + FS * 3))
    label = None
    steps = []
    if not empty:
        steps, where = walk(rng, room, style, dur, rxy)
        fam, lp = FLOOR_STEPS[room.floor]
        # Steps share RIRs in 0.5-s groups of the robot's pose (it moves < 0.13 m meanwhile).
        groups = {}
        for t, p in steps:
            groups.setdefault(int(t / 0.5) if dynamic else 0, []).append((t, p))
        for g, items in groups.items():
            t_ref = items[0][0]
            hs = room.rirs(layout, rxy(t_ref), ryaw(t_ref), [[p[0], p[1], 0.03] for _, p in items], rng)
            for (t, p), h in zip(items, hs):
                x = bank.draw(rng, fam, lp) * 10 ** ((STEP_DB[style] + rng.normal(0, 2.5)) / 20)
                a = int(t * FS)
                for mi in range(m):
                    y = fftconvolve(x, h[mi])
                    person[mi, a:a + len(y)] += y
        person = person[:, :n]

        def label(t):
            p = where(t)
            xy, yaw = rxy(t), ryaw(t)
            d = p - xy
            az = (math.atan2(d[1], d[0]) - yaw) % (2 * math.pi)
            return az, float(np.hypot(*d))

        if steps:
            pnr = rng.uniform(*PNR_DB[style])
            p_pow = np.mean(person ** 2)
            person *= 10 ** (pnr / 20) / np.sqrt(p_pow + 1e-20)
        else:
            person[:] = 0.0
    else:
        person = person[:, :n]
    self_noise = rng.standard_normal((m, n)) * 10 ** (rng.uniform(-38, -28) / 20)
    # Per-capsule gain spread (+-1 dB) as real rigs have.
    gains = 10 ** (rng.normal(0, 0.5, size=(m, 1)) / 20)
    audio = (person + noise + self_noise) * gains
    audio *= 0.05 / (np.sqrt(np.mean(audio ** 2)) + 1e-12)  # the recorder's gain
    return audio.astype(np.float32), label


# ---------------------------------------------------------------- the dataset

def takes_of(seed, room_i, minutes):
    """The room's person takes: (style, robot state, seconds), drawn until `minutes` are
    covered; take k depends only on (seed, room, k)."""
    out, total = [], 0.0
    k = 0
    while total < minutes * 60 - 1e-6:
        rng = rng_for(seed, room_i, 3, k)
        style = str(rng.choice(STYLES, p=[STYLE_SHARE[s] for s in STYLES]))
        dyn = bool(rng.random() < 0.5)
        dur = float(min(rng.uniform(10.0, 20.0), max(minutes * 60 - total, 4.0)))
        out.append((style, dyn, round(dur, 2)))
        total += dur
        k += 1
    return out


def write_wav(path, audio):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    sf.write(tmp, audio.T, FS, subtype="FLOAT", format="WAV")
    os.replace(tmp, path)


def generate(a):
    bank = Footsteps(a.footsteps)
    layout = load_layout(a.layout)
    os.makedirs(a.out, exist_ok=True)
    rows, aug = [], []
    info = {"seed": a.seed, "rooms": []}
    for ri in range(a.rooms):
        room = Room(a.seed, ri)
        name = f"{a.room_prefix}-{ri:02d}"
        test = ri >= a.rooms - a.test_rooms
        minutes = a.test_minutes if test else a.minutes
        takes = takes_of(a.seed, ri, minutes)
        counters = {}
        for ti, (style, dyn, dur) in enumerate(takes):
            robot = "dynamic" if dyn else "static"
            key = (style, robot)
            counters[key] = counters.get(key, 0) + 1
            audio, label = render_take(room, layout, bank, a.seed, ri, ti, style, dyn, dur)
            cond = f"{DATE}_{name}_{robot}_emptycond"
            for ci, s in enumerate(range(0, audio.shape[1] - CLIP + 1, HOP)):
                path = f"{DATE}_{name}_p01_{style}_{robot}_{counters[key]}_{ci}"
                az, r = label((s + CLIP / 2) / FS)
                write_wav(os.path.join(a.out, path, "audio.wav"), audio[:, s:s + CLIP])
                rows.append([path, 1, 1440 * az / (2 * math.pi), r, cond, CLASSES[style], ti])
            print(f"{name} take {ti + 1}/{len(takes)} {style} {robot} {dur:.1f} s", file=sys.stderr)
        for robot in ("static", "dynamic"):
            dyn = robot == "dynamic"
            base = 1000 + (1 if dyn else 0) * 10
            cond = f"{DATE}_{name}_{robot}_emptycond"
            audio, _ = render_take(room, layout, bank, a.seed, ri, base, "normal", dyn, 25.0, empty=True)
            write_wav(os.path.join(a.out, "empty", f"{cond}.wav"), audio)
            aug.append([f"{cond}.wav", 25.0])
            audio, _ = render_take(room, layout, bank, a.seed, ri, base + 1, "normal", dyn, a.empty_s, empty=True)
            for ci, s in enumerate(range(0, audio.shape[1] - CLIP + 1, HOP)):
                path = f"{DATE}_{name}_empty_{robot}_1_{ci}"
                write_wav(os.path.join(a.out, path, "audio.wav"), audio[:, s:s + CLIP])
                rows.append([path, 0, -1, -1, cond, 0, -1])
        info["rooms"].append({"name": name, "shape": room.kind, "floor": room.floor, "walls": room.walls,
                              "ceiling": room.ceiling, "height_m": room.height, "max_order": room.max_order,
                              "tail_rt60_s": room.tail_rt60, "test": test, "takes": takes})
    write_tables(a.out, rows, aug)
    if a.write_layout:
        os.makedirs(os.path.join(a.out, "meta"), exist_ok=True)
        with open(os.path.join(a.out, "meta", "layout.json"), "w") as f:
            json.dump(layout, f, indent=1)
    with open(os.path.join(a.out, "target.json"), "w") as f:
        json.dump(info, f, indent=1)
    print(f"wrote {len(rows)} clips in {a.rooms} rooms to {a.out}", file=sys.stderr)


def write_tables(out, rows, aug):
    tmp = os.path.join(out, "data.csv.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["path", "person", "centerpoint_x", "depth", "emptycond", "classes"])
        for r in rows:
            w.writerow([r[0], r[1], f"{r[2]:.3f}" if r[1] else -1, f"{r[3]:.4f}" if r[1] else -1, r[4], r[5]])
    os.replace(tmp, os.path.join(out, "data.csv"))
    # The take of each row, for `subset` (the original ignores extra files).
    with open(os.path.join(out, "takes.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["path", "take_index"])
        for r in rows:
            w.writerow([r[0], r[6]])
    os.makedirs(os.path.join(out, "empty"), exist_ok=True)
    with open(os.path.join(out, "empty", "empty_aug.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["path", "length"])
        w.writerows(aug)


def subset(a):
    src = os.path.abspath(a.data)
    with open(os.path.join(src, "target.json")) as f:
        info = json.load(f)
    keep_takes = {}
    for room in info["rooms"]:
        if room["test"]:
            keep_takes[room["name"]] = None
            continue
        total, k = 0.0, 0
        for style, dyn, dur in room["takes"]:
            if total >= a.minutes * 60 - 1e-6:
                break
            total += dur
            k += 1
        keep_takes[room["name"]] = k
    take_of = {}
    with open(os.path.join(src, "takes.csv")) as f:
        for r in csv.DictReader(f):
            take_of[r["path"]] = int(r["take_index"])
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(src, "data.csv")) as f, open(os.path.join(a.out, "data.csv"), "w", newline="") as g:
        rd = csv.reader(f)
        w = csv.writer(g)
        w.writerow(next(rd))
        n = 0
        for r in rd:
            room = r[0].split("_")[1]
            lim, t = keep_takes[room], take_of[r[0]]
            if lim is not None and t >= lim:
                continue
            w.writerow(r)
            n += 1
            dst = os.path.join(a.out, r[0])
            if not os.path.exists(dst):
                os.symlink(os.path.join(src, r[0]), dst)
    for extra in ("empty", "meta"):
        if os.path.isdir(os.path.join(src, extra)) and not os.path.exists(os.path.join(a.out, extra)):
            os.symlink(os.path.join(src, extra), os.path.join(a.out, extra))
    print(f"{n} clips, training rooms at <= {a.minutes} min each, in {a.out}", file=sys.stderr)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    g = sub.add_parser("generate", help="render a dataset")
    g.add_argument("--out", required=True)
    g.add_argument("--rooms", type=int, default=6)
    g.add_argument("--minutes", type=float, default=4.0, help="person audio per training room (min)")
    g.add_argument("--test-rooms", type=int, default=2, help="the last N rooms are the held-out ones")
    g.add_argument("--test-minutes", type=float, default=2.0, help="person audio per held-out room (min)")
    g.add_argument("--empty-s", type=float, default=15.0, help="empty-room clips' recording per state (s)")
    g.add_argument("--seed", type=int, default=1)
    g.add_argument("--room-prefix", default="tgt")
    g.add_argument("--layout", help="a sneak layout file (.json/.toml); default stretch4")
    g.add_argument("--write-layout", action="store_true", help="also write meta/layout.json")
    g.add_argument("--footsteps", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "samples"))
    s = sub.add_parser("subset", help="the first takes of each training room, up to M minutes")
    s.add_argument("--data", required=True)
    s.add_argument("--minutes", type=float, required=True)
    s.add_argument("--out", required=True)
    a = p.parse_args()
    generate(a) if a.cmd == "generate" else subset(a)


if __name__ == "__main__":
    main()
