#!/usr/bin/env python3
"""`arapedit session relink`: a session whose mesh was edited in place (one vertex nudged, as in
another tool) is refused with a way out, takes the edited mesh after a relink, and opens again;
a mesh with another vertex count is refused and the session left as it was."""
import os
import shutil
import subprocess
import sys


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def expect(condition, message, out):
    if not condition:
        sys.exit(f"FAILED: {message}:\n{out}")


def main():
    exe, assets, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in ("cactus.obj", "cactus.session.json", "bar.obj"):
        shutil.copy(os.path.join(assets, name), work)
    session = os.path.join(work, "cactus.session.json")
    mesh = os.path.join(work, "cactus.obj")
    rc, out = run(exe, "session", "info", session)
    expect(rc == 0 and "matches" in out, "the copied demo session does not open", out)

    # One vertex nudged: the fingerprint no longer matches, and the message names the relink.
    lines = open(mesh).read().split("\n")
    first = next(i for i, line in enumerate(lines) if line.startswith("v "))
    x, y, z = (float(t) for t in lines[first].split()[1:4])
    lines[first] = f"v {x + 0.01!r} {y!r} {z!r}"
    with open(mesh, "w") as f:
        f.write("\n".join(lines))
    rc, out = run(exe, "session", "info", session)
    expect(rc != 0 and "session relink" in out, "an edited mesh was not refused with the relink named", out)

    # Another vertex count: refused, the session untouched.
    before = open(session, "rb").read()
    rc, out = run(exe, "session", "relink", session, "--mesh", os.path.join(work, "bar.obj"))
    expect(rc != 0 and "the vertex count must match" in out, "a mesh of another vertex count was relinked", out)
    expect(open(session, "rb").read() == before, "a refused relink changed the session", out)

    rc, out = run(exe, "session", "relink", session, "--mesh", mesh)
    expect(rc == 0 and "relinked to" in out, "the relink failed", out)
    rc, out = run(exe, "session", "info", session)
    expect(rc == 0 and "matches" in out and "right arm tip" in out, "the relinked session does not open", out)
    rc, out = run(exe, "session", "relink", session, "--mesh", mesh)
    expect(rc == 0 and "nothing to do" in out, "a second relink did not say there was nothing to do", out)
    print("relink test passed")


if __name__ == "__main__":
    main()
