#!/usr/bin/env bash
# make lint: clang-tidy, with the checks of .clang-tidy, over every source file under src/, compiled as
# BUILD's compile_commands.json says. Prints each finding once (a header's findings are reported by
# every file that includes it), then a count per file and per check. Exit 0 when there is none, 1 when
# there are findings, 69 when clang-tidy is missing, 66 when BUILD has not been configured.
# Usage: scripts/lint.sh [BUILD]        (JOBS=N to run N clang-tidy at once; CLANG_TIDY=path)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
jobs=${JOBS:-$(nproc)}
tidy=${CLANG_TIDY:-clang-tidy}
command -v "$tidy" >/dev/null || { echo "lint: $tidy not found (scripts/install-deps.sh lint installs it)" >&2; exit 69; }
[ -f "$build/compile_commands.json" ] || { echo "lint: no $build/compile_commands.json (configure first: make build)" >&2; exit 66; }

root=$(pwd)
mapfile -t files < <(grep -o '"file": "[^"]*"' "$build/compile_commands.json" | sed 's/^"file": "//; s/"$//' |
  grep "^$root/src/" | sort -u)
[ ${#files[@]} -gt 0 ] || { echo "lint: no file under src/ in $build/compile_commands.json" >&2; exit 66; }

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "lint: clang-tidy on ${#files[@]} files, $jobs at a time"
# GCC's warning flags that clang does not know are not findings
printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} sh -c \
  '"$1" -p "$2" --quiet --extra-arg=-Wno-unknown-warning-option "$3" > "$4/$(echo "$3" | tr / _).log" 2>&1 || true' \
  sh "$tidy" "$build" {} "$out"

# One line per finding: "path:line:col: warning: text [check]", made relative to the repository
cat "$out"/*.log | grep -E '^/[^ ]+:[0-9]+:[0-9]+: (warning|error):' | sed "s|^$root/||" | sort -u > "$out/findings" || true
if [ ! -s "$out/findings" ]; then
  echo "lint: no findings"
  exit 0
fi
# Each finding with the lines clang-tidy printed under it (source line, caret, notes)
for log in "$out"/*.log; do sed "s|^$root/||" "$log"; done | awk '
  /^[^ ]+:[0-9]+:[0-9]+: (warning|error):/ { keep = !seen[$0]++ }
  /^[0-9]+ warnings? (and [0-9]+ errors? )?generated/ { next }
  /^Suppressed [0-9]+ warnings/ || /^Use -header-filter/ { next }
  keep'
echo
echo "lint: $(wc -l < "$out/findings") findings, per file:"
cut -d: -f1 "$out/findings" | sort | uniq -c | sort -rn
echo "per check:"
grep -o '\[[a-z0-9.,-]*\]$' "$out/findings" | sort | uniq -c | sort -rn
exit 1
