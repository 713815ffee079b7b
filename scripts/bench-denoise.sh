#!/usr/bin/env bash
# The denoiser's cost per frame (a timing: run it on a quiet machine). Renders the benchmark turntable's
# frames 1-4 (scenes/bench/spheres.yaml, 16 spp, with --aovs) once at each size, untimed, then times
# `keyray denoise --stats` over them, each frame alone (--window 0) and with its neighbours (--window 1),
# with 1 thread and with every core; prints keyray's own per-frame milliseconds (reading and writing the
# EXRs are not in them) and the mean per frame.
# Usage: scripts/bench-denoise.sh [SIZE ...]     (default 640x360 1280x720)
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=("$@")
[ ${#sizes[@]} -eq 0 ] && sizes=(640x360 1280x720)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
make -s build >/dev/null
echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "| size | window | threads | ms per frame (frames 1-4) | mean |"
echo "|---|---|---:|---|---:|"
for size in "${sizes[@]}"; do
  build/keyray render scenes/bench/spheres.yaml --resolution "$size" --spp 16 --aovs -o "$work/f_$size-#.exr" --quiet --overwrite
  for window in 0 1; do
    for threads in 1 "$(nproc)"; do
      # TBB takes its thread count from the affinity mask: taskset pins the one-thread run
      cpus=0-$((threads - 1))
      ms=$(taskset -c "$cpus" build/keyray denoise "$work/f_$size-#.exr" -o "$work/d_#.exr" --window "$window" --stats --quiet | tail -n +2 | cut -d, -f3)
      echo "| $size | $window | $threads | $(echo $ms | tr ' ' ' ') | $(echo "$ms" | awk '{ s += $1 } END { printf "%.0f", s / NR }') |"
    done
  done
done
