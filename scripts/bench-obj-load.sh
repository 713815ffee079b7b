#!/usr/bin/env bash
# OBJ load time, keyray against Blender 3.4's importer (bpy.ops.wm.obj_import), on one generated
# 1 M triangle sphere without normals, interleaved ROUNDS times: keyray_obj_load times loadObj in-process
# (as Blender's number is the import alone), keyray validate the whole command: docs/PERFORMANCE.md, "Loading large OBJ
# meshes". Usage: scripts/bench-obj-load.sh [BUILD_DIR] [ROUNDS] [TRIANGLES]
set -euo pipefail
build=${1:-build} rounds=${2:-3} triangles=${3:-1000000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$(dirname "$0")/../tests/scene/make_sphere_obj.py" "$work/sphere.obj" "$triangles"
printf 'keyray: 1\nobjects:\n  - {name: ball, shape: {type: mesh, file: sphere.obj}}\n' >"$work/flat.yaml"
printf 'keyray: 1\nobjects:\n  - {name: ball, shape: {type: mesh, file: sphere.obj, smooth: 30}}\n' >"$work/smooth.yaml"
uptime
for ((r = 1; r <= rounds; ++r)); do
  echo -n "round $r keyray_obj_load flat:      " && "$build/keyray_obj_load" "$work/sphere.obj"
  echo -n "round $r keyray_obj_load smooth 30: " && "$build/keyray_obj_load" "$work/sphere.obj" 30
  for scene in flat smooth; do
    /usr/bin/time -f "round $r keyray validate $scene.yaml: %e s wall, %U s user + %S s sys" \
      "$build/keyray" validate "$work/$scene.yaml" >/dev/null
  done
  blender -b --factory-startup --python-expr "import bpy, time
t, c = time.time(), time.process_time()
bpy.ops.wm.obj_import(filepath='$work/sphere.obj')
print('round $r blender obj_import: %.2f s wall, %.2f s cpu' % (time.time() - t, time.process_time() - c))" 2>&1 | grep '^round'
done
