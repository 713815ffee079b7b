# shellcheck shell=bash
# Sourced by bench/cycles_efficiency.sh and bench/cycles_calibrate.sh (the Cycles comparisons).
relmse() {  # TEST REFERENCE: mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)
  oiiotool "$1" --ch R,G,B "$2" --ch R,G,B --sub --powc 2 "$2" --ch R,G,B "$2" --ch R,G,B --mul --addc 0.01 --div --printstats |
    awk '/Stats Avg:/ && !done { printf "%.5g", ($3 + $4 + $5) / 3; done = 1 }'
}
means() {  # IMAGE [MAX]: the mean of R, G and B (of min(value, MAX) with MAX)
  oiiotool "$1" --ch R,G,B ${2:+--clamp:max=$2} --printstats | awk '/Stats Avg:/ && !done { printf "%.5g %.5g %.5g", $3, $4, $5; done = 1 }'
}
# KEYRAY SCENE FRAME: the showcase's animated values at FRAME that bench/blender_cycles_showcase.py takes
# (camera, ball and orb positions as x,y,z in keyray's coordinates, the cube's turn about Y in degrees,
# the spot's intensity), from keyray eval, so that Cycles renders keyray's frame
showcase_animation() {
  echo "$(channel_at "$@" camera.position) $(channel_at "$@" objects.ball.position) $(channel_at "$@" objects.orb.position)" \
    "$(channel_at "$@" objects.cube.rotation | cut -d, -f2) $(channel_at "$@" lights.spot.intensity)"
}
channel_at() {  # KEYRAY SCENE FRAME CHANNEL: the channel's value at FRAME, its components joined by commas
  "$1" eval "$2" "$4" --frames "$3-$3" | awk -F, 'NR == 2 { out = $2; for (i = 3; i <= NF; i++) out = out "," $i; print out }'
}
