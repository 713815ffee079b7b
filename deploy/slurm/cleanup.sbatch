#!/bin/bash
# After a render array that failed (--dependency=afternotok): every task has ended, so no keyray is
# writing; remove the temporary files that killed tasks left, and record which frames are missing or
# stale (keyray render --check) in keyray-missing-JOBID.txt for whoever resubmits.
# Environment: KEYRAY, KEYRAY_SCENE, KEYRAY_OUTPUT, KEYRAY_ARGS (as render-array.sbatch).
#SBATCH --job-name=keyray-cleanup
#SBATCH --cpus-per-task=1
#SBATCH --output=keyray-cleanup-%j.log
set -u
folder=$(dirname "$KEYRAY_OUTPUT")
# keyray's temporaries: .NAME.tmpPID-RANDOM.EXT beside the frames
find "$folder" -maxdepth 1 -type f -name '.*.tmp[0-9]*-*' -print -delete
# shellcheck disable=SC2086
"${KEYRAY:-keyray}" render "$KEYRAY_SCENE" -o "$KEYRAY_OUTPUT" --check ${KEYRAY_ARGS:-} > "keyray-missing-${SLURM_JOB_ID}.txt"
echo "keyray-cleanup: $(grep -c -e ': missing$' -e ': stale ' "keyray-missing-${SLURM_JOB_ID}.txt") frames to render again;" \
     "resubmit with the same settings (finished frames are skipped)"
