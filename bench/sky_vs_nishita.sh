#!/usr/bin/env bash
# keyray's sky (Preetham, turbidity 3) against Blender's Nishita sky (Sky Texture defaults) at the same
# sun elevations: the zenith radiance and the horizontal irradiance of sky and sun (a white diffuse
# plane seen from above: E / pi), in each renderer's own units, and their ratio. Not a timing.
# Usage: bench/sky_vs_nishita.sh [OUTDIR] [ELEVATIONS...]     (defaults: build/sky-nishita 60 30 15)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/sky-nishita}
shift || true
elevations=("$@")
[ ${#elevations[@]} -eq 0 ] && elevations=(60 30 15)
source tests/render/blender_common.sh
mkdir -p "$out"
mean() { oiiotool "$1" --ch R,G,B --printstats | awk '/Stats Avg:/ && !found { printf "%.4g %.4g %.4g", $3, $4, $5; found = 1 }'; }
lum() { awk -v r="$1" -v g="$2" -v b="$3" 'BEGIN { printf "%.4g", 0.2126 * r + 0.7152 * g + 0.0722 * b }'; }
printf '%-9s %-30s %-30s %-30s %-30s %s\n' elevation "keyray zenith (RGB)" "Nishita zenith (RGB)" "keyray E/pi (RGB)" "Nishita E/pi (RGB)" "E ratio keyray/Nishita"
for e in "${elevations[@]}"; do
  d=$out/$e
  mkdir -p "$d"
  blender -b --factory-startup -noaudio --python bench/sky_nishita.py -- "$d" "$e" 64 >"$d/blender.log" 2>&1 || { cat "$d/blender.log"; exit 1; }
  sun=$(awk -v e="$e" 'BEGIN { r = e * 3.14159265358979 / 180; printf "[%.6f, %.6f, 0]", cos(r), sin(r) }')
  for view in zenith plane; do
    if [ $view = zenith ]; then camera="{position: [0, 1, 0], look_at: [0, 2, 0], up: [0, 0, 1], fov: 5}" objects="[]"
    else camera="{position: [0, 1, 0], look_at: [0, 0, 0], up: [0, 0, 1], fov: 5}"
      objects="[{shape: {type: plane, size: 1000}, material: {type: diffuse, color: [1, 1, 1]}}]"; fi
    cat >"$d/keyray_$view.yaml" <<YAML
keyray: 1
render: {resolution: [16, 16], frames: [1, 1], spp: 256, max_bounces: 0}
camera: $camera
environment: {type: sky, turbidity: 3, sun_direction: $sun}
objects: $objects
YAML
    build/keyray render "$d/keyray_$view.yaml" -o "$d/keyray_${view}_#.exr" --overwrite --quiet
  done
  kz=$(mean "$d/keyray_zenith_1.exr") cz=$(mean "$d/cycles_zenith.exr") kp=$(mean "$d/keyray_plane_1.exr") cp=$(mean "$d/cycles_plane.exr")
  ratio=$(awk -v a="$(lum $kp)" -v b="$(lum $cp)" 'BEGIN { printf "%.3g", a / b }')
  printf '%-9s %-30s %-30s %-30s %-30s %s\n' "$e" "$kz" "$cz" "$kp" "$cp" "$ratio"
done
