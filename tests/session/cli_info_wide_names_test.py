#!/usr/bin/env python3
"""`arapedit session info`: group names in wide characters (CJK: two terminal columns each) and
with combining marks still line the role column up."""
import json
import os
import shutil
import subprocess
import sys


def main():
    exe, assets, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    for name in ("cactus.obj", "cactus.session.json"):
        shutil.copy(os.path.join(assets, name), work)
    session = os.path.join(work, "cactus.session.json")
    with open(session, encoding="utf-8") as f:
        data = json.load(f)
    data["groups"][0]["name"] = "e\u0301te\u0301"  # été with combining accents: 3 columns
    data["groups"][1]["name"] = "\u53f3\u8155"     # 右腕 ("right arm"): 4 columns
    with open(session, "w", encoding="utf-8") as f:
        json.dump(data, f, ensure_ascii=False, indent=2)
    p = subprocess.run([exe, "session", "info", session], capture_output=True, text=True, encoding="utf-8")
    out = p.stdout + p.stderr
    want = ["  e\u0301te\u0301  anchor  154 vertices", "  \u53f3\u8155 movable 135 vertices"]
    lines = out.split("\n")
    if p.returncode != 0 or any(line not in lines for line in want):
        sys.exit("FAILED: the role column does not line up after wide or combining names:\n" + out)
    # A C1 control (CSI on 8-bit terminals) is shown escaped, not sent to the terminal.
    data["groups"][0]["name"] = "a\u009b2Jb"
    with open(session, "w", encoding="utf-8") as f:
        json.dump(data, f, ensure_ascii=False, indent=2)
    p = subprocess.run([exe, "session", "info", session], capture_output=True, text=True, encoding="utf-8")
    if p.returncode != 0 or "a\\u009b2Jb" not in p.stdout or "\u009b" in p.stdout:
        sys.exit("FAILED: a C1 control in a group name reached the terminal:\n" + p.stdout + p.stderr)
    print("wide and combining names line up; a C1 control is escaped")


if __name__ == "__main__":
    main()
