#!/usr/bin/env bash
# Regenerates the references of golden cases, after a person has looked at the difference report of
# the failing test (build/golden/CASE/report.html) and judged the change right.
# Usage: scripts/update-golden.sh [CASE ...]      (no CASE: all of tests/render/golden/)
set -euo pipefail
cd "$(dirname "$0")/.."
make -s build >/dev/null
cases=("$@")
[ ${#cases[@]} -eq 0 ] && cases=($(ls tests/render/golden))
for case in "${cases[@]}"; do
  dir=tests/render/golden/$case
  [ -f "$dir/scene.yaml" ] || { echo "update-golden: no case '$case'" >&2; exit 64; }
  ext=png extra=()
  [ "$case" = exr ] && ext=exr extra=(--aovs)
  rm -f "$dir"/reference_*."$ext"
  build/keyray render "$dir/scene.yaml" -o "$dir/reference_####.$ext" --embree-isa sse4.2 --overwrite --quiet "${extra[@]}"
  echo "update-golden: $case: $(ls "$dir"/reference_*."$ext" | wc -l) references"
done
