#!/usr/bin/env bash
# Equal-error efficiency against Blender Cycles (issue 13): 1 / (relMSE x seconds), each renderer against
# its own converged reference, on the same threads. relMSE = mean over pixels and channels of
# (x - ref)^2 / (ref^2 + 0.01), as bench/sampler_relmse.sh.
#   1. The benchmark turntable, frame 1: keyray's scenes/bench/spheres.yaml and Cycles'
#      bench/blender_cycles_turntable.py (../shared/bench/blender_turntable.py made the same picture:
#      diffuse spheres, a point light of radius 0; see its header), at SPPS samples per pixel, uniform.
#      keyray/Cycles efficiency at equal error: each renderer's (seconds, relMSE) points on a log-log
#      line, piecewise, and Cycles' time at keyray's error read off its line (marked * when outside
#      Cycles' measured range, i.e. extrapolated). Twice: keyray as it renders (like for like: neither
#      denoises), and keyray with its denoiser (render --aovs, then keyray denoise, whose time counts),
#      against the same Cycles renders (Debian 12's Cycles has no denoiser), which also get
#      CYCLES_EXTRA_SPPS so that the denoised errors fall inside Cycles' measured range. Then both
#      renderers' adaptive sampling at TT_THRESHOLDS under the CEILING, each against the other's.
#   2. The showcase, frame 24: keyray's scenes/showcase.yaml with adaptive sampling and its denoiser
#      (render --aovs, then keyray denoise) against Cycles' bench/blender_cycles_showcase.py with its
#      adaptive sampling and no denoiser (Debian 12's Blender 3.4.1 has none: no OpenImageDenoise), at the
#      noise thresholds THRESHOLDS under a ceiling of CEILING spp; each renderer with its own measures
#      against fireflies (Cycles' defaults: indirect clamp 10, filter glossy 1; keyray's
#      --clamp-indirect 10 --filter-glossy 0.3), its reference rendered with the same ones; keyray's
#      relMSE at Cycles' times read off its line, as above.
# Seconds: each renderer's own sampling time, scene set-up and image writing excluded: keyray's render_s
# (render --stats; plus denoise_ms of keyray denoise --stats where denoised), Cycles' "Render time
# (without synchronization)" (its --debug-cycles log: the sampling loop after the scene's sync, the
# shader compilation and the BVH build; Blender's start-up is not in it). Cycles' total (its own "Total
# render time", with the sync and BVH) is printed beside it. Best of REPEAT runs.
# The references (REF_SPP spp, seed 99, uniform, no adaptive sampling) are rendered once into OUTDIR and
# reused; --skip-references fails (66) if one is missing. Making them is not a timing: run it niced.
# Usage: bench/cycles_efficiency.sh [--skip-references | --references-only] [--only turntable|showcase] [OUTDIR]
#   (--references-only: make the missing references and stop, e.g. niced while the machine is busy)
#   (Cycles does not report the mean spp its adaptive sampling spent: '-' in the table)
#   (default output/cycles-efficiency; environment: RES 320x180, THREADS 2, REF_SPP 1024, SPPS "4 16 64",
#    CYCLES_EXTRA_SPPS "256" (turntable, Cycles only), TT_THRESHOLDS "0.2 0.1 0.05" (the turntable's adaptive runs),
#    THRESHOLDS "0.1 0.05 0.02", CEILING 512, REPEAT 1, SEED 1, KEYRAY build/keyray, BLENDER blender)
set -euo pipefail
cd "$(dirname "$0")/.."
skip=0 only='' refs_only=0
while [ $# -gt 0 ]; do
  case $1 in
    --skip-references) skip=1; shift ;;
    --references-only) refs_only=1; shift ;;
    --only) only=$2; shift 2 ;;
    -*) echo "cycles_efficiency: unknown option '$1'" >&2; exit 64 ;;
    *) break ;;
  esac
done
out=${1:-output/cycles-efficiency}
res=${RES:-320x180} threads=${THREADS:-2} ref_spp=${REF_SPP:-1024} spps=${SPPS:-4 16 64} cycles_extra=${CYCLES_EXTRA_SPPS-256} tt_thresholds=${TT_THRESHOLDS-0.2 0.1 0.05}
thresholds=${THRESHOLDS:-0.1 0.05 0.02} ceiling=${CEILING:-512} repeat=${REPEAT:-1} seed=${SEED:-1}
keyray=${KEYRAY:-build/keyray} blender=${BLENDER:-blender}
W=${res%x*} H=${res#*x}
mkdir -p "$out"
out=$(cd "$out" && pwd)
results=$out/results.txt   # renderer scene setting mean_spp seconds total_seconds relMSE
: >"$results"

source bench/cycles_common.sh
need() {  # REFERENCE: true when it must be rendered
  [ -f "$1" ] && return 1
  [ $skip = 1 ] && { echo "cycles_efficiency: no $1 (run without --skip-references first)" >&2; exit 66; }
  return 0
}
# keyray SCENE FRAME SPP SEED OUT.exr [OPTIONS...]: prints "mean_spp render_s"
keyray_render() {
  local scene=$1 frame=$2 spp=$3 s=$4 file=$5
  shift 5
  "$keyray" render "$scene" --frames "$frame" --resolution "$res" --spp "$spp" --seed "$s" --threads "$threads" \
    -o "${file%.exr}_#.exr" --overwrite --quiet --stats "$@" | awk -F, '$1 == "total" { print $NF, $4 }'
  mv "${file%.exr}_$frame.exr" "$file"
}
# cycles SCRIPT OUT.exr ARGS...: prints "sampling_s total_s" from Cycles' own log
cycles_render() {
  local script=$1 file=$2 log=${2%.exr}.log
  shift 2
  "$blender" -b --factory-startup -noaudio --debug-cycles --python "bench/$script" -- "$file" "$@" >"$log" 2>&1 ||
    { tail -20 "$log" >&2; exit 70; }
  awk '/Render time \(without synchronization\):/ { s = $NF } /Total render time:/ { t = $NF }
       END { if (s == "") exit 1; print s, t }' "$log"
}
best() {  # CMD...: runs it REPEAT times, prints the output of the fastest (by its second field)
  local best_line='' line
  for _ in $(seq "$repeat"); do
    line=$("$@")
    if [ -z "$best_line" ] || awk -v a="$line" -v b="$best_line" 'BEGIN { split(a, x, " "); split(b, y, " "); exit !(x[2] < y[2]) }'; then best_line=$line; fi
  done
  echo "$best_line"
}
same_picture() {  # KEYRAY_REFERENCE CYCLES_REFERENCE
  echo "-- the same picture? references' mean R G B: keyray $(means "$1"), Cycles $(means "$2");" \
    "relMSE of keyray's against Cycles': $(relmse "$1" "$2")"
}
# keyray_denoised RENDER.exr OUT.exr SCENE SETTING MEAN_SPP RENDER_S REFERENCE: denoises the render (its
# --aovs) and records it, the render's seconds plus the denoiser's (best of REPEAT)
keyray_denoised() {
  local ms best_ms=''
  for _ in $(seq "$repeat"); do
    ms=$("$keyray" denoise "$1" -o "$2" --window 0 --quiet --stats | awk -F, 'NR > 1 { print $NF }')
    if [ -z "$best_ms" ] || awk -v a="$ms" -v b="$best_ms" 'BEGIN { exit !(a < b) }'; then best_ms=$ms; fi
  done
  echo "keyray $3 $4 $5 $(awk -v s="$6" -v ms="$best_ms" 'BEGIN { print s + ms / 1000 }') - $(relmse "$2" "$7")" >>"$results"
}
# For Cycles "seconds" is its sampling time, the first field of cycles_render: reorder for best()
cycles_timed() { local r; r=$(cycles_render "$@"); echo "$(echo "$r" | cut -d' ' -f2) $(echo "$r" | cut -d' ' -f1)"; }

echo "== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $res, $threads threads, references $ref_spp spp"

if [ "$only" != showcase ]; then
  tt=scenes/bench/spheres.yaml
  kref=$out/turntable_keyray_ref_$ref_spp.exr cref=$out/turntable_cycles_ref_$ref_spp.exr
  if need "$kref"; then keyray_render $tt 1 "$ref_spp" 99 "$kref" >/dev/null; fi
  if need "$cref"; then cycles_render blender_cycles_turntable.py "$cref" "$ref_spp" "$W" "$H" 1 "$threads" 99 >/dev/null; fi
  same_picture "$kref" "$cref"
  [ $refs_only = 1 ] || for spp in $spps; do
    f=$out/turntable_keyray_$spp.exr
    read -r m s <<<"$(best keyray_render $tt 1 "$spp" "$seed" "$f")"
    echo "keyray turntable uniform $m $s $s $(relmse "$f" "$kref")" >>"$results"
    f=$out/turntable_keyray_${spp}_aovs.exr
    read -r m s <<<"$(best keyray_render $tt 1 "$spp" "$seed" "$f" --aovs)"
    keyray_denoised "$f" "$out/turntable_keyray_${spp}_denoised.exr" turntable "uniform_$spp+denoise" "$m" "$s" "$kref"
  done
  [ $refs_only = 1 ] || for spp in $spps $cycles_extra; do
    f=$out/turntable_cycles_$spp.exr
    read -r total s <<<"$(best cycles_timed blender_cycles_turntable.py "$f" "$spp" "$W" "$H" 1 "$threads" "$seed")"
    echo "cycles turntable uniform $spp $s $total $(relmse "$f" "$cref")" >>"$results"
  done
  # Each renderer's adaptive sampling, under the same ceiling, at the same thresholds
  [ $refs_only = 1 ] || for t in $tt_thresholds; do
    f=$out/turntable_keyray_adaptive_$t.exr
    read -r m s <<<"$(best keyray_render $tt 1 "$ceiling" "$seed" "$f" --noise-threshold "$t")"
    echo "keyray turntable adaptive_$t $m $s $s $(relmse "$f" "$kref")" >>"$results"
    f=$out/turntable_cycles_adaptive_$t.exr
    read -r total s <<<"$(best cycles_timed blender_cycles_turntable.py "$f" "$ceiling" "$W" "$H" 1 "$threads" "$seed" "$t")"
    echo "cycles turntable adaptive_$t - $s $total $(relmse "$f" "$cref")" >>"$results"
  done
fi

if [ "$only" != turntable ]; then
  sh=scenes/showcase.yaml frame=24
  kfire=(--clamp-indirect 10 --filter-glossy 0.3) cfire=(10 1.0)
  read -r -a anim <<<"$(showcase_animation "$keyray" $sh $frame)"
  kref=$out/showcase_keyray_ref_$ref_spp.exr cref=$out/showcase_cycles_ref_$ref_spp.exr
  if need "$kref"; then keyray_render $sh $frame "$ref_spp" 99 "$kref" "${kfire[@]}" >/dev/null; fi
  if need "$cref"; then
    cycles_render blender_cycles_showcase.py "$cref" "$ref_spp" "$W" "$H" "$threads" 99 0 0 "${cfire[@]}" "${anim[@]}" >/dev/null
  fi
  same_picture "$kref" "$cref"
  [ $refs_only = 1 ] || for t in $thresholds; do
    f=$out/showcase_keyray_$t.exr
    read -r m s <<<"$(best keyray_render $sh $frame "$ceiling" "$seed" "$f" "${kfire[@]}" --noise-threshold "$t" --aovs)"
    echo "keyray showcase adaptive_$t $m $s $s $(relmse "$f" "$kref")" >>"$results"
    keyray_denoised "$f" "$out/showcase_keyray_${t}_denoised.exr" showcase "adaptive_${t}+denoise" "$m" "$s" "$kref"
    f=$out/showcase_cycles_$t.exr
    read -r total s <<<"$(best cycles_timed blender_cycles_showcase.py "$f" "$ceiling" "$W" "$H" "$threads" "$seed" "$t" 0 "${cfire[@]}" "${anim[@]}")"
    echo "cycles showcase adaptive_$t - $s $total $(relmse "$f" "$cref")" >>"$results"
  done
fi

[ $refs_only = 0 ] || exit 0
python3 - "$results" <<'PY'
import math, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
def curve(renderer, scene, suffix=None, prefix=""):
    # suffix None: every setting; "": the settings without a "+"; else those that end with it; and
    # those that start with prefix
    pts = [(float(r[4]), float(r[6]), r[2], r[3]) for r in rows if r[0] == renderer and r[1] == scene and r[2].startswith(prefix)
           and (suffix is None or (r[2].endswith(suffix) if suffix else "+" not in r[2]))]
    return sorted(pts)
def interp(pts, x, key):  # log-log, piecewise linear on the points sorted by key (0: seconds, 1: relMSE)
    p = sorted(pts, key=lambda q: q[key])
    other = 1 - key
    if len(p) < 2: return float("nan"), True
    lo = 0 if x < p[0][key] else len(p) - 2 if x > p[-1][key] else max(i for i in range(len(p) - 1) if p[i][key] <= x)
    a, b = p[lo], p[lo + 1]
    span = math.log(b[key]) - math.log(a[key])
    f = (math.log(x) - math.log(a[key])) / span if span else 0.0  # two equal points: either
    y = math.exp(math.log(a[other]) + f * (math.log(b[other]) - math.log(a[other])))
    return y, not (p[0][key] <= x <= p[-1][key])
print("\n| renderer | scene | setting | mean spp | seconds (sampling) | Cycles' total seconds | relMSE | efficiency 1/(relMSE x s) |")
print("|---|---|---|---:|---:|---:|---:|---:|")
for r in rows:
    s, e = float(r[4]), float(r[6])
    print(f"| {r[0]} | {r[1]} | {r[2]} | {r[3] if r[3] == '-' else f'{float(r[3]):.1f}'} | {s:.3f} | {r[5] if r[0] == 'cycles' else '-'} | {e:.4g} | {1 / (e * s):.4g} |")
cu, ca = curve("cycles", "turntable", "", "uniform"), curve("cycles", "turntable", "", "adaptive")
for k, title in ((curve("keyray", "turntable", "", "uniform"), "uniform sampling, neither denoises"),
                 (curve("keyray", "turntable", "", "adaptive"), "adaptive sampling, neither denoises"),
                 (curve("keyray", "turntable", "+denoise"), "keyray uniform with its denoiser (Cycles has none here)")):
    if not (k and cu): continue
    print(f"\nTurntable, equal error, {title}: Cycles' seconds at keyray's relMSE (log-log), uniform and adaptive, and keyray's efficiency over Cycles'")
    print("| keyray setting | mean spp | relMSE | keyray s | Cycles uniform s | keyray / Cycles uniform | Cycles adaptive s | keyray / Cycles adaptive |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for s, e, name, spp in k:
        tu, ou = interp(cu, e, 1)
        ta, oa = interp(ca, e, 1) if ca else (float("nan"), False)
        print(f"| {name} | {float(spp):.1f} | {e:.4g} | {s:.3f} | {tu:.3f}{'*' if ou else ''} | **{tu / s:.2f}** | {ta:.3f}{'*' if oa else ''} | **{ta / s:.2f}** |")
k = curve("keyray", "showcase", "+denoise")
k_raw = curve("keyray", "showcase", "")
c = curve("cycles", "showcase")
if k and c:
    print("\nShowcase, equal time: keyray's relMSE at Cycles' seconds (log-log), and Cycles' relMSE / keyray's")
    print("| Cycles threshold | Cycles s | Cycles relMSE | keyray adaptive + denoiser relMSE | ratio | keyray adaptive, no denoiser relMSE | ratio |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for s, e, name, _ in c:
        kd, od = interp(k, s, 0)
        kr, orr = interp(k_raw, s, 0)
        print(f"| {name.split('_')[1]} | {s:.3f} | {e:.4g} | {kd:.4g}{'*' if od else ''} | **{e / kd:.2f}** | {kr:.4g}{'*' if orr else ''} | {e / kr:.2f} |")
print("\n(* outside the other renderer's measured range: extrapolated on its last segment)")
PY
