#!/usr/bin/env python3
"""CTest scene.large_obj: `large_obj_test.py KEYRAY WORKDIR`. Writes a 1 M triangle sphere without normals,
validates a scene that smooths it, and checks the progress lines: on stderr with KEYRAY_PROGRESS=1, none
when stderr is not a terminal and progress is not asked for (ctest's case, so test output stays clean)."""

import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    keyray, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    obj = os.path.join(work, "sphere.obj")
    if not os.path.exists(obj):
        subprocess.run([sys.executable, os.path.join(HERE, "make_sphere_obj.py"), obj, "1000000"], check=True)
    scene = os.path.join(work, "scene.yaml")
    with open(scene, "w") as f:
        f.write("keyray: 1\nobjects:\n  - {name: ball, shape: {type: mesh, file: sphere.obj, smooth: 30}}\n")

    def validate(progress):
        env = dict(os.environ)
        env.pop("KEYRAY_PROGRESS", None)
        if progress is not None:
            env["KEYRAY_PROGRESS"] = progress
        start = time.time()
        run = subprocess.run([keyray, "validate", scene], env=env, capture_output=True, text=True)
        print("keyray validate, KEYRAY_PROGRESS=%s: exit %d, %.2f s" % (progress, run.returncode, time.time() - start))
        if run.returncode != 0:
            sys.exit("validate failed:\n" + run.stdout + run.stderr)
        return run.stderr

    failures = []
    lines = [line for line in validate("1").splitlines() if line.startswith("reading ")]
    print("\n".join(lines))
    if not lines or lines[-1] != "reading sphere.obj: 1.0 M triangles, 100 %":
        failures.append("KEYRAY_PROGRESS=1: expected progress lines ending 'reading sphere.obj: 1.0 M triangles, 100 %'")
    if len(lines) > 11:
        failures.append("KEYRAY_PROGRESS=1: expected a line per 10 %%, got %d lines" % len(lines))
    for progress in (None, "0"):
        quiet = validate(progress)
        if "reading " in quiet:
            failures.append("KEYRAY_PROGRESS=%s: expected no progress on a stderr that is not a terminal, got:\n%s" % (progress, quiet))
    if failures:
        sys.exit("\n".join(failures))


if __name__ == "__main__":
    main()
