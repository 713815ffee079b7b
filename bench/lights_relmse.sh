#!/usr/bin/env bash
# Light selection at equal samples per pixel, not a timing (the renders are deterministic: any machine
# gives the same numbers): relMSE (mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)) of
# scenes/many-lights.yaml (500 lights) at 320x180 against a reference of REFSPP (default 1024) spp
# rendered once with the tree (seed 99) into OUTDIR, for each light sampler at each spp, the mean over
# the seeds in SEEDS (default 1 to 4). Niced: it can run beside other work. SCENE, FRAME and
# REFSAMPLER (default tree) change the scene, its frame and the reference's light sampler.
# Usage: bench/lights_relmse.sh [OUTDIR] [SAMPLERS] [SPPS] [REFSPP]
#        (defaults: output/lights-relmse "tree uniform" "4 16 64" 1024)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/lights-relmse} samplers=${2:-tree uniform} spps=${3:-4 16 64} refspp=${4:-1024}
keyray=${KEYRAY:-build/keyray}
scene=${SCENE:-scenes/many-lights.yaml} frame=${FRAME:-1}
mkdir -p "$out"
relmse() {  # TEST REFERENCE
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.4g", ($3 + $4 + $5) / 3; done = 1 }'
}
render() {  # SPP OUT [OPTIONS...]
  local spp=$1 file=$2
  shift 2
  nice -n 5 "$keyray" render "$scene" --frames "$frame" --resolution 320x180 --spp "$spp" -o "${file%.exr}_#.exr" --overwrite --quiet "$@"
  mv "${file%.exr}_$frame.exr" "$file"
}
reference=$out/reference_$refspp.exr
[ -f "$reference" ] || render "$refspp" "$reference" --seed 99 --light-sampler "${REFSAMPLER:-tree}"
seeds=${SEEDS:-1 2 3 4}
printf "%-10s %5s %10s   (mean over seeds %s)\n" sampler spp relMSE "$seeds"
for sampler in $samplers; do
  for spp in $spps; do
    values=()
    for seed in $seeds; do
      test=$out/${sampler}_${spp}_$seed.exr
      render "$spp" "$test" --light-sampler "$sampler" --seed "$seed"
      values+=("$(relmse "$test" "$reference")")
    done
    printf '%s\n' "${values[@]}" | awk -v s="$sampler" -v p="$spp" '{ r += $1; k++ } END { printf "%-10s %5s %10.4g\n", s, p, r / k }'
  done
done
