#!/usr/bin/env bash
# Every frame of every example scene renders sensibly: each .yaml under scenes/ (recursively) is rendered
# at every frame of its range, tiny and at one sample per pixel, to linear EXR, and each frame is read
# back with OpenImageIO (oiiotool --stats) and refused when it has a NaN or infinite value, is all
# black, or is all one colour (the camera inside an object, a surface filling the view, a missing
# scene). Every frame, never a subset: the size and sample count are what keep it fast.
# Usage: every_frame.sh KEYRAY SCENES_DIR OUTDIR
set -euo pipefail
keyray=$1 scenes=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
failed=0 total=0
while IFS= read -r scene; do
  name=${scene#"$scenes"/}
  name=${name%.yaml}
  dir=$out/${name//\//_}
  "$keyray" render "$scene" -o "$dir/frame_####.exr" --resolution 48x27 --spp 1 --overwrite --quiet
  frames=("$dir"/frame_*.exr)
  expected=$("$keyray" validate "$scene" 2>/dev/null | sed -n 's/^  frames .*(\([0-9]*\) frame.*/\1/p')
  if [ "${#frames[@]}" != "$expected" ]; then
    echo "FAIL $name: ${#frames[@]} frames written, $expected expected"
    failed=$((failed + 1))
  fi
  # One oiiotool run per scene: the statistics of every frame, in order
  oiiotool --stats "${frames[@]}" >"$dir/stats.txt"
  while IFS='|' read -r file problem; do
    echo "FAIL $name: $(basename "$file"): $problem"
    failed=$((failed + 1))
  done < <(awk '
    # The colour channels only (the first three): alpha is 1 everywhere
    function check() {
      if (file == "") return
      if (nan + inf > 0) print file "|" nan " NaN and " inf " infinite values"
      else if (hi[1] == 0 && hi[2] == 0 && hi[3] == 0) print file "|all black"
      else if (lo[1] == hi[1] && lo[2] == hi[2] && lo[3] == hi[3]) print file "|all one colour"
    }
    /^[^ ].*: *[0-9]+ x +[0-9]+,/ { check(); file = $1; nan = 0; inf = 0 }
    /Stats Min:/ { for (i = 1; i <= 3; ++i) lo[i] = $(i + 2) + 0 }
    /Stats Max:/ { for (i = 1; i <= 3; ++i) hi[i] = $(i + 2) + 0 }
    /Stats NanCount:/ { for (i = 1; i <= 3; ++i) nan += $(i + 2) }
    /Stats InfCount:/ { for (i = 1; i <= 3; ++i) inf += $(i + 2) }
    END { check() }' "$dir/stats.txt")
  total=$((total + ${#frames[@]}))
done < <(find "$scenes" -name '*.yaml' | sort)
echo "$total frames checked, $failed problems"
[ "$failed" = 0 ]
