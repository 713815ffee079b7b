#!/usr/bin/env bash
# The per-frame update of a skinned character of 50,000 triangles (skinning in evaluate, the vertices
# written to Embree and its BVH refitted, the top level recommitted) as a share of the frame's render
# time at 640x360, 16 spp: docs/PERFORMANCE.md, "Skinned meshes". The character is a skinned cylinder
# (bench/skinned_cylinder.py: 6 joints, a swaying 2 s clip) under a sun, 24 frames.
# Usage: scripts/bench-skinning.sh [FRAMES]        (about 1 minute on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-24}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
make -s build >/dev/null
python3 bench/skinned_cylinder.py "$work/cylinder.gltf"
cat > "$work/scene.yaml" <<YAML
keyray: 1
render: {resolution: [640, 360], frames: [1, $frames], fps: 24, spp: 16, max_bounces: 4, seed: 0}
camera: {position: [0, 1.6, 6], look_at: [0, 1.5, 0], fov: 40}
environment: {type: constant, color: [0.3, 0.32, 0.35]}
lights:
  - {name: sun, type: directional, direction: [-1, -2, -1], intensity: 3}
objects:
  - {name: tentacle, gltf: {file: cylinder.gltf, loop: true}}
  - {name: floor, shape: {type: plane, size: [20, 20]}}
YAML
build/keyray render "$work/scene.yaml" -o "$work/out/f_####.png" --overwrite --quiet --stats > "$work/stats.csv"
# update_ms: evaluate (skinning) + instance updates + vertex writes and refit; commit_ms: the top level
awk -F, 'NR > 2 && $1 != "total" && $1 > 1 { u += $2 + $3; r += $4 * 1000; n++ }
         END { printf "skinned 50k triangles, %d frames (the first left out): update %.2f ms/frame, render %.0f ms/frame, update = %.2f %% of render\n", n, u / n, r / n, 100 * u / r }' "$work/stats.csv"
