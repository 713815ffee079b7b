#!/usr/bin/env bash
# The corpus of bad inputs: every CASE.expect under tests/bad/ names a keyray command line, the exit
# code it must end with and its exact standard error. Inputs too big or too odd to keep in git
# (100 MB files, 10,000-deep nesting, symlinks, unreadable folders) are made by setup.sh. Each case also
# has a time limit: a case that hangs or takes too long fails like one with the wrong message.
#
# Usage: tests/bad/run.sh KEYRAY SOURCE_DIR WORK_DIR [CASE...]
#   CASE.expect:  # comment lines
#                 args: validate scene/frames-int-max.yaml     (words; run from WORK_DIR/bad)
#                 exit: 65
#                 stderr: scene/frames-int-max.yaml:2:...      (one line each; none: stderr is empty)
#                 stdout-has: FAIL: compare/truncated.png: ...  (a line standard output must contain)
#                 timeout: 10                                  (seconds; default 10, x5 under the sanitizers)
#                 needs: non-root                              (as root: run as nobody, permissions do not apply to root)
#                 needs: no-sanitizers                         (skipped under the sanitizers: an address-space limit)
#                 env: KEYRAY_CONFINE=confine/jail             (variables for this case)
set -u
keyray=$(realpath "$1") source=$2 work=$3
shift 3
chmod -R u+rwX "$work" 2>/dev/null  # the unreadable folders of an earlier run
rm -rf "$work"
mkdir -p "$work"
cp -r "$source" "$work/bad"
bash "$source/setup.sh" "$work" || { echo "run.sh: setup.sh failed" >&2; exit 1; }
cd "$work/bad"

scale=1
[ -n "${ASAN_OPTIONS:-}${UBSAN_OPTIONS:-}" ] && scale=5
if [ $# -gt 0 ]; then cases=("$@"); else mapfile -t cases < <(find . -name '*.expect' | sed 's|^\./||; s|\.expect$||' | sort); fi

failed=0 passed=0 skipped=0
for case in "${cases[@]}"; do
  file=$case.expect
  args=$(sed -n 's/^args: //p' "$file")
  want_exit=$(sed -n 's/^exit: //p' "$file")
  want_err=$(sed -n 's/^stderr: //p' "$file")
  limit=$(sed -n 's/^timeout: //p' "$file")
  vars=$(sed -n 's/^env: //p' "$file")
  limit=$(( ${limit:-10} * scale ))
  if grep -q '^needs: no-sanitizers' "$file" && [ "$scale" -gt 1 ]; then
    echo "SKIP $case (not under the sanitizers)"
    skipped=$((skipped + 1))
    continue
  fi
  # Permissions do not apply to root: such a case runs as nobody (setpriv), or is skipped
  as=()
  if grep -q '^needs: non-root' "$file" && [ "$(id -u)" -eq 0 ]; then
    if command -v setpriv >/dev/null; then
      as=(setpriv --reuid=65534 --regid=65534 --clear-groups)
    else
      echo "SKIP $case (permissions do not apply to root, and there is no setpriv)"
      skipped=$((skipped + 1))
      continue
    fi
  fi
  # shellcheck disable=SC2086  # the words of vars and args are separate arguments
  env $vars timeout --kill-after=5 "$limit" "${as[@]}" "$keyray" $args >"$work/stdout" 2>"$work/stderr" </dev/null
  got_exit=$?
  # Absolute paths in messages (the --confine folder) are written relative to the corpus folder
  got_err=$(sed "s|$(pwd -P)/|./|g" "$work/stderr")
  missing_out=$(sed -n 's/^stdout-has: //p' "$file" | while IFS= read -r line; do grep -qF -- "$line" "$work/stdout" || echo "$line"; done)
  if [ "$got_exit" = 124 ] || [ "$got_exit" = 137 ]; then
    echo "FAIL $case: no answer within $limit s"
    failed=$((failed + 1))
  elif [ -n "$missing_out" ]; then
    echo "FAIL $case: keyray $args"
    echo "  standard output lacks: $missing_out"
    failed=$((failed + 1))
  elif [ "$got_exit" != "$want_exit" ] || [ "$got_err" != "$want_err" ]; then
    echo "FAIL $case: keyray $args"
    echo "  exit   $got_exit (expected $want_exit)"
    diff <(printf '%s\n' "$want_err") <(printf '%s\n' "$got_err") | sed 's/^/  /' | head -20
    failed=$((failed + 1))
  else
    echo "ok   $case"
    passed=$((passed + 1))
  fi
done
echo "bad inputs: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
