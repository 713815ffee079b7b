#!/usr/bin/env python3
"""Samples Blender's Filmic base-contrast curves (its OCIO config's .spi1d LUTs, read from a Blender
installation; the LUTs are not shipped with keyray) at the knots of keyray's Filmic view
(src/core/view_transform.cpp): KNOTS values, uniform in the Filmic Log value, which keyray joins by a
monotone cubic (Fritsch-Carlson). Prints each curve's knots and the largest error of that spline against
every entry of the LUT, in 8-bit steps.
Usage: scripts/fit-filmic.py [/usr/share/blender/datafiles/colormanagement/filmic]"""
import math
import sys

folder = sys.argv[1] if len(sys.argv) > 1 else "/usr/share/blender/datafiles/colormanagement/filmic"
CURVES = {"base (Medium Contrast)": "filmic_to_0-70_1-03.spi1d", "High Contrast": "filmic_to_0.99_1-0075.spi1d",
          "Low Contrast": "filmic_to_0-48_1-09.spi1d"}
KNOTS = 33


def read_lut(path):
    values, inside = [], False
    for line in open(path):
        line = line.strip()
        if line == "{": inside = True
        elif line == "}": inside = False
        elif inside: values.append(float(line.split()[0]))
    return values


def lut_at(values, x):
    i = x * (len(values) - 1)
    a = min(int(i), len(values) - 2)
    return values[a] + (values[a + 1] - values[a]) * (i - a)


def tangents(y, h):
    """Fritsch-Carlson tangents, as in view_transform.cpp."""
    n = len(y)
    d = [(y[k + 1] - y[k]) / h for k in range(n - 1)]
    m = [d[0]] + [0.0 if d[k - 1] * d[k] <= 0 else (d[k - 1] + d[k]) / 2 for k in range(1, n - 1)] + [d[-1]]
    for k in range(n - 1):
        if d[k] == 0:
            m[k] = m[k + 1] = 0.0
            continue
        a, b = m[k] / d[k], m[k + 1] / d[k]
        if a * a + b * b > 9:
            t = 3 / math.sqrt(a * a + b * b)
            m[k], m[k + 1] = t * a * d[k], t * b * d[k]
    return m


def spline(y, m, h, x):
    k = min(int(x / h), len(y) - 2)
    t = (x - k * h) / h
    t2, t3 = t * t, t * t * t
    return (2 * t3 - 3 * t2 + 1) * y[k] + (t3 - 2 * t2 + t) * h * m[k] + (-2 * t3 + 3 * t2) * y[k + 1] + (t3 - t2) * h * m[k + 1]


for name, file in CURVES.items():
    values = read_lut(folder + "/" + file)
    h = 1 / (KNOTS - 1)
    y = [lut_at(values, k * h) for k in range(KNOTS)]
    m = tangents(y, h)
    worst = max(abs(spline(y, m, h, i / (len(values) - 1)) - v) for i, v in enumerate(values))
    print(f"{name}: {{" + ", ".join(f"{v:.6g}" for v in y) + f"}}\n  largest error {worst * 255:.3f} / 255")
