#!/usr/bin/env bash
# keyray's start-up (docs/PERFORMANCE.md, "Start-up"): `keyray --version` and `keyray validate` of a
# one-sphere scene, ROUNDS times, with wall and CPU time and peak memory, then the dynamic loader's own
# figures (libraries loaded, relocations, its share of the start-up). Run it on a quiet machine: it
# reports timings. Usage: scripts/bench-startup.sh [BUILD_DIR] [ROUNDS]
set -euo pipefail
build=${1:-build} rounds=${2:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'keyray: 1\nrender: {resolution: [8, 8], frames: [1, 1], spp: 1}\nobjects:\n  - {name: ball, shape: {type: sphere}}\n' >"$work/s.yaml"
uptime
for ((r = 1; r <= rounds; ++r)); do
  /usr/bin/time -f "round $r keyray --version: %e s wall, %U s user + %S s sys, %M KB peak" "$build/keyray" --version >/dev/null
  /usr/bin/time -f "round $r keyray validate: %e s wall, %U s user + %S s sys, %M KB peak" "$build/keyray" validate "$work/s.yaml" >/dev/null
done
echo "shared libraries loaded: $(ldd "$build/keyray" | wc -l)"
LD_DEBUG=statistics "$build/keyray" --version 2>&1 >/dev/null | grep -E 'total startup time|number of relocations:|relative relocations' | sed 's/^ *[0-9]*: *//'
