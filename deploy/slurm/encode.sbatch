#!/bin/bash
# The video of a finished render: submit.sh runs it with --dependency=afterok on the render array, so
# it starts only when every chunk succeeded. `keyray video` refuses a sequence with a gap.
# Environment: KEYRAY, KEYRAY_OUTPUT (the frame pattern), KEYRAY_VIDEO (e.g. flythrough.mp4).
#SBATCH --job-name=keyray-encode
#SBATCH --cpus-per-task=1
#SBATCH --output=keyray-encode-%j.log
set -u
exec "${KEYRAY:-keyray}" video "$KEYRAY_OUTPUT" -o "$KEYRAY_VIDEO"
