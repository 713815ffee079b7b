#!/usr/bin/env bash
# Noise at equal samples per pixel, not a timing (the renders are deterministic: any machine gives the
# same numbers): relMSE (mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)) against a
# 2048-spp reference, and fireflies (pixels where a channel is brighter than five times the reference's
# plus 0.5), for each sampler at 4, 16 and 64 spp, on the benchmark turntable (scenes/bench/spheres.yaml,
# frame 1) and the showcase (scenes/showcase.yaml, frame 24), at 320x180 and 2 threads. The references
# (seed 99, zsobol) are rendered once into OUTDIR and reused; EXTRA options (e.g. --clamp-indirect 10)
# go to the test renders only. Each figure is the mean over the seeds in SEEDS (default 1 to 8): one
# frame's relMSE is dominated by its few fireflies, so it varies from seed to seed by a factor of ten.
# Usage: bench/sampler_relmse.sh [OUTDIR] [SAMPLERS] [SPPS] [EXTRA...]
#        (defaults: output/sampler-relmse "independent zsobol" "4 16 64")
#        SCENES="NAME:SCENE:FRAME ..." measures those instead (each NAME gets its own reference).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/sampler-relmse} samplers=${2:-independent zsobol} spps=${3:-4 16 64}
shift $(($# < 3 ? $# : 3))
extra=("$@")
keyray=${KEYRAY:-build/keyray}
mkdir -p "$out"
relmse() {  # TEST REFERENCE
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.4g", ($3 + $4 + $5) / 3; done = 1 }'
}
fireflies() {  # TEST REFERENCE: 1 where any channel exceeds 5 ref + 0.5, summed over the pixels
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --mulc 5 --addc 0.5 --sub --mulc 1e30 --clamp:min=0:max=1 --chsum --clamp:max=1 --printstats |
    awk '/Stats Avg:/ && !done { printf "%.0f", $3 * 320 * 180; done = 1 }'
}
render() {  # SCENE FRAME SPP OUT [OPTIONS...]
  local scene=$1 frame=$2 spp=$3 file=$4
  shift 4
  "$keyray" render "$scene" --frames "$frame" --resolution 320x180 --spp "$spp" --threads 2 -o "${file%.exr}_#.exr" --overwrite --quiet "$@"
  mv "${file%.exr}_$frame.exr" "$file"
}
seeds=${SEEDS:-1 2 3 4 5 6 7 8}
printf "%-10s %-12s %5s %10s %9s   (mean over seeds %s)\n" scene sampler spp relMSE fireflies "$seeds"
for entry in ${SCENES:-spheres:scenes/bench/spheres.yaml:1 showcase:scenes/showcase.yaml:24}; do
  IFS=: read -r name scene frame <<<"$entry"
  reference=$out/${name}_reference_2048.exr
  [ -f "$reference" ] || render "$scene" "$frame" 2048 "$reference" --seed 99 --sampler zsobol
  for sampler in $samplers; do
    for spp in $spps; do
      values=()
      for seed in $seeds; do
        test=$out/${name}_${sampler}_${spp}_$seed.exr
        render "$scene" "$frame" "$spp" "$test" --sampler "$sampler" --seed "$seed" "${extra[@]}"
        values+=("$(relmse "$test" "$reference") $(fireflies "$test" "$reference")")
      done
      printf '%s\n' "${values[@]}" | awk -v n="$name" -v s="$sampler" -v p="$spp" \
        '{ r += $1; f += $2; k++ } END { printf "%-10s %-12s %5s %10.4g %9.1f\n", n, s, p, r / k, f / k }'
    done
  done
done
