#!/usr/bin/env bash
# Adaptive sampling at equal mean samples per pixel, not a timing: for each noise threshold, the frame
# rendered with `--noise-threshold T` under a ceiling of CEILING spp (its mean spp from --stats), and
# the same frame with every pixel at that mean (rounded), both against the 2048-spp reference of
# bench/sampler_relmse.sh (run that first: it renders the references into OUTDIR). 320x180, zsobol.
# Usage: bench/adaptive_relmse.sh [OUTDIR] [CEILING] [THRESHOLDS] [SCENES]
#        (defaults: output/sampler-relmse 256 "0.1 0.05 0.02" "spheres showcase")
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/sampler-relmse} ceiling=${2:-256} thresholds=${3:-0.1 0.05 0.02} scenes=${4:-spheres showcase}
keyray=${KEYRAY:-build/keyray}
relmse() {  # TEST REFERENCE
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.4g", ($3 + $4 + $5) / 3; done = 1 }'
}
printf "%-10s %9s %9s %16s %16s\n" scene threshold mean_spp "relMSE adaptive" "relMSE uniform"
for name in $scenes; do
  case $name in
    spheres) scene=scenes/bench/spheres.yaml frame=1 ;;
    showcase) scene=scenes/showcase.yaml frame=24 ;;
    *) echo "adaptive_relmse: unknown scene '$name'" >&2; exit 64 ;;
  esac
  reference=$out/${name}_reference_2048.exr
  [ -f "$reference" ] || { echo "adaptive_relmse: no $reference (run bench/sampler_relmse.sh first)" >&2; exit 66; }
  for t in $thresholds; do
    common=(--frames "$frame" --resolution 320x180 --threads 2 --overwrite --quiet)
    mean=$("$keyray" render "$scene" "${common[@]}" --spp "$ceiling" --noise-threshold "$t" --stats -o "$out/${name}_adaptive_$t"_#.exr |
      awk -F, '$1 == "total" { print $NF }')
    spp=$(awk -v m="$mean" 'BEGIN { printf "%d", m + 0.5 }')
    "$keyray" render "$scene" "${common[@]}" --spp "$spp" -o "$out/${name}_uniform_$t"_#.exr
    printf "%-10s %9s %9.1f %16s %16s\n" "$name" "$t" "$mean" "$(relmse "$out/${name}_adaptive_${t}_$frame.exr" "$reference")" \
      "$(relmse "$out/${name}_uniform_${t}_$frame.exr" "$reference")"
  done
done
