#!/usr/bin/env bash
# What motion blur costs: renders frames 10-12 of two scenes (640 x 360, 16 spp): scenes/motion-blur.yaml
# (8 shapes, 6 moving) and a generated crowd of 2,000 spinning, moving boxes over a floor (every instance
# moving: the top-level BVH's worst case); each without motion blur (--shutter 0), with shutter 0.5 and
# motion_steps auto, and with motion_steps 2, 4, 8, 16 and 32 for every moving object; prints per case the mean render time per frame (keyray --stats'
# render_s), the scene update (evaluation + transforms, update_ms) and the memory Embree holds after the
# update (embree_mib, from rtcSetDeviceMemoryMonitorFunction: every BVH and buffer), and the most motion
# steps an object got. A timing: run it on a quiet machine. About 4 minutes on 2 cores.
# Usage: scripts/bench-motion.sh [OUTDIR] [extra keyray render options]     (default: build/bench-motion)
# RES=WxH and SPP=N change the size and samples (Embree's memory does not depend on them)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/bench-motion}
shift || true
mkdir -p "$out"
scene=scenes/motion-blur.yaml
run() {  # NAME SCENE [OPTIONS...]
  local name=$1 file=$2
  shift 2
  build/keyray render "$file" -o "$out/$name/frame_####.png" --frames 10-12 --resolution "${RES:-640x360}" --spp "${SPP:-16}" --overwrite --quiet --stats "$@" \
    >"$out/$name.csv"
  awk -F, -v name="$name" '$1 ~ /^[0-9]+$/ { n++; r += $4; u += $2; m += $10; s = ($12 > s ? $12 : s) }
    END { printf "%-20s %8.3f s %10.1f ms %10.1f MiB %6d\n", name, r / n, u / n, m / n, s }' "$out/$name.csv"
}
# The crowd: 2,000 boxes on a 50 x 40 grid, each turning a quarter turn and moving 0.3 a frame
crowd=$out/crowd.yaml
{
  echo "keyray: 1"
  echo "render: {resolution: [640, 360], frames: [1, 24], spp: 16, max_bounces: 2, shutter: 0.5, motion_steps: auto }"
  echo "camera: {position: [0, 14, -30], look_at: [0, 0, 0], fov: 40}"
  echo "environment: {color: [0.3, 0.35, 0.4]}"
  echo "lights: [{type: directional, direction: [-1, -2, 1], intensity: 3}]"
  echo "objects:"
  echo "  - {name: floor, shape: {type: plane, size: 200}}"
  for ((i = 0; i < 2000; ++i)); do
    x=$((i % 50 - 25)) z=$((i / 50 - 20))
    echo "  - {name: b$i, shape: {type: box, size: 0.4}, position: {extrapolate: linear, keys: [[1, [$x, 0.3, $z]], [2, [$x.3, 0.3, $z]]]}, rotation: {extrapolate: linear, keys: [[1, [0, 0, 0]], [2, [0, 90, 0]]]}}"
  done
} >"$crowd"
printf "%-20s %10s %13s %14s %6s\n" case "render/frame" "update/frame" "Embree memory" steps
for name in motion-blur crowd; do
  file=$scene
  [ $name = crowd ] && file=$crowd
  run "$name-off" "$file" --shutter 0 "$@"
  run "$name-auto" "$file" "$@"
  for steps in 2 4 8 16 32; do
    sed "s/motion_steps: auto /motion_steps: $steps    /" "$file" >"$out/$name-steps-$steps.yaml"
    run "$name-steps-$steps" "$out/$name-steps-$steps.yaml" "$@"
  done
done
