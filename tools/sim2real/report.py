#!/usr/bin/env python3
"""The sim-to-real study's table and plot (docs/sim2real.md) from the run folders that
tools/sim2real/study.sh wrote: azimuth MAE, near/far and presence (empty and person clips) on
the held-out target rooms, mean and spread (min-max) over the training seeds.

    report.py WORK --seeds 1 2 3 --budgets 1 4 16 [--png docs/img/sim2real.png] [--md OUT.md]
"""
import argparse
import json
import os
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(p):
    with open(p) as f:
        return json.load(f)


def presence(rep, empty):
    """Presence accuracy over the empty (or the person) buckets, clip-weighted."""
    n = ok = 0
    for name, b in rep["buckets"].items():
        if name.startswith("empty") != empty or b.get("presence_acc") is None:
            continue
        n += b["n"]
        ok += b["presence_acc"] * b["n"]
    return ok / n if n else float("nan")


def figures(rep):
    o = rep["overall"]
    return {"mae": o["mae_deg"], "nf": o.get("near_far_acc"), "pa": o.get("presence_acc"),
            "pe": presence(rep, True), "pp": presence(rep, False)}


DEFAULT_ALPHA = "1"  # sneak-train finetune's finetune.wise_alpha (1: no average)


def label(alpha):
    """The row name of a WiSE-FT average; at finetune's default alpha it is what finetune makes."""
    if alpha == DEFAULT_ALPHA:
        return "fine-tuned (defaults)"
    return "fine-tuned, α 1 (no average)" if alpha == "1" else f"WiSE-FT α {alpha}"


def agg(vals):
    vals = [v for v in vals if v is not None]
    if not vals:
        return None
    return statistics.mean(vals), min(vals), max(vals)


def fmt(a, pct=False):
    if a is None:
        return "–"
    m, lo, hi = a
    if pct:
        return f"{100 * m:.1f} % ({100 * lo:.0f}–{100 * hi:.0f})"
    return f"{m:.1f}° ({lo:.1f}–{hi:.1f})"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("work")
    p.add_argument("--seeds", nargs="+", default=["1", "2", "3"])
    p.add_argument("--budgets", nargs="+", default=["1", "4", "16"])
    p.add_argument("--wise", nargs="*", default=[], help="WiSE-FT alphas to report (study.sh WISE)")
    p.add_argument("--png", default=None)
    p.add_argument("--md", default=None)
    a = p.parse_args()
    w = a.work
    rows = {}

    def collect(key, paths):
        got = [figures(load(x)) for x in paths if os.path.exists(x)]
        if got:
            rows[key] = {k: agg([g[k] for g in got]) for k in got[0]} | {"n": len(got)}

    collect(("zero-shot", 0), [f"{w}/pre-{s}/eval-target.json" for s in a.seeds])
    for b in a.budgets:
        collect((label("1"), float(b)), [f"{w}/ft-{b}-{s}/eval.json" for s in a.seeds])
        collect(("scratch", float(b)), [f"{w}/scratch-{b}-{s}/eval.json" for s in a.seeds])
        for al in a.wise:
            collect((label(al), float(b)), [f"{w}/wise-{al}-{b}-{s}/eval.json" for s in a.seeds])
    synth = {}
    for key, paths in [("pretrained", [f"{w}/pre-{s}/eval-synth.json" for s in a.seeds])] + [
            (f"{label('1')}, {b} min", [f"{w}/ft-{b}-{s}/eval-synth.json" for s in a.seeds]) for b in a.budgets] + [
            (f"{label(al)}, {b} min", [f"{w}/wise-{al}-{b}-{s}/eval-synth.json" for s in a.seeds])
            for al in a.wise for b in a.budgets]:
        got = [figures(load(x)) for x in paths if os.path.exists(x)]
        if got:
            synth[key] = {k: agg([g[k] for g in got]) for k in got[0]} | {"n": len(got)}
    base = {}
    for name, f in (("target", "baselines-target.json"), ("synth", "baselines-synth.json")):
        if os.path.exists(f"{w}/{f}"):
            reps = load(f"{w}/{f}")
            base[name] = {r["name"]: r["overall"]["mae_deg"] for r in reps}
    out = []
    out.append("| run | target minutes | seeds | azimuth MAE | near/far | presence, all clips | presence, empty clips | presence, person clips |")
    out.append("|---|---|---|---|---|---|---|---|")
    for (kind, b), r in sorted(rows.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        out.append(f"| {kind} | {b:g} | {r['n']} | {fmt(r['mae'])} | {fmt(r['nf'], True)} | "
                   f"{fmt(r['pa'], True)} | {fmt(r['pe'], True)} | {fmt(r['pp'], True)} |")
    for name, v in base.get("target", {}).items():
        if v is not None:
            out.append(f"| {name} | – | – | {v:.1f}° | – | – | – | – |")
    out.append("")
    out.append("sneak's own held-out rooms (synth-60 … synth-63):")
    out.append("")
    out.append("| run | seeds | azimuth MAE | near/far | presence, all clips | presence, empty clips | presence, person clips |")
    out.append("|---|---|---|---|---|---|---|")
    for k, r in synth.items():
        out.append(f"| {k} | {r['n']} | {fmt(r['mae'])} | {fmt(r['nf'], True)} | {fmt(r['pa'], True)} | "
                   f"{fmt(r['pe'], True)} | {fmt(r['pp'], True)} |")
    for name, v in base.get("synth", {}).items():
        if v is not None:
            out.append(f"| {name} | – | {v:.1f}° | – | – | – | – |")
    text = "\n".join(out)
    print(text)
    if a.md:
        with open(a.md, "w") as f:
            f.write(text + "\n")
    if a.png:
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
        tuned = label(DEFAULT_ALPHA) if DEFAULT_ALPHA in a.wise + ["1"] else label("1")
        for kind, colour in ((tuned, "tab:blue"), ("scratch", "tab:orange")):
            pts = sorted((b, r["mae"]) for (k, b), r in rows.items() if k == kind)
            if ("zero-shot", 0) in rows and kind == tuned:
                pts = [(0.5, rows[("zero-shot", 0)]["mae"])] + pts
            if pts:
                xs = [x for x, _ in pts]
                ax.errorbar(xs, [m for _, (m, _, _) in pts],
                            yerr=[[m - lo for _, (m, lo, _) in pts], [hi - m for _, (m, _, hi) in pts]],
                            marker="o", capsize=3, color=colour,
                            label="pretrained on sneak + fine-tuned" if kind == tuned else "target only (scratch)")
        for (name, v), style in zip(base.get("target", {}).items(), ("--", ":", "-.", (0, (1, 3)))):
            if v is not None and not name.lower().startswith("uniform"):
                ax.axhline(v, ls=style, color="grey", lw=1)
                ax.text(0.55, v, name, fontsize=7, va="bottom" if "GCC" not in name else "top", ha="left", color="dimgrey")
        ax.set_xscale("log", base=2)
        ax.set_xticks([0.5] + [float(b) for b in a.budgets])
        ax.set_xticklabels(["0 (zero-shot)"] + a.budgets)
        ax.set_xlabel("minutes of target person audio trained on")
        ax.set_ylabel("azimuth MAE on held-out target rooms (°)")
        ax.set_title("Sim-to-real: pretrained on sneak vs trained on the target alone", fontsize=9)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.png)


if __name__ == "__main__":
    main()
