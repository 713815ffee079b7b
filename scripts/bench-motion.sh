#!/usr/bin/env bash
# What motion blur costs: renders frames 10-12 of scenes/motion-blur.yaml (640 x 360, 16 spp) without motion
# blur (--shutter 0), with the scene's shutter 0.5 and motion_steps auto, and with motion_steps 2, 4, 8,
# 16 and 32 for every moving object; prints per case the mean render time per frame (keyray --stats'
# render_s), the scene update (evaluation + transforms, update_ms) and the memory Embree holds after the
# update (embree_mib, from rtcSetDeviceMemoryMonitorFunction: every BVH and buffer), and the most motion
# steps an object got. A timing: run it on a quiet machine. About 2 minutes on 2 cores.
# Usage: scripts/bench-motion.sh [OUTDIR] [extra keyray render options]     (default: build/bench-motion)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/bench-motion}
shift || true
mkdir -p "$out"
scene=scenes/motion-blur.yaml
run() {  # NAME SCENE [OPTIONS...]
  local name=$1 file=$2
  shift 2
  build/keyray render "$file" -o "$out/$name/frame_####.png" --frames 10-12 --resolution 640x360 --spp 16 --overwrite --quiet --stats "$@" \
    >"$out/$name.csv"
  awk -F, -v name="$name" '$1 ~ /^[0-9]+$/ { n++; r += $4; u += $2; m += $10; s = ($12 > s ? $12 : s) }
    END { printf "%-14s %8.3f s %10.1f ms %10.1f MiB %6d\n", name, r / n, u / n, m / n, s }' "$out/$name.csv"
}
printf "%-14s %10s %13s %14s %6s\n" case "render/frame" "update/frame" "Embree memory" steps
run off "$scene" --shutter 0 "$@"
run auto "$scene" "$@"
for steps in 2 4 8 16 32; do
  sed "s/motion_steps: auto /motion_steps: $steps    /" "$scene" >"$out/steps-$steps.yaml"
  run "steps-$steps" "$out/steps-$steps.yaml" "$@"
done
