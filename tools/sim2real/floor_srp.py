"""The classical distance cue of docs/transfer.md ("The steps' onsets"): per clip, SRP-PHAT over
floor positions (azimuth x horizontal distance, the stretch4 mics 0.95 m up) of the transient-masked,
onset-weighted cross-spectra; prints azimuth MAE and near/far accuracy at 1.7 m per bucket.

    tools/target-domain/.venv/bin/python tools/sim2real/floor_srp.py DATA ROOM [ROOM ...]

Environment: NFFT, HOP (1024, 256), FLO/FHI band (300, 8000 Hz), KAPPA (transient margin, 4; 0 = no
mask), ONSET (1: onset weights, 0: none), SUB (1: subtract the quiet frames' cross-spectrum).
A prototype for measuring, not part of the pipeline (that is crates/doa/src/onset.rs)."""
import csv, math, os, sys
import numpy as np
import soundfile as sf

FS, C = 44100, 343.0
MICS = np.array([[0.12, 0.12, 0.95], [0.12, -0.12, 0.95], [-0.12, 0.12, 0.95], [-0.12, -0.12, 0.95]])
PAIRS = [(i, j) for i in range(4) for j in range(i + 1, 4)]
N, HOP = int(os.environ.get("NFFT", 1024)), int(os.environ.get("HOP", 256))
K = np.arange(N // 2 + 1)
lo, hi = int(float(os.environ.get("FLO", 300)) / FS * N), int(float(os.environ.get("FHI", 8000)) / FS * N)
kk = K[lo:hi]
AZ = np.radians(np.arange(0, 360, 3.0))
D = np.exp(np.linspace(math.log(0.3), math.log(8.0), 40))
A, R = np.meshgrid(AZ, D, indexing="ij")
pts = np.stack([R * np.cos(A), R * np.sin(A), np.zeros_like(A)], -1).reshape(-1, 3)
tau = np.linalg.norm(pts[:, None, :] - MICS[None], axis=-1) / C  # [cell, mic]
dt = np.stack([tau[:, i] - tau[:, j] for i, j in PAIRS], 1)
W = np.exp(1j * 2 * np.pi * kk[None, None, :] * FS / N * dt[:, :, None])  # [cell,pair,bin]
KAPPA = float(os.environ.get("KAPPA", 4))
ONSET = int(os.environ.get("ONSET", 1))

def stft(x):
    w = np.hanning(N + 1)[:-1]
    x = np.pad(x, (N // 2, N // 2))
    nf = 1 + (len(x) - N) // HOP
    idx = np.arange(N)[None] + HOP * np.arange(nf)[:, None]
    return np.fft.rfft(x[idx] * w, axis=1)

def feature(a):
    X = [stft(a[:, m])[:, lo:hi] for m in range(4)]
    P = sum(np.abs(x) ** 2 for x in X)
    floor = np.median(P, axis=0)
    w = np.maximum(P - KAPPA * floor, 0) / (P + 1e-30)
    if ONSET:
        e = np.log(P.sum(1) + 1e-30)
        rise = np.clip(e - np.maximum(np.r_[e[:1], e[:-1]], np.r_[e[:2], e[:-2]]), 0, None)
        w = w * rise[:, None]
    if w.sum() <= 0:
        return None
    Rp = []
    SUB = int(os.environ.get("SUB", 0))
    quiet = P <= np.median(P, axis=0)[None]  # [frame, bin]: at or below the bin's median
    for i, j in PAIRS:
        cs = X[i] * np.conj(X[j])
        if SUB:
            phi = (cs * quiet).sum(0) / np.maximum(quiet.sum(0), 1)
            cs = cs - phi[None]
        cs = cs / (np.abs(cs) + 1e-20)
        Rp.append((w * cs).sum(0))
    Rp = np.array(Rp)
    p = np.real((W * Rp[None]).sum((1, 2))).reshape(A.shape)
    ia, ir = np.unravel_index(int(np.argmax(p)), A.shape)
    prof = p.max(0)  # over azimuth: profile over distance
    return AZ[ia], D[ir], prof

def main():
    d, rooms = sys.argv[1], sys.argv[2:]
    rows = [r for r in csv.DictReader(open(os.path.join(d, "data.csv"))) if float(r["depth"]) > 0 and r["path"].split("_")[1] in rooms and "_still_" not in r["path"]]
    o = []; B = []
    for r in rows:
        a, _ = sf.read(os.path.join(d, r["path"], "audio.wav"), always_2d=True)
        f = feature(a)
        if f is None:
            continue
        az, dest, prof = f
        cx = float(r["centerpoint_x"])
        theta = (cx / 1440 * 2 * math.pi) if cx > 6.3 else cx
        err = abs((math.degrees(az - theta) + 180) % 360 - 180)
        # profile centroid in log d
        pp = np.clip(prof - prof.min(), 0, None); cen = math.exp((pp * np.log(D)).sum() / (pp.sum() + 1e-30))
        o.append((float(r["depth"]), dest, err, cen)); B.append("_".join(r["path"].split("_")[3:5]))
    o = np.array(o)
    far = o[:, 0] > 1.7
    B = np.array(B)
    for b in sorted(set(B)):
        m = B == b
        print(f"   {b}: n {m.sum()} az {o[m,2].mean():.1f} nf {100*(far[m]==(o[m,1]>1.7)).mean():.0f} % far {100*far[m].mean():.0f} %")
    for name, col in (("peak", 1), ("centroid", 3)):
        best = max((100 * (far == (o[:, col] > t)).mean(), t) for t in np.quantile(o[:, col], np.linspace(0.05, .95, 37)))
        print(f"{d.split('/')[-1]} {name}: n {len(o)} az MAE {o[:,2].mean():.1f} near/far@1.7 {100*(far==(o[:,col]>1.7)).mean():.1f} % best {best[0]:.1f}@{best[1]:.2f} always-far {100*far.mean():.0f} % r(log) {np.corrcoef(np.log(o[:,0]), np.log(o[:,col]))[0,1]:.2f}")

main()
