#!/bin/bash
# Submits a keyray render to Slurm: a job array of chunks, the encode job that runs when every chunk
# succeeded, and the cleanup job that runs when one failed. Prints the three job ids.
#
#   deploy/slurm/submit.sh SCENE FRAME_PATTERN VIDEO CHUNK_SIZE [keyray render options...]
#   deploy/slurm/submit.sh scenes/flythrough.yaml /nfs/frames/fly_####.png /nfs/fly.mp4 10 --spp 256
#
# KEYRAY names the keyray binary (default: keyray on PATH); SBATCH_ARGS adds sbatch options to the
# array (a partition, a time limit: "--partition=render --time=02:00:00"). Debian's Slurm caps array
# indices at 1000 (MaxArraySize=1001): a chunk size makes any length fit.
set -euo pipefail
if [ $# -lt 4 ]; then
    sed -n '4,5p' "$0" >&2
    exit 64
fi
here=$(cd "$(dirname "$0")" && pwd)
export KEYRAY="${KEYRAY:-keyray}" KEYRAY_SCENE="$1" KEYRAY_OUTPUT="$2" KEYRAY_VIDEO="$3" KEYRAY_CHUNK_SIZE="$4"
shift 4
export KEYRAY_ARGS="$*"

# The scene's frame count, from keyray validate: "  frames      1-240 (240 frames at 24 fps, 10 s)"
frames=$("$KEYRAY" validate "$KEYRAY_SCENE" | sed -n 's/^  frames .*(\([0-9]*\) frames\{0,1\} at.*/\1/p')
if [ -z "$frames" ]; then
    echo "submit.sh: cannot read the frame count of $KEYRAY_SCENE" >&2
    exit 65
fi
chunks=$(( (frames + KEYRAY_CHUNK_SIZE - 1) / KEYRAY_CHUNK_SIZE ))
if [ "$chunks" -gt 1001 ]; then
    echo "submit.sh: $frames frames in chunks of $KEYRAY_CHUNK_SIZE is $chunks array tasks, more than Slurm's default" \
         "MaxArraySize allows; use --chunk-size $(( (frames + 1000) / 1001 )) or more" >&2
    exit 64
fi

# shellcheck disable=SC2086
array=$(sbatch --parsable --export=ALL --array=0-$((chunks - 1)) ${SBATCH_ARGS:-} "$here/render-array.sbatch")
encode=$(sbatch --parsable --export=ALL --dependency=afterok:"$array" --kill-on-invalid-dep=yes "$here/encode.sbatch")
cleanup=$(sbatch --parsable --export=ALL --dependency=afternotok:"$array" --kill-on-invalid-dep=yes "$here/cleanup.sbatch")
echo "$array $encode $cleanup"
