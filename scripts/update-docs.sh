#!/usr/bin/env bash
# Rewrites the generated blocks of docs/scene-format.md (the kinds' reference tables, between the lines
# "<!-- BEGIN generated: keyray help kinds FAMILY -->" and "<!-- END generated -->") from the kinds'
# parameter lists, after a kind or a parameter changed. The test Reference.DocsBlocksAreTheGeneratedText
# fails until this has been run.
# Usage: scripts/update-docs.sh [BUILD_DIR]      (default: build, configured with cmake)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/CMakeCache.txt" ] || { echo "update-docs: '$build' is not a configured build folder (cmake -S . -B $build)" >&2; exit 64; }
cmake --build "$build" --target keyray_reference -j 2 >/dev/null
tool=$build/keyray_reference
docs=docs/scene-format.md
out=$(mktemp "$docs.XXXXXX")
trap 'rm -f "$out"' EXIT
# Copy the file, replacing what is between each BEGIN line and the next END line by the tool's output
awk -v tool="$tool" '
  inside && $0 == "<!-- END generated -->" { inside = 0 }
  inside { next }
  { print }
  /^<!-- BEGIN generated: keyray help kinds [a-z]+ -->$/ {
    family = $0
    sub(/^<!-- BEGIN generated: keyray help kinds /, "", family)
    sub(/ -->$/, "", family)
    command = "\"" tool "\" " family
    while ((status = (command | getline line)) > 0) print line
    if (status < 0 || close(command) != 0) { failed = 1; print "update-docs: " command " failed" > "/dev/stderr"; exit }
    inside = 1
    blocks++
  }
  END {
    if (failed) exit 70
    if (inside) { print "update-docs: a BEGIN marker has no END marker" > "/dev/stderr"; exit 65 }
    if (blocks == 0) { print "update-docs: no generated blocks found" > "/dev/stderr"; exit 65 }
  }' "$docs" > "$out"
if cmp -s "$out" "$docs"; then
  echo "update-docs: $docs is up to date"
else
  cat "$out" > "$docs"
  echo "update-docs: rewrote the generated blocks of $docs"
fi
