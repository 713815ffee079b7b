#!/usr/bin/env bash
# keyray's farm path on a real Slurm (make test-slurm; .ci/run runs it after the other suites): a
# one-node cluster started here (scripts/slurm-local.sh: installs slurm-wlm and munge when missing,
# needs root), then
#   1. a scene as a job array of chunks plus the dependent encode job (deploy/slurm/submit.sh): every
#      frame exists once, its pixels equal a single-machine render, the video has every frame, and
#      the cleanup job (afternotok) never runs;
#   2. a task cancelled with scancel mid-frame leaves no partial or temporary file, the cleanup job
#      lists the frames left and the encode job is cancelled; requeued, the task completes the set,
#      equal to a single-machine render;
#   3. SIGUSR1 (what --signal=USR1@120 sends before a time limit) makes the task finish its frame and
#      requeue itself, and the requeued task completes the set;
#   4. a task with a bad scene fails at once with exit 65 and is not retried.
# Everything it starts is stopped by process id on exit, also on failure, timeout or Ctrl-C; every
# wait is bounded. Fails loudly (exit 1) when Slurm cannot start.
#   scripts/test-slurm.sh [BUILD_DIR]      (default build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
export KEYRAY=$build/keyray
[ -x "$KEYRAY" ] || { echo "test-slurm: no keyray binary at $KEYRAY (build it first: make binary)" >&2; exit 1; }
work=$(mktemp -d /tmp/keyray-slurm.XXXXXX)
chmod 755 "$work"  # munged, run as the munge user, reaches its folder inside
# shellcheck source=scripts/slurm-local.sh
source "$root/scripts/slurm-local.sh"

failures=0
fail() { echo "test-slurm: FAIL: $*" >&2; failures=$((failures + 1)); }
ok() { echo "test-slurm: ok: $*"; }

finish() {
    local code=$?
    slurm_stop
    local left=""
    for pidfile in "$work/slurm/slurmd.pid" "$work/slurm/slurmctld.pid" "$work/slurm/munge/munged.pid"; do
        [ -f "$pidfile" ] && kill -0 "$(cat "$pidfile")" 2> /dev/null && left="$left $pidfile"
    done
    [ -n "$left" ] && { echo "test-slurm: FAIL: still running:$left" >&2; code=1; }
    if [ "$code" = 0 ] && [ "$failures" = 0 ]; then
        rm -rf "$work"
        echo "test-slurm: passed"
    else
        echo "test-slurm: FAILED ($failures checks); logs in $work (slurm/*.log, *.log)" >&2
        [ "$code" = 0 ] && code=1
    fi
    exit "$code"
}
trap finish EXIT
trap 'exit 124' INT TERM

slurm_start "$work/slurm" || { echo "test-slurm: FAIL: Slurm did not start on this machine" >&2; exit 1; }
ok "one-node Slurm up ($(sinfo -h -N -o '%N %c CPUs %m MB'))"
cd "$work"

# The value of FIELD in `scontrol show job JOB` (JobState, ExitCode, Restarts, ...)
field() { scontrol show job "$1" -o 2> /dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -1; }
# Waits (at most $3 seconds) until job $1 is in one of the states $2 (a regex); a job that ends in
# another state fails at once
wait_state() {
    local deadline=$((SECONDS + $3)) state
    while [ $SECONDS -lt $deadline ]; do
        state=$(field "$1" JobState)
        [[ "$state" =~ ^($2)$ ]] && return 0
        [[ "$state" =~ ^(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE)$ ]] && break
        sleep 0.5
    done
    fail "job $1 is $state after $(($3 - deadline + SECONDS)) s, not $2"
    return 1
}
# No keyray temporary file (.NAME.tmpPID-hHOST-RANDOM.EXT) in folder $1
no_temporaries() {
    local found
    found=$(find "$1" -maxdepth 1 -name '.*' -type f)
    [ -z "$found" ] || { fail "temporary files left in $1: $found"; return 1; }
}
# The frames of folder $1 equal, pixel for pixel, those of folder $2
same_frames() { "$KEYRAY" compare "$1" "$2" --fail 0 --failpercent 0 --hardfail 0 > "$work/compare.txt" 2>&1 || { fail "$1 differs from $2: $(tail -3 "$work/compare.txt")"; return 1; }; }

scene() {  # $1: file, $2: frames, $3: resolution, $4: spp
    cat > "$1" <<YAML
keyray: 1
render: {resolution: [$3], frames: [1, $2], fps: 24, spp: $4, max_bounces: 2, seed: 3}
camera: {position: [0, 1.2, -4], look_at: [0, 0.4, 0], fov: 45}
environment: {type: gradient, top: [0.5, 0.6, 0.8], bottom: [0.1, 0.1, 0.1]}
lights: [{type: point, position: [2, 4, -2], intensity: 25}]
objects:
  - {name: ball, shape: {type: sphere, radius: 0.4}, material: {color: [0.8, 0.3, 0.2]},
     position: {keys: [[1, [-1, 0.4, 0]], [$2, [1, 0.4, 0]]]}}
  - {name: floor, shape: {type: plane, size: 10}}
YAML
}

# --- 1. An array of chunks and the dependent encode job ---
scene quick.yaml 12 "64, 36" 8
read -r array encode cleanup < <("$root/deploy/slurm/submit.sh" quick.yaml "$work/quick/f_####.png" "$work/quick.mp4" 3)
wait_state "$encode" COMPLETED 120 || true
"$KEYRAY" render quick.yaml -o "$work/quick-ref/f_####.png" --quiet
for k in 0 1 2 3; do
    [ "$(field "${array}_$k" JobState)" = COMPLETED ] && [ "$(field "${array}_$k" ExitCode)" = 0:0 ] ||
        fail "array task $k: $(field "${array}_$k" JobState) $(field "${array}_$k" ExitCode)"
done
expected=$(printf 'f_%04d.png\n' $(seq 1 12))
[ "$(ls -A quick)" = "$expected" ] && ok "4 chunks of 3: every frame once, nothing else" || fail "frames: $(ls -A quick | tr '\n' ' ')"
same_frames quick quick-ref && ok "the chunks' frames equal a single-machine render"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 quick.mp4 2> /dev/null || echo none)
[ "$frames" = 12 ] && ok "the encode job (afterok) made a video of all 12 frames" || fail "the video has $frames frames, not 12"
[ "$(field "$cleanup" JobState)" = CANCELLED ] && ok "the cleanup job (afternotok) did not run" || fail "cleanup job: $(field "$cleanup" JobState)"

# --- 2. scancel in the middle of a frame, then requeue ---
scene slow.yaml 4 "320, 180" 48
"$KEYRAY" render slow.yaml -o "$work/slow-ref/f_####.png" --quiet
submit_slow() {  # $1: output folder; prints the array job id
    KEYRAY_SCENE=slow.yaml KEYRAY_OUTPUT="$work/$1/f_####.png" KEYRAY_CHUNK_SIZE=4 KEYRAY_ARGS="" \
        sbatch --parsable --export=ALL --array=0 "$root/deploy/slurm/render-array.sbatch"
}
# Waits (at most 60 s) until the log of task $1 shows frame $2 finished
wait_frame() {
    local deadline=$((SECONDS + 60))
    until grep -q "^frame $2: " "keyray-render-$1.log" 2> /dev/null; do
        [ $SECONDS -lt $deadline ] || { fail "task $1 did not finish frame $2 in 60 s"; return 1; }
        sleep 0.1
    done
}
# Submitted as a whole job (submit.sh), so that the failed chunk also runs the cleanup job and
# cancels the encode job
read -r job encode cleanup < <("$root/deploy/slurm/submit.sh" slow.yaml "$work/cancelled/f_####.png" "$work/cancelled.mp4" 4)
wait_frame "${job}_0" 1
sleep 0.3
scancel "${job}_0"
wait_state "${job}_0" CANCELLED 30 || true
wait_state "$cleanup" COMPLETED 60 || true
missing="keyray-missing-$cleanup.txt"
grep -q "^frame 4: $work/cancelled/f_0004.png: missing$" "$missing" 2> /dev/null && grep -q "^to render: frames [23]-4;" "$missing" &&
    ok "the cleanup job (afternotok) listed the frames left to render ($(grep '^to render' "$missing"))" ||
    fail "cleanup report: $(cat "$missing" 2> /dev/null || echo "no $missing")"
[ "$(field "$encode" JobState)" = CANCELLED ] && ok "the encode job was cancelled" || fail "encode job: $(field "$encode" JobState)"
grep -q "keyray: stopped by SIGTERM while rendering frame" "keyray-render-${job}_0.log" &&
    ok "scancel stopped the task in the middle of a frame" || fail "no mid-frame stop in the log: $(tail -3 "keyray-render-${job}_0.log")"
no_temporaries cancelled && ok "no temporary file after scancel"
for f in cancelled/*.png; do
    "$KEYRAY" compare "$f" "slow-ref/$(basename "$f")" --fail 0 --failpercent 0 --hardfail 0 > /dev/null 2>&1 || fail "$f is not whole"
done
scontrol requeue "${job}_0"
wait_state "${job}_0" COMPLETED 120 || true
[ "$(field "${job}_0" Restarts)" = 1 ] || fail "restarts: $(field "${job}_0" Restarts)"
grep -q "^skipped [0-9]* frames\? that \(is\|are\) up to date" "keyray-render-${job}_0.log" || fail "the requeued task did not skip the finished frames"
no_temporaries cancelled
same_frames cancelled slow-ref && ok "requeued after scancel: the set is complete and equals a single-machine render"

# --- 3. SIGUSR1 before a time limit: finish the frame, requeue, resume ---
job=$(submit_slow warned)
wait_frame "${job}_0" 1
scancel --signal=USR1 "${job}_0"
wait_state "${job}_0" COMPLETED 120 || true
grep -q "keyray: stopped by SIGUSR1 after frame" "keyray-render-${job}_0.log" || fail "no SIGUSR1 stop in the log"
grep -q "requeued to finish its chunk" "keyray-render-${job}_0.log" || fail "the task did not requeue itself"
[ "$(field "${job}_0" Restarts)" = 1 ] || fail "restarts after SIGUSR1: $(field "${job}_0" Restarts)"
no_temporaries warned
same_frames warned slow-ref && ok "SIGUSR1: the task finished its frame, requeued itself and completed the set"

# --- 4. A bad scene fails fast with 65 and is not retried ---
printf 'keyray: 1\nrender: {resolution: [32, 32], frames: [1, 2]}\nobjects:\n  - {shape: {type: sphere}, position: [1, 2]}\n' > bad.yaml
job=$(KEYRAY_SCENE=bad.yaml KEYRAY_OUTPUT="$work/bad/f_####.png" KEYRAY_CHUNK_SIZE=1 KEYRAY_ARGS="" \
    sbatch --parsable --export=ALL --array=0 "$root/deploy/slurm/render-array.sbatch")
wait_state "${job}_0" "FAILED|COMPLETED|CANCELLED" 60 || true
sleep 2  # a retry, if any, would show as a restart by now
[ "$(field "${job}_0" JobState)" = FAILED ] && [ "$(field "${job}_0" ExitCode)" = 65:0 ] && [ "$(field "${job}_0" Restarts)" = 0 ] &&
    ok "a bad scene: exit 65, not retried ($(field "${job}_0" RunTime))" ||
    fail "bad scene: $(field "${job}_0" JobState) $(field "${job}_0" ExitCode) restarts $(field "${job}_0" Restarts)"
grep -q "bad.yaml:4:" "keyray-render-${job}_0.log" || fail "no located error in the log: $(cat "keyray-render-${job}_0.log")"

[ "$failures" = 0 ]
