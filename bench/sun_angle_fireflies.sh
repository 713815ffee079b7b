#!/usr/bin/env bash
# The flythrough's sun with an angle, at equal samples per pixel, not a timing (the renders are
# deterministic: any machine gives the same numbers). For each sun angle in ANGLES (degrees; 0 is the
# delta light), scenes/flythrough.yaml with its sun's `angle` set to it is rendered at 320x180, SPP
# samples (default 16), frames FRAMES (default "70 100"), seeds SEEDS (default 1 to 4), and each frame
# is measured by
#   - local outliers: pixels where a channel is over 5 x its 3x3 median + 0.5 (needs no reference);
#   - relMSE (mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)) against a reference of
#     REFSPP spp (default 1024; seed 99) of the same variant, rendered once into OUTDIR (REFSPP=0: none).
# EXTRA options (e.g. --filter-glossy 0.3) go to the test renders only. Niced: it can run beside other
# work. KEYRAY picks the binary (an older one: ANGLES=0 only).
# Usage: bench/sun_angle_fireflies.sh [OUTDIR] [ANGLES] [SPP] [EXTRA...]
#        (defaults: output/sun-angle "0 0.526 2 5" 16)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/sun-angle} angles=${2:-0 0.526 2 5} spp=${3:-16}
shift $(($# < 3 ? $# : 3))
extra=("$@")
frames=${FRAMES:-70 100} seeds=${SEEDS:-1 2 3 4} refspp=${REFSPP:-1024}
keyray=${KEYRAY:-build/keyray}
mkdir -p "$out"
relmse() {  # TEST REFERENCE
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.4g", ($3 + $4 + $5) / 3; done = 1 }'
}
outliers() {  # TEST: 1 where any channel exceeds 5 x its 3x3 median + 0.5, summed over the pixels
  oiiotool "$1" --ch R,G,B --dup --median 3x3 --mulc 5 --addc 0.5 --sub --mulc 1e30 --clamp:min=0:max=1 --chsum --clamp:max=1 --printstats |
    awk '/Stats Avg:/ && !done { printf "%.0f", $3 * 320 * 180; done = 1 }'
}
variant() {  # ANGLE: the flythrough with its sun's angle set (0: no angle line, which any keyray reads)
  local file=$out/flythrough-angle-$1.yaml
  awk -v a="$1" '/^    angle:/ { next } { print } /^    type: directional$/ && a != "0" { print "    angle: " a }' scenes/flythrough.yaml >"$file"
  echo "$file"
}
render() {  # SCENE FRAME SPP OUT [OPTIONS...]
  local scene=$1 frame=$2 samples=$3 file=$4
  shift 4
  nice -n 5 "$keyray" render "$scene" --frames "$frame" --resolution 320x180 --spp "$samples" -o "${file%.exr}_#.exr" --overwrite --quiet "$@"
  mv "${file%.exr}_$frame.exr" "$file"
}
printf "%-7s %5s %9s %-16s %10s   (%s spp, seeds %s; reference %s spp)\n" angle frame outliers "(per seed)" relMSE "$spp" "$seeds" "$refspp"
for angle in $angles; do
  scene=$(variant "$angle")
  for frame in $frames; do
    reference=$out/reference_${angle}_${frame}_$refspp.exr
    [ "$refspp" = 0 ] || [ -f "$reference" ] || render "$scene" "$frame" "$refspp" "$reference" --seed 99
    counts=() errors=()
    for seed in $seeds; do
      test=$out/test_${angle}_${frame}_${spp}_$seed.exr
      render "$scene" "$frame" "$spp" "$test" --seed "$seed" "${extra[@]}"
      counts+=("$(outliers "$test")")
      [ "$refspp" = 0 ] || errors+=("$(relmse "$test" "$reference")")
    done
    mean=$(printf '%s\n' "${counts[@]}" | awk '{ s += $1; k++ } END { printf "%.1f", s / k }')
    error=-
    [ "$refspp" = 0 ] || error=$(printf '%s\n' "${errors[@]}" | awk '{ s += $1; k++ } END { printf "%.4g", s / k }')
    printf "%-7s %5s %9s %-16s %10s\n" "$angle" "$frame" "$mean" "(${counts[*]})" "$error"
  done
done
