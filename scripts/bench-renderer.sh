#!/usr/bin/env bash
# The renderer's measurements of docs/PERFORMANCE.md, side by side in one run on this machine:
#   1. keyray's ray throughput (bench_rays) against the Embree ceiling (../shared/bench/embree_ceiling.cpp)
#   2. the benchmark turntable (scenes/bench/spheres.yaml): keyray against the minimal path tracer
#      (pt_budget.cpp) and Blender Cycles (blender_turntable.py, when blender is installed)
#   3. keyray's scaling from 1 to 2 threads on the turntable
#   4. the animation-update benchmark (bench_update)
# Usage: scripts/bench-renderer.sh [SHARED_BENCH_DIR]   (default ../shared/bench)
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${1:-../shared/bench}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
make -s build >/dev/null

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
if [ -d "$shared" ]; then
  g++ -O3 -march=native -std=c++17 "$shared/embree_ceiling.cpp" -o "$work/ceiling" -lembree3 -ltbb
  g++ -O3 -march=native -std=c++17 "$shared/pt_budget.cpp" -o "$work/pt_budget" -lembree3 -ltbb
fi

echo "== 1. ray throughput, 1280x720, 2 threads"
build/bench_rays 1280 720 0 8
[ -x "$work/ceiling" ] && "$work/ceiling" 1280 720 0 8

echo "== 2. benchmark turntable, 640x360, 16 spp, 2 bounces, 4 frames"
frames() { build/keyray render scenes/bench/spheres.yaml -o "$work/$1/f_####.png" --overwrite --quiet --stats "${@:2}" | tail -1; }
line=$(frames keyray)
echo "keyray: $(echo "$line" | awk -F, '{printf "%.3f s/frame render, %.1f Mrays/s", $4/4, $8}')"
if [ -x "$work/pt_budget" ]; then (cd "$work" && ./pt_budget points && ./pt_budget mesh); fi
if command -v blender >/dev/null && [ -f "$shared/blender_turntable.py" ]; then
  blender -b --factory-startup -noaudio --python "$shared/blender_turntable.py" -- "$work/blender" 4 640 360 16 2>/dev/null | grep PEER
fi

echo "== 3. scaling, the turntable with 1 and 2 threads"
one=$(frames t1 --threads 1 | cut -d, -f4)
two=$(frames t2 --threads 2 | cut -d, -f4)
echo "1 thread: ${one} s, 2 threads: ${two} s, speed-up $(echo "$one $two" | awk '{printf "%.2f", $1/$2}')x"

echo "== 4. animation update, 1000 objects sharing one 20k-triangle mesh"
build/bench_update 1000 48
