#!/usr/bin/env bash
# Loading a large environment map: makes an 8192 x 4096 float RGB EXR (a noise pattern with a bright
# spot, by oiiotool; 400 MB on disk), then renders one 64 x 36 frame at 1 spp lit by it and reports the wall time and
# the peak resident memory (GNU time). Expected memory: the float RGB texels (12 bytes each: 384 MiB)
# plus about 16 MiB of distribution (2048 x 1024 cells) plus OpenImageIO's read buffers. A timing: run
# it on a quiet machine.
# Usage: bench/envmap_large.sh [OUTDIR]     (default: build/envmap-large)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/envmap-large}
mkdir -p "$out"
map=$out/large.exr
[ -f "$map" ] || oiiotool --pattern noise:type=uniform:min=0:max=1 8192x4096 3 --fill:color=500,400,300 64x64+4000+1000 -d float -o "$map"
cat >"$out/scene.yaml" <<YAML
keyray: 1
render: {resolution: [64, 36], frames: [1, 1], spp: 1}
camera: {position: [0, 1, -3], look_at: [0, 0.5, 0]}
environment: {type: map, file: large.exr}
objects: [{shape: {type: sphere, radius: 0.5}, position: [0, 0.5, 0]}, {shape: {type: plane, size: 10}}]
YAML
/usr/bin/time -f "wall %e s, peak resident %M KiB" build/keyray render "$out/scene.yaml" -o "$out/frame_#.png" --overwrite --quiet
