#!/usr/bin/env python3
"""Writes a skinned cylinder glTF for the skinning benchmark: RINGS x SEGMENTS vertices (default 251 x 100:
50,000 triangles), 6 joints in a chain up its height, each vertex weighted between its two nearest
joints, and a 2 s LINEAR animation bending every joint about Z (a swaying tentacle).
Usage: skinned_cylinder.py OUT.gltf [RINGS] [SEGMENTS]"""
import json, math, os, struct, sys

out = sys.argv[1]
rings = int(sys.argv[2]) if len(sys.argv) > 2 else 251
segments = int(sys.argv[3]) if len(sys.argv) > 3 else 100
height, radius, joints = 3.0, 0.25, 6
step = height / (joints - 1)

positions, normals, jw, ww, indices = [], [], [], [], []
for r in range(rings):
    y = height * r / (rings - 1)
    f = y / step
    j0 = min(int(f), joints - 2)
    w1 = min(max(f - j0, 0.0), 1.0)
    for s in range(segments):
        a = 2 * math.pi * s / segments
        positions += [radius * math.cos(a), y, radius * math.sin(a)]
        normals += [math.cos(a), 0.0, math.sin(a)]
        jw += [j0, j0 + 1, 0, 0]
        ww += [1 - w1, w1, 0.0, 0.0]
for r in range(rings - 1):
    for s in range(segments):
        a, b = r * segments + s, r * segments + (s + 1) % segments
        c, d = a + segments, b + segments
        indices += [a, c, b, b, c, d]

times = [k / 12 for k in range(25)]  # 2 s
rotations = []
for t in times:
    angle = 0.25 * math.sin(2 * math.pi * t / 2)
    rotations += [0.0, 0.0, math.sin(angle / 2), math.cos(angle / 2)]
ibm = []
for j in range(joints):
    ibm += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -j * step, 0, 1]

chunks = [struct.pack('<%df' % len(positions), *positions), struct.pack('<%df' % len(normals), *normals),
          struct.pack('<%dH' % len(jw), *jw), struct.pack('<%df' % len(ww), *ww), struct.pack('<%dI' % len(indices), *indices),
          struct.pack('<%df' % len(times), *times), struct.pack('<%df' % len(rotations), *rotations),
          struct.pack('<%df' % len(ibm), *ibm)]
views, offset = [], 0
for c in chunks:
    views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(c)})
    offset += len(c)
n = rings * segments
accessors = [
    {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": [-radius, 0, -radius], "max": [radius, height, radius]},
    {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
    {"bufferView": 2, "componentType": 5123, "count": n, "type": "VEC4"},
    {"bufferView": 3, "componentType": 5126, "count": n, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5125, "count": len(indices), "type": "SCALAR"},
    {"bufferView": 5, "componentType": 5126, "count": len(times), "type": "SCALAR", "min": [0], "max": [2]},
    {"bufferView": 6, "componentType": 5126, "count": len(times), "type": "VEC4"},
    {"bufferView": 7, "componentType": 5126, "count": joints, "type": "MAT4"}]
nodes = [{"name": "cylinder", "mesh": 0, "skin": 0}]
for j in range(joints):
    node = {"name": "joint%d" % j, "translation": [0, 0 if j == 0 else step, 0]}
    if j + 1 < joints:
        node["children"] = [j + 2]
    nodes.append(node)
gltf = {"asset": {"version": "2.0"}, "buffers": [{"uri": os.path.basename(out)[:-5] + ".bin", "byteLength": offset}],
        "bufferViews": views, "accessors": accessors,
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "JOINTS_0": 2, "WEIGHTS_0": 3}, "indices": 4}]}],
        "skins": [{"joints": list(range(1, joints + 1)), "inverseBindMatrices": 7}],
        "nodes": nodes, "scenes": [{"nodes": [0, 1]}], "scene": 0,
        "animations": [{"name": "sway", "channels": [{"sampler": 0, "target": {"node": j + 1, "path": "rotation"}} for j in range(joints)],
                        "samplers": [{"input": 5, "output": 6, "interpolation": "LINEAR"}]}]}
with open(out[:-5] + ".bin", "wb") as f:
    for c in chunks:
        f.write(c)
with open(out, "w") as f:
    json.dump(gltf, f)
print("%s: %d triangles, %d vertices, %d joints" % (out, len(indices) // 3, n, joints))
