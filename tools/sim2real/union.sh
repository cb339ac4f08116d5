#!/usr/bin/env bash
# Joins datasets in the Robot Kidnapper layout whose room names differ into one folder of links
# that sneak-train reads as one dataset: every clip folder and background recording linked,
# data.csv and empty/empty_aug.csv concatenated, the first dataset's meta/layout.json.
#
#   tools/sim2real/union.sh OUT DATA_A DATA_B ...
#
# Used by the sim-to-real study to pretrain on sneak's rooms in both noise domains (sneak's
# synthesised noise and the target's recordings: two `sneak-gen generate` runs, the second with
# another room_prefix). Refuses clip or recording names that two inputs share.
set -euo pipefail
out=${1:?usage: union.sh OUT DATA...}; shift
[ $# -ge 2 ] || { echo "union.sh: give at least two datasets" >&2; exit 2; }
[ ! -e "$out" ] || { echo "union.sh: $out exists" >&2; exit 1; }
tmp="$out.partial"; rm -rf "$tmp"; mkdir -p "$tmp/empty" "$tmp/meta"
first=1
for d in "$@"; do
  d=$(cd "$d" && pwd)
  [ -f "$d/data.csv" ] || { echo "union.sh: $d has no data.csv" >&2; exit 1; }
  if [ $first = 1 ]; then
    head -1 "$d/data.csv" > "$tmp/data.csv"
    head -1 "$d/empty/empty_aug.csv" > "$tmp/empty/empty_aug.csv"
    [ -f "$d/meta/layout.json" ] && cp "$d/meta/layout.json" "$tmp/meta/"
    first=0
  fi
  tail -n +2 "$d/data.csv" >> "$tmp/data.csv"
  tail -n +2 "$d/empty/empty_aug.csv" >> "$tmp/empty/empty_aug.csv"
  tail -n +2 "$d/data.csv" | cut -d, -f1 | while read -r clip; do
    [ ! -e "$tmp/$clip" ] || { echo "union.sh: clip $clip is in two datasets" >&2; exit 1; }
    ln -s "$d/$clip" "$tmp/$clip"
  done
  for w in "$d"/empty/*.wav; do
    [ ! -e "$tmp/empty/$(basename "$w")" ] || { echo "union.sh: $(basename "$w") twice" >&2; exit 1; }
    ln -s "$w" "$tmp/empty/"
  done
done
mv "$tmp" "$out"
