#!/usr/bin/env bash
# What importance-sampling a map environment gains, at equal samples per pixel: relMSE (mean over pixels
# and channels of (x - ref)^2 / (ref^2 + 0.01)) against a converged reference, for the map sampled by
# its luminance (`sampling: importance`, the default) and uniformly over the sphere (`sampling:
# uniform`), both with MIS against the BSDFs. The scene: three spheres on a diffuse floor under
# scenes/hdri/sunset.exr (a small, very bright sun just above the horizon: 6520 in red); VARIANT
# `diffuse` makes all three diffuse, `glossy` the middle one rough metal. Not a timing: any machine gives
# the same numbers (the renders are deterministic).
# Usage: bench/envmap_relmse.sh [VARIANT] [SPP] [REFERENCE_SPP] [OUTDIR]
#        (defaults: diffuse 16 2048 build/envmap-relmse-VARIANT)
set -euo pipefail
cd "$(dirname "$0")/.."
variant=${1:-diffuse} spp=${2:-16} refspp=${3:-2048}
out=${4:-build/envmap-relmse-$variant}
case $variant in
  diffuse) middle="{type: diffuse, color: [0.9, 0.7, 0.5]}" ;;
  glossy) middle="{type: metal, color: [0.9, 0.7, 0.5], roughness: 0.35}" ;;
  *) echo "envmap_relmse: VARIANT is diffuse or glossy, not '$variant'" >&2; exit 64 ;;
esac
mkdir -p "$out"
map=$PWD/scenes/hdri/sunset.exr
scene() {  # SAMPLING SPP SEED
  cat <<YAML
keyray: 1
render: {resolution: [96, 54], frames: [1, 1], spp: $2, max_bounces: 4, seed: $3}
camera: {position: [0, 1.3, -4.5], look_at: [0, 0.45, 0], fov: 40}
environment: {type: map, file: $map, sampling: $1}
objects:
  - {shape: {type: sphere, radius: 0.45}, position: [-1, 0.45, 0], material: {type: diffuse, color: [0.8, 0.8, 0.8]}}
  - {shape: {type: sphere, radius: 0.45}, position: [0, 0.45, 0.4], material: $middle}
  - {shape: {type: sphere, radius: 0.45}, position: [1, 0.45, 0], material: {type: diffuse, color: [0.3, 0.5, 0.8]}}
  - {shape: {type: plane, size: 12}, material: {type: diffuse, color: [0.5, 0.5, 0.5]}}
YAML
}
relmse() {  # TEST REFERENCE: the mean of the three channels' means of (x - ref)^2 / (ref^2 + 0.01)
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.6g\n", ($3 + $4 + $5) / 3; done = 1 }'
}
if [ ! -f "$out/reference_$refspp.exr" ]; then
  scene importance "$refspp" 99 >"$out/reference.yaml"
  build/keyray render "$out/reference.yaml" -o "$out/reference_${refspp}_#.exr" --overwrite --quiet
  mv "$out/reference_${refspp}_1.exr" "$out/reference_$refspp.exr"
fi
declare -A result
for sampling in importance uniform; do
  scene "$sampling" "$spp" 1 >"$out/$sampling.yaml"
  build/keyray render "$out/$sampling.yaml" -o "$out/${sampling}_#.exr" --overwrite --quiet
  result[$sampling]=$(relmse "$out/${sampling}_1.exr" "$out/reference_$refspp.exr")
  echo "$sampling sampling, $spp spp: relMSE ${result[$sampling]}"
done
awk -v u="${result[uniform]}" -v i="${result[importance]}" 'BEGIN { printf "importance sampling lowers relMSE by a factor of %.1f\n", u / i }'
