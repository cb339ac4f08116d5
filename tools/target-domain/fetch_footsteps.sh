#!/usr/bin/env bash
# Fetches the recorded footstep samples the target domain uses: Debian's `minetest-data`
# package (Minetest Game's sound files; footsteps recorded by freesound.org authors and released
# as CC0 1.0, CC BY 3.0 or CC BY-SA 3.0 — see samples/LICENSE.txt, copied from the package's
# mods/default/README.txt). Writes tools/target-domain/samples/*.ogg (ignored by git).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
out="$here/samples"
pkg=minetest-data
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
apt-get download "$pkg" >/dev/null 2>&1 || { apt-get update >/dev/null && apt-get download "$pkg"; }
dpkg-deb -x ./${pkg}_*.deb x
src=x/usr/share/games/minetest/games/minetest_game/mods/default
# The indoor floors: hard (concrete, tiles), wood, metal. Grass, snow, water etc. are outdoors.
for f in "$src"/sounds/default_{hard,wood,metal}_footstep.*ogg; do cp "$f" "$out/"; done
cp "$src/README.txt" "$out/LICENSE.txt"
dpkg-deb -f ./${pkg}_*.deb Package Version > "$out/VERSION.txt"
echo "wrote $(ls "$out"/*.ogg | wc -l) footstep samples to $out ($(tr '\n' ' ' < "$out/VERSION.txt"))"
