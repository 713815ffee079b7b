#!/usr/bin/env bash
# The map environment's orientation against Blender's: the same equirectangular map (scenes/hdri/
# sunset.exr, sun low on one side) seen from the origin looking along +X, +Z, -X and -Z (keyray's axes)
# in Cycles (tests/render/blender_envmap.py: Environment Texture, default mapping) and in keyray. Each
# keyray view must match Cycles' same view (mean absolute difference under 5 % of the image's mean) and
# be at least 10 times closer to it than to any other view. Exits 77 (CTest: skipped) without blender
# on PATH. About 5 s.
# Usage: blender_envmap.sh KEYRAY MAP OUTDIR
set -euo pipefail
keyray=$1 map=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
source "$here/blender_common.sh"
rm -rf "$out"
mkdir -p "$out"
width=96 height=48 fov=60 spp=16
blender -b --factory-startup -noaudio --python "$here/blender_envmap.py" -- \
  "$out" "$map" $width $height $fov $spp >"$out/blender.log" 2>&1 || { cat "$out/blender.log"; exit 1; }

declare -A look=([px]="1, 0, 0" [pz]="0, 0, 1" [nx]="-1, 0, 0" [nz]="0, 0, -1")
views=(px pz nx nz)
for v in "${views[@]}"; do
  cat >"$out/$v.yaml" <<YAML
keyray: 1
render: {resolution: [$width, $height], frames: [1, 1], spp: $spp, filter: box}
camera: {position: [0, 0, 0], look_at: [${look[$v]}], fov: $fov}
environment: {type: map, file: $map}
objects: []
YAML
  "$keyray" render "$out/$v.yaml" -o "$out/keyray_${v}_#.exr" --overwrite --quiet
done

meanError() { { oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --diff 2>&1 || true; } | awk '/Mean error/ && !found { print $4; found = 1 }'; }
meanValue() { oiiotool "$1" --ch R,G,B --printstats | awk '/Stats Avg:/ && !found { print ($3 + $4 + $5) / 3; found = 1 }'; }
failed=0
for v in "${views[@]}"; do
  same=$(meanError "$out/keyray_${v}_1.exr" "$out/cycles_$v.exr")
  mean=$(meanValue "$out/cycles_$v.exr")
  nearestOther=1e30
  for w in "${views[@]}"; do
    [ "$w" = "$v" ] && continue
    e=$(meanError "$out/keyray_${v}_1.exr" "$out/cycles_$w.exr")
    nearestOther=$(awk -v a="$e" -v b="$nearestOther" 'BEGIN { print (a < b ? a : b) }')
  done
  if awk -v s="$same" -v m="$mean" -v o="$nearestOther" 'BEGIN { exit !(s < 0.05 * m && s * 10 < o) }'; then
    status=ok
  else
    status=FAIL
    failed=1
  fi
  printf '%-3s keyray vs Cycles: mean |difference| %s (image mean %s), nearest other view %s  %s\n' "$v" "$same" "$mean" "$nearestOther" "$status"
done
exit $failed
