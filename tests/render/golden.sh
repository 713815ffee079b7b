#!/usr/bin/env bash
# One golden-image test: renders tests/render/golden/CASE/scene.yaml and compares every frame with the
# case's references, at the thresholds below (the same locally and in CI). On failure the difference
# images and an HTML report are in OUTDIR/CASE/: look at them, then, if the change is meant,
# regenerate the references with scripts/update-golden.sh CASE.
# Usage: golden.sh KEYRAY CASE OUTDIR
set -euo pipefail
keyray=$1 case=$2 out=$3/$2
here=$(cd "$(dirname "$0")" && pwd)/golden/$case
ext=png
[ "$case" = exr ] && ext=exr
extra=()
[ "$case" = exr ] && extra=(--aovs)
rm -rf "$out"
# Embree's instruction set is pinned: AVX2 and AVX-512 kernels hit slightly different triangles at
# silhouettes; sse4.2 runs everywhere
"$keyray" render "$here/scene.yaml" -o "$out/frame_####.$ext" --embree-isa sse4.2 --overwrite --quiet "${extra[@]}"
# Renders are deterministic: on the same build the frames are bit-identical and any shading or spline
# change moves far more than 0.02 % of the pixels by more than one 8-bit step
# A case may name its own thresholds in a file `thresholds` (one line of compare options, with a
# comment saying why)
thresholds=(--fail 0.004 --failpercent 0.02 --hardfail 0.05)
[ -f "$here/thresholds" ] && read -r -a thresholds < <(grep -v '^#' "$here/thresholds")
"$keyray" compare "$out/frame_####.$ext" "$here/reference_####.$ext" \
  "${thresholds[@]}" --diff "$out/diff" --report "$out/report.html"
