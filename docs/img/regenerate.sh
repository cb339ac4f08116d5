#!/usr/bin/env bash
# Regenerates the figures of docs/img/ that the docs embed, from nothing but this checkout:
#   inspect.png            sneak-gen inspect of the default preset       (docs/realism.md)
#   curves.png             RUN/curves.png of a short transfer-recipe run on it (docs/train.md)
#   compare.png, .md       sneak-train compare of three such runs (seeds 1-3) and the classical baselines
#                          on its held-out room synth-03                 (docs/train.md)
#   scene.png              sneak-gen plot of seed 1's scene             (README, docs/scenes.md)
# Measured once, from studies too long for this script (each doc gives its commands):
#   sim2real.png           tools/sim2real/study.sh WORK, then report.py WORK --png   (docs/sim2real.md, ≈ 1.5 h)
#   transfer-rooms.png     the room-count study's runs, then the room_curve example   (docs/transfer.md)
#   ablation-recipe.png    sneak-train ablate --layouts front2,stretch4 …            (docs/ablation.md)
#
# Usage: docs/img/regenerate.sh [WORK_DIR]
# WORK_DIR (default: a temporary folder, removed at the end) receives the 1.1-GB dataset and the
# run folders. Measured 2026-12-16 on 2 cores shared with other work, once built: 1 min 53 s in all (3 min of CPU):
# ~15 s to generate, about a minute per run (10 epochs of the transfer recipe), seconds for the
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
"$bin/sneak-gen" plot --seed 1 --style normal --duration-s 30 --robot dynamic --out docs/img/scene.png

runs=()
# Three runs of the transfer recipe (train/configs/transfer.toml), training seeds 1-3.
for seed in 1 2 3; do
    name="transfer-seed$seed"
    rm -rf "$work/runs/$name"
    "$bin/sneak-train" pretrain --config train/configs/transfer.toml --data "$data" \
        --test-room synth-03 --seed "$seed" --epochs 10 --out "$work/runs/$name" --quiet
    runs+=("$work/runs/$name")
done
cp "$work/runs/transfer-seed1/curves.png" docs/img/curves.png
"$bin/sneak-train" compare "${runs[@]}" --baselines "$data" --out docs/img/compare.png
ls -l docs/img/*.png
