#!/usr/bin/env bash
# Blender Cycles light units against keyray's: the conversion table of docs/rendering.md ("Light units
# for Blender users"), checked by rendering. A white diffuse plane (albedo 0.8) seen straight down from
# 1 m is lit by one light 2 m above its centre, pointing down: a point light, a spot (on its axis), a sun
# and a 1 m x 1 m area light, in Cycles (tests/render/blender_units.py) and in keyray with the converted
# value; the centre 4 x 4 pixels' radiance must agree within 3 %. Exits 77 (CTest: skipped) without
# blender on PATH. About 5 s.
# Usage: blender_units.sh KEYRAY OUTDIR
set -euo pipefail
keyray=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
source "$here/blender_common.sh"
rm -rf "$out"
mkdir -p "$out"
size=32 spp=32
power=2000        # W: the point, spot and area lights in Cycles
sun=3             # W/m^2: the sun's strength in Cycles
area=1            # m: the area light's side
pi=3.14159265358979

blender -b --factory-startup -noaudio --python "$here/blender_units.py" -- \
  "$out" $size $spp $power $sun $area >"$out/blender.log" 2>&1 || { cat "$out/blender.log"; exit 1; }

# The conversions of docs/rendering.md
point_I=$(awk -v p=$power -v pi=$pi 'BEGIN { printf "%.9g", p / (4 * pi) }')              # W/sr
area_L=$(awk -v p=$power -v a=$area 'BEGIN { printf "%.9g", p / (4 * a * a) }')            # W/(m^2 sr)
declare -A light=(
  [point]="{name: l, type: point, position: [0, 2, 0], intensity: $point_I}"
  [spot]="{name: l, type: spot, position: [0, 2, 0], direction: [0, -1, 0], angle: 30, blend: 0, intensity: $point_I}"
  [sun]="{name: l, type: directional, direction: [0, -1, 0], intensity: $sun}"
  [area]="{name: l, type: quad, position: [0, 2, 0], direction: [0, -1, 0], size: [$area, $area], intensity: $area_L}"
)

centre() {  # the mean of the first channel over the centre 4 x 4 pixels
  oiiotool "$1" --cut 4x4+$((size / 2 - 2))+$((size / 2 - 2)) --printstats | awk '/Stats Avg:/ { print $3; exit }'
}

failed=0
for kind in point spot sun area; do
  cat >"$out/$kind.yaml" <<YAML
keyray: 1
render: {resolution: [$size, $size], frames: [1, 1], spp: $spp, max_bounces: 1, seed: 0}
camera: {position: [0, 1, 0], look_at: [0, 0, 0], up: [0, 0, -1], fov: 10}
environment: {color: [0, 0, 0]}
lights:
  - ${light[$kind]}
objects:
  - {name: plane, shape: {type: plane, size: 20}, material: {type: diffuse, color: [0.8, 0.8, 0.8]}}
YAML
  "$keyray" render "$out/$kind.yaml" -o "$out/keyray_${kind}_#.exr" --threads 1 --overwrite --quiet
  k=$(centre "$out/keyray_${kind}_1.exr")
  c=$(centre "$out/cycles_$kind.exr")
  if awk -v k="$k" -v c="$c" 'BEGIN { d = (k - c) / c; exit !(c > 0 && d < 0.03 && d > -0.03) }'; then
    status=ok
  else
    status=FAIL
    failed=$((failed + 1))
  fi
  awk -v n=$kind -v k="$k" -v c="$c" -v s=$status \
    'BEGIN { printf "%-5s keyray %.4f  cycles %.4f  (%+.2f %%)  %s\n", n, k, c, (c > 0 ? 100 * (k - c) / c : 0), s }'
done
[ $failed = 0 ] || { echo "FAIL: $failed of 4 light kinds differ by 3 % or more (see docs/rendering.md)"; exit 1; }
echo "all 4 light kinds agree with Cycles within 3 %"
