#!/usr/bin/env bash
# Runs keyray's libFuzzer targets (built by -DKEYRAY_FUZZ=ON, see docs/testing.md "Fuzzing") one after
# the other, each for SECONDS on one core, from a corpus kept in BUILD/corpus/TARGET and seeded from
# tests/bad/ and the project's own scenes and models. A crash, leak, sanitizer report, timeout or
# memory blow-up stops that target; its input is left in BUILD/findings/TARGET/ and the script exits 1.
#
# Usage: [FUZZ_PARALLEL=N] scripts/fuzz.sh BUILD SECONDS [TARGET...]     (default: every target, one at a time)
#   make test-fuzz                                   45 s per target, one per core (CI)
#   scripts/fuzz.sh build-fuzz 600 fuzz_scene        a long run of one target
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/fuzz.sh BUILD SECONDS [TARGET...]}
seconds=${2:?usage: scripts/fuzz.sh BUILD SECONDS [TARGET...]}
shift 2
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scene fuzz_obj fuzz_bpt fuzz_gltf fuzz_assimp fuzz_frames fuzz_compare)

# Seeds of a target: the inputs of tests/bad/ of its kind, and the project's own files of that kind
seeds() {
  case "$1" in
    fuzz_scene) ls tests/bad/*/*.yaml scenes/*.yaml scenes/bench/*.yaml tests/render/golden/*/scene.yaml ;;
    fuzz_obj) ls tests/bad/obj/*.obj tests/scene/data/*.obj ;;
    fuzz_bpt) ls tests/bad/bpt/*.bpt tests/scene/data/*.bpt scenes/teapot.bpt ;;
    fuzz_gltf) ls tests/bad/gltf/*.gltf fuzz/seeds/*.gltf ;;
    fuzz_assimp) ls tests/bad/assimp/*.{fbx,dae,ply,stl} fuzz/seeds/*.{fbx,dae,ply,stl} ;;
    fuzz_frames) ls fuzz/seeds/*.frames ;;
    fuzz_compare) ls fuzz/seeds/*.compare ;;
  esac 2>/dev/null || true
}

# Sanitizer findings end the run with a report; leaks are findings too
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:strict_string_checks=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Assimp's own leaks when it refuses a file are not keyray's (cmake/lsan-assimp.supp)
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/cmake/lsan-assimp.supp:print_suppressions=0}
# One target's run; returns 1 on a finding
run_target() {
  local target=$1
  local program=$build/fuzz/$target corpus=$build/corpus/$target findings=$build/findings/$target
  local log=$build/fuzz-$target.log
  mkdir -p "$corpus" "$findings"
  mapfile -t seedFiles < <(seeds "$target")
  [ ${#seedFiles[@]} -eq 0 ] || cp -n "${seedFiles[@]}" "$corpus/" 2>/dev/null || true
  echo "fuzz.sh: $target for $seconds s (log $log)"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: memory growing without bound is a finding
  if "$program" "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$findings/" >"$log" 2>&1; then
    echo "fuzz.sh: $target: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') executions, no finding"
  else
    echo "fuzz.sh: $target found a problem: see $log and $findings/" >&2
    tail -30 "$log" >&2
    return 1
  fi
}

for target in "${targets[@]}"; do
  [ -x "$build/fuzz/$target" ] || { echo "fuzz.sh: $build/fuzz/$target is not built (cmake --build $build --target fuzz_targets)" >&2; exit 2; }
done
# FUZZ_PARALLEL targets at a time (make test-fuzz: one per core), each process on one core (-jobs=1)
parallel=${FUZZ_PARALLEL:-1}
status=0 running=0
for target in "${targets[@]}"; do
  if [ "$running" -ge "$parallel" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
  run_target "$target" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
