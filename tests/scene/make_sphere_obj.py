#!/usr/bin/env python3
"""Writes a finely tessellated UV sphere as an OBJ without normals (the large-mesh test and the load-time
measurements of docs/PERFORMANCE.md): `make_sphere_obj.py OUT.obj [TRIANGLES]`, about a million
triangles by default. The numbers are printed with 6 decimals, as exporters do."""

import math
import sys


def main():
    out = sys.argv[1]
    wanted = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    # 2 * slices * (stacks - 1) triangles: rings of quads, a fan at each pole
    stacks = max(3, int(math.sqrt(wanted / 4)))
    slices = max(3, wanted // (2 * (stacks - 1)))
    lines = ["# UV sphere: %d slices, %d stacks, no normals" % (slices, stacks), "v 0 1 0"]
    for i in range(1, stacks):
        theta = math.pi * i / stacks
        y, r = math.cos(theta), math.sin(theta)
        for j in range(slices):
            phi = 2 * math.pi * j / slices
            lines.append("v %.6f %.6f %.6f" % (r * math.cos(phi), y, r * math.sin(phi)))
    lines.append("v 0 -1 0")
    bottom = 2 + (stacks - 1) * slices  # 1-based index of the south pole

    def ring(i, j):  # 1-based index of vertex j of ring i (1 .. stacks-1)
        return 2 + (i - 1) * slices + j % slices

    for j in range(slices):
        lines.append("f 1 %d %d" % (ring(1, j + 1), ring(1, j)))
    for i in range(1, stacks - 1):
        for j in range(slices):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            lines.append("f %d %d %d" % (a, b, c))
            lines.append("f %d %d %d" % (a, c, d))
    for j in range(slices):
        lines.append("f %d %d %d" % (bottom, ring(stacks - 1, j), ring(stacks - 1, j + 1)))
    with open(out, "w") as f:
        f.write("\n".join(lines))
        f.write("\n")
    print("%s: %d triangles" % (out, 2 * slices * (stacks - 1)))


if __name__ == "__main__":
    main()
