#!/usr/bin/env bash
# What a sun with an angle costs, for a quiet machine (do not run beside other work): the flythrough's
# frames 70 and 100 (scenes/flythrough.yaml, its sun at 0 degrees, the delta light, and at the scene's
# 0.526) at 640x360, 16 spp, 2 threads, the render seconds of --stats, best of 3. The disc's cone
# sampling, and the test of every ray that leaves the scene against it, against the delta light.
# About 1 minute on 2 cores.
# Usage: scripts/bench-sun-angle.sh [OUTDIR] [KEYRAY]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/sun-angle-timing} keyray=${2:-build/keyray}
mkdir -p "$out"
seconds() {  # SCENE FRAME: the best render seconds of three
  for _ in 1 2 3; do
    "$keyray" render "$1" --frames "$2" --resolution 640x360 --spp 16 --threads 2 --overwrite --quiet --stats -o "$out/timing_#.exr" |
      awk -F, '$1 == "total" { print $4 }'
  done | sort -g | head -1
}
delta=$out/flythrough-angle-0.yaml
grep -v '^    angle:' scenes/flythrough.yaml >"$delta"
for frame in 70 100; do
  zero=$(seconds "$delta" "$frame")
  disc=$(seconds scenes/flythrough.yaml "$frame")
  printf "frame %s: angle 0 %.3f s, angle 0.526 %.3f s (ratio %.3f)\n" "$frame" "$zero" "$disc" "$(echo "$disc / $zero" | bc -l)"
done
