#!/usr/bin/env bash
# The farm path's cost, for docs/PERFORMANCE.md: frames per minute of the benchmark turntable
# (scenes/bench/spheres.yaml, stretched to FRAMES frames) rendered
#   a. by one `keyray render --threads 2` (the single-machine baseline)
#   b. by one `keyray render --threads 1`
#   c. as a Slurm job array of 1 task of 1 thread (deploy/slurm/render-array.sbatch, all frames in one chunk)
#   d. as a Slurm job array of 2 tasks of 1 thread each (two chunks, running side by side)
# on a one-node Slurm started here (scripts/slurm-local.sh; root). A Slurm time runs from sbatch to the
# last task's end, so it includes scheduling, job start and each task's scene load. Run it on a quiet
# machine; it stops what it started.
#   scripts/bench-farm.sh [FRAMES] [RESOLUTION] [SPP]       (default 24 640x360 16)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
frames=${1:-24}
resolution=${2:-640x360}
spp=${3:-16}
export KEYRAY=$root/build/keyray
[ -x "$KEYRAY" ] || { echo "bench-farm: build keyray first (make binary)" >&2; exit 1; }
work=$(mktemp -d /tmp/keyray-bench-farm.XXXXXX)
chmod 755 "$work"
# shellcheck source=scripts/slurm-local.sh
source "$root/scripts/slurm-local.sh"
trap 'slurm_stop; rm -rf "$work"' EXIT
trap 'exit 124' INT TERM
slurm_start "$work/slurm" > /dev/null || { echo "bench-farm: Slurm did not start" >&2; exit 1; }
cd "$work"
sed "s/frames: \[1, 4\]/frames: [1, $frames]/" "$root/scenes/bench/spheres.yaml" > scene.yaml
export KEYRAY_SCENE=scene.yaml KEYRAY_ARGS="--resolution $resolution --spp $spp"

now() { date +%s.%N; }
report() {  # $1: label, $2: start, $3: end, $4: the tasks' wait from submission to start (Slurm runs)
    awk -v label="$1" -v start="$2" -v end="$3" -v n="$frames" -v wait="${4:--}" \
        'BEGIN { t = end - start; printf "| %s | %.2f | %.1f | %s |\n", label, t, n * 60 / t, wait }'
}
# "2, 3": seconds from SubmitTime to StartTime of each task of array job $1 (Slurm's own timestamps)
queue_waits() {
    local k waits="" submit start
    for k in $(seq 0 $(($2 - 1))); do
        submit=$(scontrol show job "${1}_$k" -o | tr ' ' '\n' | sed -n 's/^SubmitTime=//p')
        start=$(scontrol show job "${1}_$k" -o | tr ' ' '\n' | sed -n 's/^StartTime=//p')
        waits="$waits${waits:+, }$(( $(date -d "$start" +%s) - $(date -d "$submit" +%s) ))"
    done
    echo "$waits"
}
local_run() {  # $1: threads
    local start end
    start=$(now)
    "$KEYRAY" render scene.yaml -o "$work/local$1/f_####.png" --resolution "$resolution" --spp "$spp" --threads "$1" --quiet
    end=$(now)
    report "one keyray render, $1 thread$([ "$1" = 1 ] || echo s)" "$start" "$end"
}
slurm_run() {  # $1: tasks
    local start end job size=$(( (frames + $1 - 1) / $1 ))
    start=$(now)
    job=$(KEYRAY_OUTPUT="$work/slurm$1/f_####.png" KEYRAY_CHUNK_SIZE=$size \
        sbatch --parsable --export=ALL --array=0-$(($1 - 1)) "$root/deploy/slurm/render-array.sbatch")
    while [ -n "$(squeue -h -j "$job" 2> /dev/null)" ]; do sleep 0.05; done
    end=$(now)
    [ "$(ls "$work/slurm$1" | wc -l)" = "$frames" ] || { echo "bench-farm: the array left $(ls "$work/slurm$1" | wc -l) of $frames frames" >&2; exit 1; }
    report "Slurm array, $1 task$([ "$1" = 1 ] || echo s) of 1 thread" "$start" "$end" "$(queue_waits "$job" "$1")"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $frames frames at $resolution, $spp spp"
echo
echo "| run | seconds | frames per minute | tasks' wait from sbatch to start (s) |"
echo "|---|---:|---:|---:|"
local_run 2
local_run 1
slurm_run 1
slurm_run 2
