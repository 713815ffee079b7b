#!/usr/bin/env bash
# Timings of the samplers and of adaptive sampling, for a quiet machine (do not run beside other work):
# the benchmark turntable (scenes/bench/spheres.yaml, 640x360, 16 spp, 4 frames, 2 threads) with each
# sampler, then the showcase's frame 24 at 320x180 with a 256-spp ceiling and noise thresholds 0.1 and
# 0.05, and without adaptive sampling at 64 spp; each line gives the render seconds and mean spp from
# --stats (the total row). About 3 minutes on the 2-core VM.
# Usage: scripts/bench-sampler.sh [KEYRAY]
set -euo pipefail
cd "$(dirname "$0")/.."
keyray=${1:-build/keyray}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
row() {  # LABEL ARGS...: render seconds and mean spp of the total row
  local label=$1
  shift
  "$keyray" render "$@" --threads 2 --overwrite --quiet --stats -o "$out/f_####.exr" |
    awk -F, -v l="$label" '$1 == "total" { printf "%-40s render %8.3f s   mean spp %7.1f\n", l, $4, $NF }'
}
for sampler in independent zsobol; do row "turntable, $sampler" scenes/bench/spheres.yaml --sampler "$sampler"; done
row "showcase, 64 spp" scenes/showcase.yaml --frames 24 --resolution 320x180 --spp 64
for t in 0.1 0.05; do row "showcase, ceiling 256, threshold $t" scenes/showcase.yaml --frames 24 --resolution 320x180 --spp 256 --noise-threshold "$t"; done
