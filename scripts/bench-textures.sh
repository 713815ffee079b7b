#!/usr/bin/env bash
# The textured helmet frame (docs/PERFORMANCE.md, "Textures"): frame 13 of scenes/helmet.yaml at
# 640x360, 16 spp, textured and with --no-textures, ROUNDS times interleaved, with peak memory. With a
# second build folder, each round runs it too (the same frame before and after a change, one after the
# other on the same machine). Run it on a quiet machine: it reports timings.
# Usage: scripts/bench-textures.sh [BUILD_DIR] [ROUNDS] [OTHER_BUILD_DIR]
set -euo pipefail
build=${1:-build} rounds=${2:-3} other=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
uptime
for ((r = 1; r <= rounds; ++r)); do
  for dir in "$build" $other; do
    for mode in textured untextured; do
      flag=()
      [ $mode = untextured ] && flag=(--no-textures)
      /usr/bin/time -f "round $r $dir $mode: %e s wall, %U s user, %M KB peak" \
        "$dir/keyray" render scenes/helmet.yaml --frames 13 --resolution 640x360 --spp 16 --overwrite --quiet --stats "${flag[@]}" \
        -o "$work/$mode/frame_####.png" 2>&1 | grep -E '^round|^13,'
    done
  done
done
