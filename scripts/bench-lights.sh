#!/usr/bin/env bash
# Timings of light selection on scenes/many-lights.yaml (500 lights), for a quiet machine (do not run
# beside other work): 1) time per frame of the tree and of uniform selection at equal spp (320x180,
# 16 spp, 2 threads; the render seconds of --stats, best of 3); 2) relMSE at equal time: the tree at
# 16 spp against uniform at the spp that takes the tree's time, each the mean over 4 seeds against
# the 1024-spp reference of bench/lights_relmse.sh (rendered into OUTDIR when missing: about 5 minutes
# on 2 cores, once), and the equal-error efficiency 1 / (relMSE x seconds); 3) the tree's build per
# frame and its cost per choice (build/bench_light_tree). About 2 minutes with the reference in place.
# Usage: scripts/bench-lights.sh [OUTDIR] [KEYRAY]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/lights-relmse}
export KEYRAY=${2:-build/keyray}
scene=scenes/many-lights.yaml
seconds() {  # SAMPLER SPP: the best render seconds of three
  for _ in 1 2 3; do
    "$KEYRAY" render "$scene" --frames 1 --resolution 320x180 --spp "$2" --light-sampler "$1" --threads 2 --overwrite --quiet --stats \
      -o "$out/timing_#.exr" | awk -F, '$1 == "total" { print $4 }'
  done | sort -g | head -1
}
mkdir -p "$out"
bench=$(dirname "$KEYRAY")/bench_light_tree
[ -x "$bench" ] && "$bench" "$scene" 200
tree=$(seconds tree 16)
uniform=$(seconds uniform 16)
printf "time per frame at 16 spp: tree %.3f s, uniform %.3f s (tree / uniform %.2f)\n" "$tree" "$uniform" "$(echo "$tree / $uniform" | bc -l)"
equal=$(echo "$tree / $uniform * 16 + 0.5" | bc -l | cut -d. -f1)
echo "equal time: tree at 16 spp, uniform at $equal spp"
bench/lights_relmse.sh "$out" tree 16 | tail -1 | awk -v t="$tree" '{ printf "%s   %.3f s   efficiency %.4g\n", $0, t, 1 / ($3 * t) }'
bench/lights_relmse.sh "$out" uniform "$equal" | tail -1 | awk -v t="$tree" '{ printf "%s   %.3f s   efficiency %.4g\n", $0, t, 1 / ($3 * t) }'
