#!/usr/bin/env bash
# Regenerates the figures of docs/img/ that the docs embed, from nothing but this checkout:
#   inspect.png            sneak-gen inspect of the default preset       (docs/realism.md)
#   curves.png             RUN/curves.png of a short sneak-train run on it (docs/train.md)
#   compare.png, .md       sneak-train compare of three short runs and the classical baselines
#                          on its held-out room synth-03                 (docs/train.md)
# scene.png is `sneak-gen plot`'s (command in docs/scenes.md).
#
# Usage: docs/img/regenerate.sh [WORK_DIR]
# WORK_DIR (default: a temporary folder, removed at the end) receives the 1.1-GB dataset and the
# run folders. Measured 2026-12-16 on 2 cores shared with a build, once built: 9 min 52 s in all
# (7 min of CPU): 14 s to generate, 1.5–3.5 min per run (4 epochs of `small`), seconds for the
# rest. The dataset is the same bytes everywhere (its manifest's dataset_sha256), so inspect.png
# is too; two runs here gave the same metrics, other machines may differ in the last digits.
set -euo pipefail
cd "$(dirname "$0")/../.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}"
cargo build --release -p sneak-gen -p sneak-train
bin="$CARGO_TARGET_DIR/release"
if [ $# -ge 1 ]; then
    work="$1"
    mkdir -p "$work"
else
    work="$(mktemp -d)"
    trap 'rm -rf "$work"' EXIT
fi
data="$work/data"
if [ ! -f "$data/manifest.json" ]; then
    "$bin/sneak-gen" generate --out "$data" --quiet
fi
"$bin/sneak-gen" inspect "$data" --png docs/img/inspect.png

runs=()
for spec in "small-ipd-seed1 logmag-ipd 1" "small-ipd-seed2 logmag-ipd 2" "small-paper-seed1 paper 1"; do
    read -r name features seed <<< "$spec"
    rm -rf "$work/runs/$name"
    "$bin/sneak-train" pretrain --data "$data" --test-room synth-03 --model small \
        --features "$features" --seed "$seed" --epochs 4 --batch 16 --lr 1e-3 --grad-clip 1.0 \
        --out "$work/runs/$name" --quiet
    runs+=("$work/runs/$name")
done
cp "$work/runs/small-ipd-seed1/curves.png" docs/img/curves.png
"$bin/sneak-train" compare "${runs[@]}" --baselines "$data" --out docs/img/compare.png
ls -l docs/img/*.png
