#!/usr/bin/env bash
# What the denoiser gains, at equal samples (not a timing: any machine gives the same numbers, the renders
# and the denoiser being deterministic). Against 2048-spp references (seed 7; the tests use seed 0 or the
# scene's):
#   1. relMSE (mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)) of 16 spp, 16 spp denoised
#      (render --denoise) and 256 spp, on the benchmark turntable (scenes/bench/spheres.yaml, frame 1) and
#      the showcase (frame 24), at 320x180;
#   2. temporal flicker on the turntable stretched to 24 frames (15 degrees a frame), frames 1-8 at
#      160x90: the mean absolute frame-to-frame difference of the linear RGB over the static region (the
#      pixels whose 2048-spp reference changes by less than 0.002 + 2 % between every pair of frames, and
#      is not black), for 16 spp, 16 spp denoised frame by frame, 16 spp denoised with its neighbours
#      (render --aovs, then keyray denoise --window 1) and the 2048-spp reference itself.
# The references take long (about 40 CPU-minutes on the 2-core VM); they are kept in OUTDIR and reused.
# Usage: bench/denoise_quality.sh [OUTDIR]     (default build/denoise-quality)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/denoise-quality}
k=build/keyray
mkdir -p "$out"
# The turntable stretched to 24 frames: one turn over frames 1-25
sed 's/frames: \[1, 4\]/frames: [1, 24]/; s/\[5, \[0, 360, 0\]\]/[25, [0, 360, 0]]/' scenes/bench/spheres.yaml >"$out/spheres24.yaml"
render() { "$k" render "$@" --quiet --overwrite; }
relmse() {  # TEST REFERENCE
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.5f", ($3 + $4 + $5) / 3; done = 1 }'
}

# 1. relMSE at equal samples
echo "| scene (320x180) | 16 spp | 16 spp denoised | 256 spp | denoised 16 spp / 256 spp |"
echo "|---|---:|---:|---:|---:|"
for item in "turntable:$out/spheres24.yaml:1" "showcase:scenes/showcase.yaml:24"; do
  IFS=: read -r name scene frame <<<"$item"
  [ -f "$out/${name}_ref_$frame.exr" ] || render "$scene" --frames "$frame" --resolution 320x180 --spp 2048 --seed 7 -o "$out/${name}_ref_#.exr"
  render "$scene" --frames "$frame" --resolution 320x180 --spp 16 -o "$out/${name}_16_#.exr"
  render "$scene" --frames "$frame" --resolution 320x180 --spp 16 --denoise -o "$out/${name}_16d_#.exr"
  render "$scene" --frames "$frame" --resolution 320x180 --spp 256 -o "$out/${name}_256_#.exr"
  ref=$out/${name}_ref_$frame.exr
  a=$(relmse "$out/${name}_16_$frame.exr" "$ref") b=$(relmse "$out/${name}_16d_$frame.exr" "$ref") c=$(relmse "$out/${name}_256_$frame.exr" "$ref")
  echo "| $name | $a | $b | $c | $(awk -v b="$b" -v c="$c" 'BEGIN { printf "%.2f", b / c }') |"
done

# 2. Flicker
scene=$out/spheres24.yaml
[ -f "$out/flick_ref_8.exr" ] || render "$scene" --frames 1-8 --resolution 160x90 --spp 2048 --seed 7 -o "$out/flick_ref_#.exr"
render "$scene" --frames 1-8 --resolution 160x90 --spp 16 -o "$out/flick_16_#.exr" --aovs
render "$scene" --frames 1-8 --resolution 160x90 --spp 16 -o "$out/flick_16d_#.exr" --denoise
"$k" denoise "$out/flick_16_#.exr" -o "$out/flick_16t_#.exr" --window 1 --quiet
for f in $(seq 1 8); do
  for s in ref 16 16d 16t; do oiiotool --dumpdata "$out/flick_${s}_$f.exr" >"$out/flick_${s}_$f.txt"; done
done
python3 - "$out" <<'PY'
import re, sys
out = sys.argv[1]
def load(name):
    values = []
    for line in open(f"{out}/{name}.txt"):
        m = re.match(r"\s*Pixel \(\d+, \d+\): (.*)", line)
        if m: values.append([float(v) for v in m.group(1).split()[:3]])  # R, G, B come first
    return values
seqs = {s: [load(f"flick_{s}_{f}") for f in range(1, 9)] for s in ["ref", "16", "16d", "16t"]}
ref = seqs["ref"]
n = len(ref[0])
static = [i for i in range(n) if max(ref[0][i]) > 1e-3 and all(
    abs(ref[t + 1][i][c] - ref[t][i][c]) < 0.002 + 0.02 * ref[t][i][c] for t in range(7) for c in range(3))]
def flicker(seq):
    return sum(abs(seq[t + 1][i][c] - seq[t][i][c]) for t in range(7) for i in static for c in range(3)) / (7 * 3 * len(static))
def relmse(seq):
    return sum((seq[t][i][c] - ref[t][i][c]) ** 2 / (ref[t][i][c] ** 2 + 0.01) for t in range(8) for i in range(n) for c in range(3)) / (8 * 3 * n)
print(f"\nstatic region: {len(static)} of {n} pixels (160x90, frames 1-8)\n")
print("| sequence | flicker (mean abs frame-to-frame difference, static region) | relMSE (all pixels, 8 frames) |")
print("|---|---:|---:|")
for s, label in [("16", "16 spp"), ("16d", "16 spp denoised, each frame alone"), ("16t", "16 spp denoised with frames t-1..t+1"), ("ref", "2048 spp (the reference)")]:
    print(f"| {label} | {flicker(seqs[s]):.5f} | {'-' if s == 'ref' else f'{relmse(seqs[s]):.5f}'} |")
PY
