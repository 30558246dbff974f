#!/usr/bin/env python3
"""`arapedit deform --session` and `render --session --deformed` start from the pose saved beside
the session (format 1.1 "pose"), and --from-rest solves from rest as before; render takes a
session camera's up axis (format 1.1 "up"). The pose file is written here the way the editor
writes it: its deformed positions, from a first solve."""
import json
import os
import re
import shutil
import struct
import subprocess
import sys


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAILED: {' '.join(args)} exited with {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p.stdout + p.stderr


def iterations(out):
    m = re.search(r"(converged|capped) after (\d+) iteration", out)
    if not m:
        sys.exit(f"FAILED: no iteration count in:\n{out}")
    return int(m.group(2))


def main():
    exe, assets, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in ("cactus.obj", "cactus.session.json"):
        shutil.copy(os.path.join(assets, name), work)
    session = os.path.join(work, "cactus.session.json")
    posed = os.path.join(work, "posed.obj")
    from_rest = iterations(run(exe, "deform", "--session", session, "-o", posed))

    # The pose file: header line, then x y z per vertex as little-endian doubles.
    vertices = [tuple(float(x) for x in line.split()[1:4]) for line in open(posed) if line.startswith("v ")]
    values = b"".join(struct.pack("<3d", *v) for v in vertices)
    with open(os.path.join(work, "cactus.pose"), "wb") as f:
        f.write(f"arapedit-pose 1 {len(vertices)}\n".encode() + values)
    with open(session) as f:
        text = f.read()
    text = text.replace('"version": "1.0"', '"version": "1.1"')
    # (The editor writes "pose" after "groups"; any key order is read.)
    text = text.replace('\n  "groups": [', f'\n  "pose": {{"path": "cactus.pose", "hash": "{fnv1a64(values):016x}"}},\n  "groups": [', 1)
    with open(session, "w") as f:
        f.write(text)

    out = run(exe, "session", "info", session)
    if "pose: " + os.path.join(work, "cactus.pose") not in out or "matches" not in out:
        sys.exit(f"FAILED: session info does not name the matching pose:\n{out}")
    # Hand-written without "converged": the editor would solve on from it, and says so.
    if "not saved converged" not in out:
        sys.exit(f"FAILED: session info does not say the pose was not saved converged:\n{out}")
    # A claim about another session (edited since) reads as not converged, and says why.
    claimed = text.replace('"hash": "%016x"}' % fnv1a64(values),
                           '"hash": "%016x", "converged": {"session_hash": "0123456789abcdef"}}' % fnv1a64(values))
    claimed = claimed.replace('"version": "1.1"', '"version": "1.2"')
    other = os.path.join(work, "claimed.session.json")
    with open(other, "w") as f:
        f.write(claimed.replace('"path": "cactus.pose"', '"path": "' + os.path.join(work, "cactus.pose") + '"'))
    out = run(exe, "session", "info", other)
    if "not saved converged" not in out or "pose.converged: the session was edited since" not in out:
        sys.exit(f"FAILED: another session's claim was taken, or dropped without a word:\n{out}")
    # The pose file is an input: no output may replace it (export-constraints writes *.txt only).
    with open(os.path.join(work, "cactus.pose"), "rb") as f:
        pose_bytes = f.read()
    p = subprocess.run([exe, "session", "export-constraints", session, "-o", os.path.join(work, "cactus.pose")],
                       capture_output=True, text=True)
    with open(os.path.join(work, "cactus.pose"), "rb") as f:
        kept = f.read() == pose_bytes
    if p.returncode == 0 or "name it *.txt" not in p.stderr or not kept:
        sys.exit(f"FAILED: export-constraints over the session's pose file was not refused:\n{p.stdout}{p.stderr}")

    out = run(exe, "deform", "--session", session, "-o", posed)
    if "start: the session's saved pose" not in out:
        sys.exit(f"FAILED: deform did not start from the saved pose:\n{out}")
    warm = iterations(out)
    if warm > 3 or warm >= from_rest:
        sys.exit(f"FAILED: from the saved pose {warm} iterations, from rest {from_rest}")
    out = run(exe, "deform", "--session", session, "-o", posed, "--from-rest")
    if "start:" in out or iterations(out) != from_rest:
        sys.exit(f"FAILED: --from-rest did not solve from rest ({iterations(out)} iterations, {from_rest} before)")
    out = run(exe, "render", "--session", session, "--deformed", "-o", os.path.join(work, "shot.png"),
              "--size", "160x120")
    if "start: the session's saved pose" not in out:
        sys.exit(f"FAILED: render --deformed did not start from the saved pose:\n{out}")

    # The session's camera says Z up: render takes it unless --up says otherwise.
    with open(session) as f:
        doc = json.load(f)
    doc["camera"] = {"target": [0, 0, 0.5], "yaw_degrees": 30, "pitch_degrees": 20, "distance": 4,
                     "fov_degrees": 40, "up": "z"}
    with open(session, "w") as f:
        json.dump(doc, f)
    shot = os.path.join(work, "z.png")
    if " --up z" not in run(exe, "render", "--session", session, "-o", shot, "--size", "160x120"):
        sys.exit("FAILED: render --session did not take the session camera's up axis z")
    if " --up z" in run(exe, "render", "--session", session, "-o", shot, "--size", "160x120", "--up", "y"):
        sys.exit("FAILED: --up y did not override the session camera's up axis")

    # A pose file from another save (its bytes changed) is a warning, and the solve starts from rest.
    with open(os.path.join(work, "cactus.pose"), "r+b") as f:
        f.seek(40)
        f.write(b"\x01")
    out = run(exe, "deform", "--session", session, "-o", posed)
    if "from another save" not in out or "the pose is solved from rest" not in out:
        sys.exit(f"FAILED: no warning about the damaged pose file:\n{out}")
    if iterations(out) != from_rest:
        sys.exit(f"FAILED: with a damaged pose file {iterations(out)} iterations, from rest {from_rest}")

    def pose_with(vertex_values, count):
        data = b"".join(struct.pack("<3d", *v) for v in vertex_values)
        with open(os.path.join(work, "cactus.pose"), "wb") as f:
            f.write(f"arapedit-pose 1 {count}\n".encode() + data)
        with open(session) as f:
            doc = json.load(f)
        doc["pose"]["hash"] = f"{fnv1a64(data):016x}"
        with open(session, "w") as f:
            json.dump(doc, f)

    # A pose for another mesh is told by its header, whatever its size; the warning names the
    # session and the field.
    pose_with(vertices[:-1], len(vertices) - 1)
    out = run(exe, "deform", "--session", session, "-o", posed)
    expected = f"the pose is for {len(vertices) - 1} vertices, the mesh has {len(vertices)}"
    if expected not in out or session + ': its pose ("pose"."path")' not in out:
        sys.exit(f"FAILED: a pose for another vertex count was not told as such:\n{out}")
    # Finite but absurd (1e300: the energy's squares overflow) is damage: solved from rest, not an error.
    far = list(vertices)
    far[100] = (1e300, 0.0, 0.0)
    pose_with(far, len(far))
    out = run(exe, "deform", "--session", session, "-o", posed)
    if "over a million times the mesh's size" not in out or iterations(out) != from_rest:
        sys.exit(f"FAILED: a pose with a vertex at 1e300 did not fall back to rest:\n{out}")
    print(f"saved pose: {warm} iterations, from rest {from_rest}; --from-rest, a damaged pose file, one for "
          f"another mesh and one with a vertex at 1e300 solve from rest")


main()
