#!/bin/bash
# One chunk of a keyray render, as a task of a Slurm job array (submit.sh submits it with
# --array=0-LAST). Task N renders chunk N: --chunk-from-env reads SLURM_ARRAY_TASK_ID.
#
# Settings, from the environment submit.sh exports:
#   KEYRAY            the keyray binary (default: keyray on PATH)
#   KEYRAY_SCENE      the scene file
#   KEYRAY_OUTPUT     the frame pattern, e.g. frames/frame_####.png (on storage every node sees)
#   KEYRAY_CHUNK_SIZE frames per chunk
#   KEYRAY_ARGS       more `keyray render` options (split on spaces), e.g. "--spp 256"
#
# What the exit codes make Slurm do (docs/farm.md):
#   0       done (frames that were up to date are skipped: a requeued task redoes only what is missing)
#   75      SIGUSR1 came (--signal=USR1@120: the time limit is near); keyray finished its frame, and the
#           task requeues itself to finish the rest
#   73, 74  output trouble (a full disk, NFS): requeued up to KEYRAY_RETRIES times (default 2)
#   64-66   a bad command line, scene or input: fails at once, never retried
#   130/143 cancelled (scancel): left to whoever cancelled it
#SBATCH --job-name=keyray-render
#SBATCH --requeue
#SBATCH --signal=USR1@120
#SBATCH --cpus-per-task=1
#SBATCH --output=keyray-render-%A_%a.log
#SBATCH --open-mode=append
set -u

# srun makes keyray a job step, the one --signal signals
# shellcheck disable=SC2086
srun --ntasks=1 "${KEYRAY:-keyray}" render "$KEYRAY_SCENE" -o "$KEYRAY_OUTPUT" --chunk-from-env --chunk-size "$KEYRAY_CHUNK_SIZE" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --progress plain ${KEYRAY_ARGS:-}
code=$?

task="${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"
case $code in
    0) exit 0 ;;
    75)
        echo "keyray-render: task $task stopped before its time limit; requeued to finish its chunk"
        scontrol requeue "$task"
        exit 0 ;;
    73 | 74)
        if [ "${SLURM_RESTART_COUNT:-0}" -lt "${KEYRAY_RETRIES:-2}" ]; then
            echo "keyray-render: task $task had output trouble (exit $code); requeued (restart ${SLURM_RESTART_COUNT:-0})"
            scontrol requeue "$task"
        fi
        exit $code ;;
    *) exit $code ;;
esac
