#!/usr/bin/env bash
# Makes the corpus inputs that are not kept in git, inside WORK (run.sh's folder: WORK/bad is the copy
# of tests/bad). Deterministic: the same bytes every time, so the expected messages are exact.
set -euo pipefail
work=$1
bad=$work/bad

# A secret beside the corpus that no case may read: models point at it with ../.. and symlinks
printf 'TOKEN=hunter2-0123456789abcdef-do-not-print\n' >"$work/secret.txt"

# Nesting 10,000 deep (yaml-cpp alone says only "bad file" past about 500 levels)
python3 - "$bad" <<'PY'
import sys
bad = sys.argv[1]
open(f"{bad}/scene/deep-nesting.yaml", "w").write("keyray: 1\nobjects: " + "[" * 10000 + "]" * 10000 + "\n")
# A mapping of 40,000 materials (the duplicate-key check was quadratic: 11.7 s)
with open(f"{bad}/scene/keys-40k.yaml", "w") as f:
    f.write("keyray: 1\nmaterials:\n")
    for i in range(40000):
        f.write(f"  m{i}: {{}}\n")
# A 5 MB PLY point cloud of 400,000 vertices: Assimp needs 5 to 10 MiB more for it (the importer's
# child process and --max-memory)
with open(f"{bad}/assimp/big.ply", "w") as f:
    f.write("ply\nformat ascii 1.0\nelement vertex 400000\nproperty float x\nproperty float y\nproperty float z\nend_header\n")
    for v in range(400000):
        f.write(f"{v} 0 1\n")
# 100 MB: refused before it is read
with open(f"{bad}/scene/100mb.yaml", "w") as f:
    f.write("keyray: 1\n")
    line = "# " + "x" * 1021 + "\n"
    for _ in range(100 * 1024):
        f.write(line)
# A 50 MB line in a BPT file: the message quotes 20 characters of it
with open(f"{bad}/bpt/long-line.bpt", "w") as f:
    f.write("1\n3 3\n" + "7" * (50 * 1024 * 1024) + "x\n")
# A 5 MB word in an OBJ vertex
with open(f"{bad}/obj/long-word.obj", "w") as f:
    f.write("v 0 0 0\nv 1 " + "9" * (5 * 1024 * 1024) + "z 0\nv 0 1 0\nf 1 2 3\n")
PY

# Symlinks that leave the model's folder, and a material library that is a device
ln -sf ../../secret.txt "$bad/gltf/linked.bin"
ln -sf /etc/hostname "$bad/obj/linked.mtl"
# Under --confine: a model inside the folder that is a symlink to one outside
mkdir -p "$bad/confine/jail"
cp "$bad/confine/inside.yaml" "$bad/confine/output-escapes.yaml" "$bad/confine/model-escapes.yaml" "$bad/confine/jail/"
ln -sf ../../../secret.txt "$bad/confine/jail/teapot.bpt"

# A folder where a scene is expected, and a scene in a folder that cannot be searched
mkdir -p "$bad/scene/a-folder.yaml" "$bad/scene/locked"
cp "$bad/scene/valid.yaml" "$bad/scene/locked/scene.yaml"
chmod 000 "$bad/scene/locked"

# Frame folders for compare: one file numbered past the int range
mkdir -p "$bad/compare/test" "$bad/compare/reference"
cp "$bad/compare/pixel.png" "$bad/compare/test/f_99999999999.png"
cp "$bad/compare/pixel.png" "$bad/compare/reference/f_0001.png"

# A folder in the way of the frame --overwrite would write
mkdir -p "$bad/output/frames/frame_0001.png"

# Models that cannot be read
cp "$bad/gltf/missing-buffer.gltf" "$bad/gltf/unreadable.gltf"
chmod 000 "$bad/gltf/unreadable.gltf"
cp "$bad/obj/nan.obj" "$bad/obj/unreadable.obj"
chmod 000 "$bad/obj/unreadable.obj"
