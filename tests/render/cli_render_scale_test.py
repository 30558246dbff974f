#!/usr/bin/env python3
"""`arapedit render` on meshes of sizes float cannot draw as they are, and with vertices no
triangle uses.

GL draws in float: a bar 1e-50 or 1e50 long showed no mesh, or flat grey, or was refused. The
command draws such meshes in a frame divided by a power of ten, so the bar at 1e-50, 1e-20 and
1e50 gives one picture (the same PNG bytes). A vertex no triangle uses changes nothing in the
picture of an ordinary mesh, wherever it lies (1e200 away it had refused the picture).

  cli_render_scale_test.py ARAPEDIT ASSETS_DIR OUT_DIR
"""
import os
import subprocess
import sys


def scaled_obj(source, factor, path, extra_vertex=None):
    with open(source) as f, open(path, "w") as out:
        for line in f:
            parts = line.split()
            if parts and parts[0] == "v":
                out.write("v " + " ".join(repr(float(x) * factor) for x in parts[1:4]) + "\n")
            else:
                out.write(line)
        if extra_vertex is not None:  # after the faces: referenced by none of them
            out.write("v %r %r %r\n" % extra_vertex)


def render(exe, mesh, png):
    p = subprocess.run([exe, "render", mesh, "-o", png, "--size", "160x120"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAILED: render {mesh} exited {p.returncode}:\n{p.stdout}{p.stderr}")
    with open(png, "rb") as f:
        return f.read()


def main():
    exe, assets, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    bar = os.path.join(assets, "bar.obj")
    shots = {}
    for factor in (1e-50, 1e-20, 1e50):
        mesh = os.path.join(out, f"bar_{factor:g}.obj")
        scaled_obj(bar, factor, mesh)
        shots[factor] = render(exe, mesh, mesh + ".png")
    if len(set(shots.values())) != 1:
        sys.exit("FAILED: the bar scaled by 1e-50, 1e-20 and 1e50 gave different pictures")
    plain = render(exe, bar, os.path.join(out, "bar.png"))
    for name, vertex in (("inside", (0.1, 0.1, 0.1)), ("far", (1e200, 1e200, 1e200))):
        mesh = os.path.join(out, f"bar_stray_{name}.obj")
        scaled_obj(bar, 1.0, mesh, vertex)
        if render(exe, mesh, mesh + ".png") != plain:
            sys.exit(f"FAILED: a vertex no triangle uses ({name}: {vertex}) changed the bar's picture")
    print("render scale test passed: 1e-50 / 1e-20 / 1e50 alike, stray vertices change nothing")


if __name__ == "__main__":
    main()
