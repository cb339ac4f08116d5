#!/usr/bin/env bash
# The sim-to-real study of docs/sim2real.md: pretrain the transfer recipe on sneak's rooms,
# fine-tune on a target domain sneak did not make (tools/target-domain) at several budgets of
# target audio, beside the same recipe trained on the target alone and the classical baselines.
#
#   tools/sim2real/study.sh WORK            # everything (≈ 1.5 h on 2 cores)
#   SEEDS="1" BUDGETS="1 16" tools/sim2real/study.sh WORK   # a pilot
#
# Needs: release binaries (cargo build --release -p sneak-gen -p sneak-train --features
# sneak-train/generate is not needed), tools/target-domain/.venv (its README). Every step
# skips what WORK already holds, so a stopped study continues where it was.
set -euo pipefail
W=${1:?usage: study.sh WORK}
root="$(cd "$(dirname "$0")/../.." && pwd)"
T=${T:-${CARGO_TARGET_DIR:-$root/target}/release/sneak-train}
G=${G:-${CARGO_TARGET_DIR:-$root/target}/release/sneak-gen}
PY=${PY:-$root/tools/target-domain/.venv/bin/python}
SEEDS=${SEEDS:-"1 2 3"}
BUDGETS=${BUDGETS:-"1 4 16"}      # minutes of target person audio to train on (4 rooms)
RECIPE=$root/train/configs/transfer.toml
LAYOUT=$root/scenes/layouts/stretch4.toml
HELD="tgt-04 tgt-05"
SYNTH_HELD="synth-60 synth-61 synth-62 synth-63"
mkdir -p "$W"
q="--no-epoch-eval --quiet"

# 1. sneak's pretraining rooms, and the target domain (4 training rooms x 4 min, 2 held out x 2 min;
#    written without meta/layout.json, as a recorded dataset).
[ -f "$W/pre-data/manifest.json" ] || $G generate --preset pretrain --out "$W/pre-data" -q
if [ ! -f "$W/target/data.csv" ]; then
  [ -d "$root/tools/target-domain/samples" ] || "$root/tools/target-domain/fetch_footsteps.sh"
  $PY "$root/tools/target-domain/make_target.py" generate --out "$W/target" --rooms 6 \
      --minutes 4 --test-rooms 2 --test-minutes 2 --seed 1
fi
for b in $BUDGETS; do
  per_room=$(python3 -c "print($b / 4)")
  [ -f "$W/target-$b/data.csv" ] || $PY "$root/tools/target-domain/make_target.py" subset \
      --data "$W/target" --minutes "$per_room" --out "$W/target-$b"
done

# 2. Classical baselines on the held-out target rooms and on sneak's held-out rooms.
[ -f "$W/baselines-target.json" ] || $T baselines --data "$W/target" --test-room $HELD \
    --layout "$LAYOUT" --subsample 1 --json "$W/baselines-target.json" > "$W/baselines-target.md"
[ -f "$W/baselines-synth.json" ] || $T baselines --data "$W/pre-data" --test-room $SYNTH_HELD \
    --subsample 1 --json "$W/baselines-synth.json" > "$W/baselines-synth.md"

for s in $SEEDS; do
  # 3. Pretrain (the recipe), evaluated on sneak's held-out rooms and zero-shot on the target.
  [ -f "$W/pre-$s/summary.json" ] || $T pretrain --config "$RECIPE" --data "$W/pre-data" \
      --test-room $SYNTH_HELD --seed "$s" $q --out "$W/pre-$s"
  [ -f "$W/pre-$s/eval-target.json" ] || $T eval --run "$W/pre-$s" --data "$W/target" \
      --test-room $HELD --json "$W/pre-$s/eval-target.json" > /dev/null
  for b in $BUDGETS; do
    # 4. Fine-tune (its defaults) and the recipe from scratch, on the same target minutes.
    [ -f "$W/ft-$b-$s/summary.json" ] || $T finetune --init "$W/pre-$s" --data "$W/target-$b" \
        --test-room $HELD --seed "$s" $q --out "$W/ft-$b-$s" ${FT_FLAGS:-}
    [ -f "$W/scratch-$b-$s/summary.json" ] || $T pretrain --config "$RECIPE" \
        --data "$W/target-$b" --layout "$LAYOUT" --test-room $HELD --seed "$s" $q \
        --out "$W/scratch-$b-$s"
    # The fine-tuned model on sneak's own held-out rooms (what it kept).
    [ -f "$W/ft-$b-$s/eval-synth.json" ] || $T eval --run "$W/ft-$b-$s" --data "$W/pre-data" \
        --test-room $SYNTH_HELD --json "$W/ft-$b-$s/eval-synth.json" > /dev/null
  done
done
$PY "$root/tools/sim2real/report.py" "$W" --seeds $SEEDS --budgets $BUDGETS
