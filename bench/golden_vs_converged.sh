#!/usr/bin/env bash
# The golden references against converged renders, not a timing: each case's frames rendered at
# SPP samples (default 1024, seed 99) into OUTDIR/CASE, then the references of the working tree
# (the zsobol sampler's) and those of REV (default HEAD: before they were regenerated) compared with
# them by `keyray compare` at the golden suite's thresholds. A sampler that is unbiased leaves its
# references as close to the converged frames as the earlier sampler's were (mean and RMS error).
# Usage: bench/golden_vs_converged.sh [OUTDIR] [SPP] [REV] [CASE ...]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-output/golden-converged} spp=${2:-1024} rev=${3:-HEAD}
shift $(($# < 3 ? $# : 3))
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=($(ls tests/render/golden))
keyray=${KEYRAY:-build/keyray}
printf "%-16s %-6s %10s %10s %8s %s\n" case refs mean rms psnr "pixels over 0.004"
for case in "${cases[@]}"; do
  dir=tests/render/golden/$case
  ext=png extra=()
  [ "$case" = exr ] && ext=exr extra=(--aovs)
  mkdir -p "$out/$case/old"
  [ -f "$out/$case/.done-$spp" ] || {
    "$keyray" render "$dir/scene.yaml" -o "$out/$case/converged_####.$ext" --spp "$spp" --seed 99 --embree-isa sse4.2 --overwrite --quiet "${extra[@]}"
    touch "$out/$case/.done-$spp"
  }
  for f in $(git ls-tree --name-only "$rev" "$dir/" | grep "reference_"); do git show "$rev:$f" >"$out/$case/old/$(basename "$f")"; done
  for which in old new; do
    refs=$dir/reference_####.$ext
    [ "$which" = old ] && refs=$out/$case/old/reference_####.$ext
    # A noisy frame fails against a converged one: the verdict is not the point, the errors are
    { "$keyray" compare "$refs" "$out/$case/converged_####.$ext" --fail 0.004 --failpercent 0.02 --hardfail 0.05 || true; } |
      awk -v c="$case" -v w="$which" '$1 ~ /^[0-9]+$/ { m += $2; r += $3; p += $4; n++; o = o " " $9 }
        END { printf "%-16s %-6s %10.3e %10.3e %8.1f%s\n", c, w, m / n, r / n, p / n, o }'
  done
done
