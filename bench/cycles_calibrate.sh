#!/usr/bin/env bash
# Calibration of bench/blender_cycles_showcase.py against keyray's scenes/showcase.yaml, by rendering (not
# a timing): each light alone (key, spot, panel, the emissive orb, the sky), in keyray and in Cycles, at
# frame 24, SPP samples per pixel, unbiased (no clamp, no glossy filter, no adaptive sampling), and the
# mean R, G, B of each image and their ratio keyray / Cycles, also of the images clamped at 2 (a few
# caustic fireflies of either move the plain means by several %); then everything on, with the relMSE of
# keyray's image against Cycles'. The light units are docs/rendering.md's ("Light units for Blender
# users"); a ratio far from 1 is a unit or geometry mismatch in the Cycles scene, a few % the
# approximations listed in blender_cycles_showcase.py.
# Usage: bench/cycles_calibrate.sh [OUTDIR] [SPP] [RES] [LIGHTS]
#        (defaults: output/cycles-calibrate 256 160x90 "key spot panel orb sky all")
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/cycles-calibrate} spp=${2:-256} res=${3:-160x90} lights=${4:-key spot panel orb sky all}
keyray=${KEYRAY:-build/keyray} blender=${BLENDER:-blender}
W=${res%x*} H=${res#*x} frame=24
mkdir -p "$out"
out=$(cd "$out" && pwd)
source bench/cycles_common.sh
read -r -a anim <<<"$(showcase_animation "$keyray" scenes/showcase.yaml $frame)"
ratio() { awk -v k="$1" -v c="$2" 'BEGIN { split(k, a); split(c, b); for (i = 1; i <= 3; i++) printf "%.3f ", (b[i] > 0 ? a[i] / b[i] : 0) }'; }
printf "%-6s %-26s %-26s %-20s %s\n" light "keyray mean R G B" "Cycles mean R G B" "keyray / Cycles" "the same, clamped at 2"
for light in $lights; do
  keep=$light
  [ "$light" = all ] && keep=key,spot,panel,orb,sky
  # keyray: the showcase with every other light off (its file is written next to the scene, whose
  # relative paths it keeps)
  python3 - scenes/showcase.yaml "scenes/.calibrate_$light.yaml" "$keep" <<'PY'
import sys, yaml
src, dst, keep = sys.argv[1], sys.argv[2], set(sys.argv[3].split(","))
s = yaml.safe_load(open(src))
s["lights"] = [l for l in s["lights"] if l["name"] in keep]
if "orb" not in keep:
    next(o for o in s["objects"] if o["name"] == "orb")["material"]["intensity"] = 0
if "sky" not in keep:
    s["environment"]["intensity"] = 0
yaml.safe_dump(s, open(dst, "w"))
PY
  "$keyray" render "scenes/.calibrate_$light.yaml" --frames $frame --resolution "$res" --spp "$spp" --seed 99 \
    --threads 2 -o "$out/keyray_${light}_#.exr" --overwrite --quiet
  rm -f "scenes/.calibrate_$light.yaml"
  "$blender" -b --factory-startup -noaudio --python bench/blender_cycles_showcase.py -- "$out/cycles_$light.exr" \
    "$spp" "$W" "$H" 2 99 0 0 0 0 "${anim[@]}" "$keep" >"$out/cycles_$light.log" 2>&1 || { tail "$out/cycles_$light.log"; exit 70; }
  k=$(means "$out/keyray_${light}_$frame.exr") c=$(means "$out/cycles_$light.exr")
  k2=$(means "$out/keyray_${light}_$frame.exr" 2) c2=$(means "$out/cycles_$light.exr" 2)
  printf "%-6s %-26s %-26s %-20s %s\n" "$light" "$k" "$c" "$(ratio "$k" "$c")" "$(ratio "$k2" "$c2")"
done
if [[ " $lights " == *" all "* ]]; then
  echo "relMSE of keyray's frame against Cycles' (all lights): $(relmse "$out/keyray_all_$frame.exr" "$out/cycles_all.exr")"
fi
