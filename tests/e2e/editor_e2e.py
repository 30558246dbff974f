#!/usr/bin/env python3
"""End-to-end tests of the arapedit editor in a real X server (Xvfb).

Every input comes from the X server through xdotool, as a person's would: no test-only code
path drives the UI. The editor only *reports* where things are (--debug-status FILE: widget
rectangles, the gizmo's screen layout, a probe vertex's pixel) so the test knows where to click.

  edit:     click a vertex, make a movable group, drag the gizmo's X axis, Ctrl+S (save as,
            Enter), then check the saved session (translation along x only) and that the
            screen changed where the arm is.
  recovery: make an edit, wait for the autosave (session and pose), kill -9 the editor, start it
            again, restore the recovery file, check the edit and its pose are back, quit without
            saving (recovery files removed).
  sr-arap, history-click: poses left converged come back exactly (see their docstrings).
  cap-one:  a session with an iteration cap of 1 and a saved pose shows the solve's iterate.
  unsaved-pose: a save made mid-solve leaves unsaved work once the solve moves on; the demo
            is not modified by activating a group.
  first-answer: a move and its inverse during the opened file's first solve leave unsaved work.
  stop-signal: SIGTERM quits without asking, removing the lock or keeping the unsaved work.
  typing:   Ctrl+A and a name typed after it, reaching the editor in one batch, all kept.
  brush:    a brush stroke's one 200 px jump selects the swept band, not two circles.
  colour:   the distortion view, left and shown again on the same pose, shows the same colours.

Run in an X server; CTest uses a private Xvfb: with_xvfb.py -- editor_e2e.py --arapedit BIN --out DIR [--only PART]
Needs xdotool and ImageMagick's `import`. Python standard library only.
"""
import argparse
import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import time

SCREEN = (1600, 1000)


class Failure(Exception):
    pass


# A pose put back unconverged (a restore of work autosaved mid-solve, say) is where the solve
# restarts: it settles a few steps away (3e-5 of the cactus's displacement sum), against 3.5%
# from the wrong start. Poses left converged come back exactly.
UNDO_POSE_DRIFT = 1e-3


def drift(a, b):
    """Relative difference of two poses' displacement sums (debug status "pose")."""
    return abs(a["displacement_sum"] - b["displacement_sum"]) / b["displacement_sum"]


def log(msg):
    print(f"[e2e {time.strftime('%H:%M:%S')}] {msg}", flush=True)


def xdotool(*args):
    subprocess.run(["xdotool", *[str(a) for a in args]], check=True)


def type_text(text):
    """TEXT typed into the focused field. Quick keystrokes: the typing part proves the editor keeps
    every character of a burst, and the file paths typed here run to hundreds of characters."""
    xdotool("type", "--delay", "8", "--", text)


def screenshot(path):
    subprocess.run(["import", "-window", "root", "-depth", "8", path], check=True)


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    # P6 header: magic, width, height, maxval, each separated by whitespace (no comments here).
    parts = []
    i = 0
    while len(parts) < 4:
        while data[i:i + 1].isspace():
            i += 1
        j = i
        while not data[j:j + 1].isspace():
            j += 1
        parts.append(data[i:j])
        i = j
    i += 1
    if parts[0] != b"P6" or int(parts[3]) != 255:
        raise Failure(f"{path}: expected an 8-bit binary PPM, got {parts[0]!r} maxval {parts[3]!r}")
    return int(parts[1]), int(parts[2]), data[i:]


def changed_pixels(a_path, b_path, box, threshold=40):
    """Pixels in box (x0, y0, x1, y1) whose largest channel difference exceeds threshold."""
    wa, ha, a = read_ppm(a_path)
    wb, hb, b = read_ppm(b_path)
    if (wa, ha) != (wb, hb):
        raise Failure("screenshots differ in size")
    x0, y0, x1, y1 = [int(round(v)) for v in box]
    x0, y0 = max(x0, 0), max(y0, 0)
    x1, y1 = min(x1, wa), min(y1, ha)
    count = 0
    for y in range(y0, y1):
        row = y * wa * 3
        for x in range(x0, x1):
            k = row + 3 * x
            if max(abs(a[k] - b[k]), abs(a[k + 1] - b[k + 1]), abs(a[k + 2] - b[k + 2])) > threshold:
                count += 1
    return count


def cactus_session_folder(out, name):
    """A fresh folder OUT/NAME holding copies of the project's cactus mesh and session."""
    work = os.path.join(out, name)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    assets = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "assets")
    for file_name in ("cactus.obj", "cactus.session.json"):
        shutil.copy(os.path.join(assets, file_name), work)
    return work


class Editor:
    def __init__(self, exe, workdir, state_dir, name, extra=()):
        self.status_path = os.path.join(workdir, f"{name}.status.json")
        if os.path.exists(self.status_path):
            os.remove(self.status_path)
        self.log_path = os.path.join(workdir, f"{name}.log")
        self.log_file = open(self.log_path, "w")
        cmd = [exe, "--state-dir", state_dir, "--debug-status", self.status_path,
               "--window", f"{SCREEN[0]}x{SCREEN[1]}", *extra]
        log("start: " + " ".join(cmd))
        self.proc = subprocess.Popen(cmd, cwd=workdir, stdout=self.log_file, stderr=subprocess.STDOUT)
        self.origin = (0, 0)

    def status(self):
        try:
            with open(self.status_path) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None

    def wait(self, what, predicate, timeout=20.0):
        deadline = time.time() + timeout
        last = None
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise Failure(f"editor exited (code {self.proc.returncode}) while waiting for {what}; "
                              f"log:\n{open(self.log_path).read()}")
            s = self.status()
            if s is not None:
                last = s
                try:
                    if predicate(s):
                        return s
                except (KeyError, IndexError, TypeError):
                    pass
            time.sleep(0.1)
        raise Failure(f"timed out waiting for {what}; last status: {json.dumps(last)[:3000]}")

    def ready(self):
        s = self.wait("the editor to start", lambda s: s["frame"] > 3 and "probe" in s and s["modal"] == "", 30.0)
        self.focus(s)
        return s

    def focus(self, s):
        """Without a window manager nobody gives the new window the input focus; GLFW (and so
        Dear ImGui) reads the cursor only while the window is focused."""
        self.origin = (s["window"]["x"], s["window"]["y"])
        try:
            xdotool("search", "--sync", "--name", " - arapedit$", "windowfocus", "--sync")
        except subprocess.CalledProcessError:
            pass

    def settled(self):
        return self.wait("the solver to settle", lambda s: s["solver"]["phase"] in ("converged", "capped", "empty")
                         and s["solver"]["generation"] == s["solver"]["posted_generation"], 30.0)

    def frames(self, n=2, timeout=10.0):
        """Waits until the editor has drawn n more frames (a loaded machine may draw 3 a second)."""
        if self.proc.poll() is not None:
            return  # it quit (e.g. after Ctrl+Q): the caller checks the exit code
        s = self.status()
        start = s["frame"] if s else 0
        try:
            self.wait(f"{n} frames", lambda s: s["frame"] >= start + n, timeout)
        except Failure:
            if self.proc.poll() is None:
                raise

    def at(self, p):
        return int(round(p[0] + self.origin[0])), int(round(p[1] + self.origin[1]))

    def move(self, p):
        x, y = self.at(p)
        xdotool("mousemove", x, y)
        self.frames(2)

    def click(self, p):
        self.move(p)
        xdotool("click", 1)
        self.frames(2)

    def click_widget(self, name):
        # A popup is laid out over its first frames (auto-resize, centring): wait until the
        # widget stays put for two reads before clicking it.
        r = self.wait(f"widget {name}", lambda s: name in s["widgets"])["widgets"][name]
        for _ in range(20):
            self.frames(2)
            again = self.wait(f"widget {name}", lambda s: name in s["widgets"])["widgets"][name]
            if again == r:
                break
            r = again
        self.click(((r[0] + r[2]) / 2, (r[1] + r[3]) / 2))

    def drag(self, start, end, steps=16, during=None):
        """A left-button drag; `during()` is called halfway, the button still held."""
        self.move(start)
        xdotool("mousedown", 1)
        self.frames(2)
        for i in range(1, steps + 1):
            t = i / steps
            x, y = self.at((start[0] + t * (end[0] - start[0]), start[1] + t * (end[1] - start[1])))
            xdotool("mousemove", x, y)
            time.sleep(0.04)
            if during and i == steps // 2:
                during()
        self.frames(2)
        xdotool("mouseup", 1)
        self.frames(2)

    def open_file(self, path):
        """Ctrl+O, the path typed into the open dialog's name field, Enter."""
        self.enter_in_dialog("ctrl+o", "Open mesh or session", path)

    def expect_exit(self, after):
        """Waits for the editor to exit by itself (after Ctrl+Q, say) with code 0."""
        code = self.proc.wait(timeout=15)
        if code != 0:
            raise Failure(f"the editor exited with {code} after {after}")

    def enter_in_dialog(self, shortcut, title, path):
        """The shortcut that opens the file dialog `title`, the path typed into its name field, Enter."""
        self.key(shortcut)
        self.wait(f"the dialog '{title}'", lambda s: s["modal"] == title)
        self.key("ctrl+a")
        type_text(path)
        self.frames(3)
        self.key("Return")

    def key(self, combo):
        # Held for a few frames, as a person's key press is (quick taps are tested apart).
        xdotool("keydown", combo)
        self.frames(2)
        xdotool("keyup", combo)
        self.frames(1)

    def park_mouse(self):
        """Over the status bar: no hover ring in the 3D view."""
        self.move((SCREEN[0] / 2, SCREEN[1] - 8))

    def move_arm_along_y(self, amount):
        """Activates the cactus's arm group (group 1) and moves it by G, Y, the typed amount, Enter."""
        self.click_widget("group.1")
        self.wait("the arm's group active", lambda s: s["active_group"] == 1)
        self.key("g")
        self.key("y")
        type_text(amount)
        self.key("Return")

    def close(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self.log_file.close()


def select_and_make_group(ed, use_shortcut):
    s0 = ed.settled()
    groups_before = len(s0["groups"])
    probe = s0["probe"]["pixel"]
    log(f"click vertex {s0['probe']['vertex']} at {probe}")
    ed.click(probe)
    ed.wait("one selected vertex", lambda s: s["selected"] == 1)
    if use_shortcut:
        ed.key("ctrl+g")
    else:
        ed.click_widget("group.new_movable")
    s = ed.wait("the new movable group and its gizmo",
                lambda s: len(s["groups"]) == groups_before + 1 and "gizmo" in s
                and s["groups"][s["active_group"]]["role"] == "movable")
    group = s["groups"][s["active_group"]]
    log(f"made group '{group['name']}' ({group['vertices']} vertex)")
    return s, group["name"], probe


def drag_x_axis(ed, s, group_name, pixels=150, during=None):
    """Drags the X arrow; returns the cursor's end point and the translation before the drag."""
    before = next(g for g in s["groups"] if g["name"] == group_name)["translation"]
    axis = s["gizmo"]["X axis"]
    if not axis["visible"]:
        raise Failure("the X axis handle is not visible in the default view")
    a, b = axis["from"], axis["to"]
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    d = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
    start = (a[0] + 0.6 * (b[0] - a[0]), a[1] + 0.6 * (b[1] - a[1]))
    end = (start[0] + pixels * d[0], start[1] + pixels * d[1])
    log(f"drag the X axis from {start} to {end}")
    ed.drag(start, end, during=during)

    def moved(s):
        g = next(g for g in s["groups"] if g["name"] == group_name)
        return g["translation"][0] > before[0] + 0.05

    s = ed.wait("the group to move along x", moved)
    g = next(g for g in s["groups"] if g["name"] == group_name)
    log(f"translation before the drag: {before}, after: {g['translation']}")
    return end, before


def saved_group(path, name):
    with open(path) as f:
        session = json.load(f)
    for g in session["groups"]:
        if g["name"] == name:
            return g
    raise Failure(f"{path} has no group '{name}'")


def test_edit(exe, out):
    work = os.path.join(out, "edit")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    state = os.path.join(work, "state")
    # A small drag budget, so the 5k-triangle cactus is drawn simplified while dragging.
    budget = 1500
    ed = Editor(exe, work, state, "edit", extra=("--drag-triangles", str(budget)))
    try:
        ed.ready()
        ed.park_mouse()
        ed.settled()
        s = ed.wait("the simplified drag surface", lambda s: s["simplified_faces"] > 0)
        if s["drawing_simplified"] or not 0 < s["simplified_faces"] <= budget:
            raise Failure(f"before any drag: {s['simplified_faces']} simplified triangles, drawn: "
                          f"{s['drawing_simplified']} (budget {budget})")
        time.sleep(0.4)
        rest_shot = os.path.join(work, "rest.ppm")
        screenshot(rest_shot)

        s, name, probe = select_and_make_group(ed, use_shortcut=False)
        # Quick taps, pressed and released between two frames as xdotool sends them: Dear ImGui
        # 1.86 alone never saw them (quick_input_events holds the release for a frame).
        groups = len(s["groups"])
        xdotool("key", "ctrl+z")
        ed.wait("a quick Ctrl+Z undoing the new group", lambda s: len(s["groups"]) == groups - 1)
        xdotool("key", "ctrl+shift+z")
        s = ed.wait("a quick Ctrl+Shift+Z redoing it",
                    lambda s: len(s["groups"]) == groups and s["active_group"] >= 0
                    and s["groups"][s["active_group"]]["name"] == name)
        # Two taps in one go (xdotool sends all eight events at once): two undos, then two redos.
        xdotool("key", "ctrl+z", "ctrl+z")
        ed.wait("two quick Ctrl+Z: the group and the vertex selection undone",
                lambda s: len(s["groups"]) == groups - 1 and s["selected"] == 0)
        xdotool("key", "ctrl+shift+z", "ctrl+shift+z")
        s = ed.wait("two quick Ctrl+Shift+Z redoing both",
                    lambda s: len(s["groups"]) == groups and s["active_group"] >= 0
                    and s["groups"][s["active_group"]]["name"] == name)
        # A box drag sent in one burst (the press and the moves within one frame, as on a slow
        # frame): the box starts where the button went down. It had started where the cursor
        # had got to, an empty box that cleared the selection.
        history = ed.status()["history"]  # entries in the undo stack
        selected_before = ed.status()["selected"]
        ed.move((600, 250))
        ed.key("b")
        ed.wait("the box tool armed", lambda s: s["box_armed"])
        corners = [ed.at(p) for p in ((600, 250), (700, 350), (800, 450), (900, 600), (1000, 700))]
        xdotool("mousemove", *corners[0], "mousedown", "1", *sum((["mousemove", *c] for c in corners[1:]), []))
        ed.frames(2)
        xdotool("mouseup", "1")
        s = ed.wait("the burst box selection", lambda s: s["history"] == history + 1)
        if s["selected"] < 50:
            raise Failure(f"a box drag sent in one burst selected {s['selected']} vertices")
        log(f"a box drag sent in one burst selected {s['selected']} vertices")
        xdotool("key", "ctrl+z")
        s = ed.wait("the box selection undone", lambda s: s["selected"] == selected_before and s["active_group"] >= 0
                    and s["groups"][s["active_group"]]["name"] == name)
        mid_drag = {}

        def check_mid_drag():
            mid_drag.update(ed.wait("the simplified surface while dragging", lambda s: s["drawing_simplified"]))
            # The HUD reads out the drag so far, as Blender's header does.
            text = ed.wait("the drag's readout", lambda s: s.get("gizmo_drag_text", "").startswith("Move X: ")
                           and "(distance 0)" not in s["gizmo_drag_text"])["gizmo_drag_text"]
            log(f"mid-drag HUD: {text}")

        before_move = ed.settled()
        before_move_pose = before_move["pose"]
        if before_move["solver"]["phase"] != "converged":
            raise Failure(f"the solve before the move ended {before_move['solver']['phase']}, not converged")
        end, before = drag_x_axis(ed, s, name, during=check_mid_drag)
        log(f"mid-drag the editor drew {mid_drag['simplified_faces']} of {mid_drag['faces']} triangles")
        ed.frames(2)
        if ed.status()["drawing_simplified"]:
            raise Failure("the simplified surface is still drawn after the drag ended")

        # Mid-drag, Delete leaves the dragged group alone (it once freed the group the drag was
        # writing to: a heap corruption), and Esc puts it back where the drag found it.
        s = ed.settled()
        groups_before = len(s["groups"])
        posed = next(g for g in s["groups"] if g["name"] == name)["translation"]

        def delete_then_cancel():
            moved = next(g for g in ed.status()["groups"] if g["name"] == name)["translation"]
            if moved == posed:
                raise Failure("the second drag did not take the gizmo (the group has not moved mid-drag)")
            ed.key("Delete")
            ed.key("Escape")

        axis = s["gizmo"]["X axis"]
        a, b = axis["from"], axis["to"]
        ed.drag((a[0] + 0.6 * (b[0] - a[0]), a[1] + 0.6 * (b[1] - a[1])),
                (a[0] + 1.2 * (b[0] - a[0]), a[1] + 1.2 * (b[1] - a[1])), during=delete_then_cancel)
        s = ed.settled()
        if len(s["groups"]) != groups_before:
            raise Failure(f"Delete during a gizmo drag changed the groups: {groups_before} -> {len(s['groups'])}")
        after = next(g for g in s["groups"] if g["name"] == name)["translation"]
        if any(abs(after[k] - posed[k]) > 1e-12 for k in range(3)):
            raise Failure(f"Esc during the drag left the group at {after}, not where the drag found it: {posed}")
        log(f"Delete and Esc mid-drag: {len(s['groups'])} groups, translation back at {after}")

        # Undo and redo come back to the pose that was on screen, not to a fresh solve's (ARAP
        # has several minima; the solve restarts from the pose the history kept).
        posed_pose = s["pose"]
        ed.key("ctrl+z")
        s = ed.wait("the move undone", lambda s: next(g for g in s["groups"] if g["name"] == name)["translation"][0]
                    < posed[0] - 0.05)
        undone_pose = ed.settled()["pose"]
        ed.key("ctrl+shift+z")
        ed.wait("the move redone", lambda s: next(g for g in s["groups"] if g["name"] == name)["translation"] == posed)
        redone_pose = ed.settled()["pose"]
        log(f"pose displacement sums: before the move {before_move_pose['displacement_sum']:.9g}, posed "
            f"{posed_pose['displacement_sum']:.9g}, undone {undone_pose['displacement_sum']:.9g} (drift "
            f"{drift(undone_pose, before_move_pose):.2e}), redone {redone_pose['displacement_sum']:.9g} (drift "
            f"{drift(redone_pose, posed_pose):.2e})")
        # Without the kept pose the undo's solve, started from the moved pose, had stopped 3.5%
        # away on the cactus (801.4 against 774.1).
        # Both were left converged: they come back as they were, bit for bit.
        if undone_pose["hash"] != before_move_pose["hash"]:
            raise Failure("undo came back to another pose than the one before the move")
        if redone_pose["hash"] != posed_pose["hash"]:
            raise Failure("redo came back to another pose than the one it left")

        ed.key("ctrl+s")
        ed.wait("the save dialog", lambda s: s["modal"] == "Save session as")
        ed.key("Return")
        s = ed.wait("the session to be saved", lambda s: s["saves"] == 1 and not s["modified"])
        saved = s["document"]
        log(f"saved {saved}")
        if os.path.dirname(saved) != work or not os.path.exists(saved):
            raise Failure(f"expected the session in {work}, got {saved}")
        g = saved_group(saved, name)
        t = g["translation"]
        log(f"saved translation of '{name}': {t} (before the drag: {before})")
        dx, dy, dz = t[0] - before[0], t[1] - before[1], t[2] - before[2]
        if not (dx > 0.05 and abs(dy) < 1e-9 and abs(dz) < 1e-9):
            raise Failure(f"saved translation {t} is not the pose before the drag {before} moved along +x")
        if not os.path.exists(os.path.join(work, "cactus.mesh.obj")):
            raise Failure("the demo mesh was not saved beside the session")
        with open(saved) as f:
            saved_json = json.load(f)
        pose_file = os.path.join(work, "cactus.pose")
        if saved_json.get("version") != "1.3" or saved_json.get("pose", {}).get("path") != "cactus.pose" \
                or not os.path.exists(pose_file):
            raise Failure(f"the pose was not saved beside the session: {saved_json.get('pose')}")
        if "converged" not in saved_json["pose"]:
            raise Failure(f"the pose was saved settled but not as converged: {saved_json['pose']}")
        info = subprocess.run([exe, "session", "info", saved], capture_output=True, text=True).stdout
        if "saved converged (energy " not in info:
            raise Failure(f"session info does not say the saved pose is converged:\n{info}")

        # Save as into a folder that does not exist: said in the dialog, which stays open with
        # the keyboard in its name field, so the corrected name can be typed at once.
        missing = os.path.join(work, "no-such-folder", "x.session.json")
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", missing)
        s = ed.wait("the missing folder said in the dialog",
                    lambda s: "No such folder" in s["dialog_refusal"] and s["modal"] == "Save session as")
        log(f"Save as into a missing folder: {s['dialog_refusal']}")
        corrected = os.path.join(work, "corrected.session.json")
        ed.key("ctrl+a")
        type_text(corrected)
        ed.wait("the corrected name typed into the name field", lambda s: s["dialog_file_name"] == corrected)
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        log("the corrected name, typed straight after the refusal, went into the name field")
        # Open of a file that is not there: said in the dialog too, which stays on its folder.
        ed.enter_in_dialog("ctrl+o", "Open mesh or session", os.path.join(work, "no-such-mesh.obj"))
        s = ed.wait("the missing file said in the dialog",
                    lambda s: "No such file" in s["dialog_refusal"] and s["modal"] == "Open mesh or session")
        log(f"Open of a missing file: {s['dialog_refusal']}")
        # Escape with the Recent files list down closes the list, not the dialog.
        if "dialog.recent" not in s["widgets"]:
            raise Failure("the Open dialog has no Recent files list after a save")
        ed.click_widget("dialog.recent")
        ed.wait("the Recent files list down", lambda s: s["dialog_recent_open"])
        ed.key("Escape")
        ed.wait("the Recent files list closed", lambda s: not s["dialog_recent_open"])
        ed.frames(3)
        if ed.status()["modal"] != "Open mesh or session":
            raise Failure("Escape on the Recent files list closed the whole dialog")
        log("Escape on the Recent files list closed the list; the dialog stayed")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        # Ctrl+G with nothing selected: what to do, in the status bar, not an error box to dismiss.
        ed.wait("nothing selected", lambda s: s["selected"] == 0)
        ed.key("ctrl+g")
        s = ed.wait("the status bar's advice", lambda s: "Select vertices first" in s["notice"])
        ed.frames(3)
        if ed.status()["modal"] != "" or ed.status()["errors"]:
            raise Failure("Ctrl+G with nothing selected opened an error box")
        log(f"Ctrl+G with nothing selected: {s['notice']}")

        # A Save as that fails, confirmed with Enter: its error stays up until dismissed (the
        # same Enter once closed it in the frame it appeared, leaving the failure unseen). A
        # name longer than a file name may be passes every check before the write.
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", os.path.join(work, "x" * 300 + ".session.json"))
        s = ed.wait("the save error", lambda s: s["modal"] == "error" and len(s["errors"]) == 1)
        ed.frames(6)
        if ed.status()["modal"] != "error":
            raise Failure("the error of a failed Save as closed by itself")
        log(f"failed Save as shows: {s['errors'][0]}")
        ed.key("Return")
        ed.wait("the error dismissed", lambda s: s["modal"] == "" and not s["errors"])

        # Save as onto another existing file asks first; the first Enter replaces nothing.
        other = os.path.join(work, "other.session.json")
        with open(other, "w") as f:
            f.write("keep me\n")
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", other)
        ed.wait("the replace question", lambda s: s["dialog_overwrite_asked"] == other and s["modal"] == "Save session as")
        ed.frames(3)
        with open(other) as f:
            if f.read() != "keep me\n":
                raise Failure("Save as replaced an existing file without asking")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        # A new session name whose pose file (written beside it) exists: that is asked too.
        beside = os.path.join(work, "other2.pose")
        with open(beside, "w") as f:
            f.write("another session's pose\n")
        target = os.path.join(work, "other2.session.json")
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", target)
        ed.wait("the replace question for the pose beside it",
                lambda s: s["dialog_overwrite_asked"] == target and s["modal"] == "Save session as")
        ed.frames(3)
        if os.path.exists(target) or open(beside).read() != "another session's pose\n":
            raise Failure("Save as replaced the pose file beside the new session without asking")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        log("Save as onto an existing file, or beside another session's pose, asked before replacing it")

        # An export onto the session's own rest mesh is refused (the session would no longer
        # open), as is a screenshot under a mesh's name; an export onto another existing file
        # asks, and Enter again answers yes.
        rest_mesh = os.path.join(work, "cactus.mesh.obj")
        rest_bytes = open(rest_mesh, "rb").read()
        ed.enter_in_dialog("ctrl+e", "Export deformed mesh", rest_mesh)
        s = ed.wait("the refusal to export over the rest mesh",
                    lambda s: "rest mesh" in s["dialog_refusal"] and s["modal"] == "Export deformed mesh")
        ed.key("Return")
        ed.frames(3)
        if open(rest_mesh, "rb").read() != rest_bytes:
            raise Failure("the export replaced the session's rest mesh")
        log(f"export onto the rest mesh refused: {s['dialog_refusal']}")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        victim = os.path.join(work, "victim.off")
        with open(victim, "w") as f:
            f.write("keep me\n")
        ed.click_widget("view.screenshot")
        ed.wait("the dialog 'Save screenshot'", lambda s: s["modal"] == "Save screenshot")
        ed.key("ctrl+a")
        type_text(victim)
        ed.frames(3)
        ed.key("Return")
        s = ed.wait("the refusal of a screenshot named .off", lambda s: "PNG" in s["dialog_refusal"])
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        if open(victim).read() != "keep me\n":
            raise Failure("a screenshot was written over victim.off")
        other_mesh = os.path.join(work, "other.obj")
        with open(other_mesh, "w") as f:
            f.write("keep me\n")
        ed.enter_in_dialog("ctrl+e", "Export deformed mesh", other_mesh)
        ed.wait("the replace question for the export", lambda s: s["dialog_overwrite_asked"] == other_mesh)
        ed.frames(3)
        ed.key("Return")
        ed.wait("the export confirmed by Enter again", lambda s: s["modal"] == "")
        if open(other_mesh).read() == "keep me\n":
            raise Failure("Enter again did not confirm replacing other.obj")
        log("export onto the rest mesh and a screenshot named .off refused; Enter again confirmed a replace")

        # Renaming the active group, then undoing it: the Name field follows the undone name
        # (it kept the new one, which a bare Enter then applied again).
        ed.click_widget("group.0")
        s = ed.wait("group 0 active", lambda s: s["active_group"] == 0)
        first_name = s["groups"][0]["name"]
        ed.click_widget("group.name")
        ed.key("ctrl+a")
        type_text("renamed")
        ed.key("Return")
        ed.wait("the rename", lambda s: s["groups"][0]["name"] == "renamed")
        ed.park_mouse()
        ed.key("ctrl+z")
        s = ed.wait("the rename undone", lambda s: s["groups"][0]["name"] == first_name)
        s = ed.wait("the Name field showing the undone name", lambda s: s["group_name_field"] == first_name, 5.0)
        log(f"rename undone: the Name field shows '{s['group_name_field']}'")

        # Deselect (click empty space) so no gizmo covers the arm, then compare with the rest.
        empty = (400, 120)
        ed.move(empty)
        ed.wait("the cursor over empty space", lambda s: s["hover_vertex"] == -1)
        ed.click(empty)
        ed.wait("nothing active", lambda s: s["active_group"] == -1 and s["selected"] == 0)
        ed.park_mouse()
        ed.settled()
        time.sleep(0.4)
        posed_shot = os.path.join(work, "posed.ppm")
        screenshot(posed_shot)
        box = (min(probe[0], end[0]) - 120, min(probe[1], end[1]) - 120,
               max(probe[0], end[0]) + 120, max(probe[1], end[1]) + 120)
        changed = changed_pixels(rest_shot, posed_shot, box)
        log(f"{changed} pixels changed around the arm {box}")
        if changed < 400:
            raise Failure(f"only {changed} pixels changed where the arm is")
        far = changed_pixels(rest_shot, posed_shot, (330, 700, 560, 950))
        log(f"{far} pixels changed in the lower-left corner of the view (expected ~0)")
        if far > 200:
            raise Failure(f"{far} pixels changed far from the arm: the view itself moved?")

        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q on a saved document")
    finally:
        ed.close()

    # Reopened, the session continues from the pose saved beside it: a few iterations to the
    # same pose, where a solve from rest (Algorithm 1) takes dozens and may settle elsewhere.
    ed = Editor(exe, work, state, "reopen", extra=[saved])
    try:
        ed.ready()
        s = ed.wait("the saved session's solve", lambda s: s["document"] == saved and s["solver"]["phase"] in
                    ("converged", "capped") and s["solver"]["generation"] == s["solver"]["posted_generation"], 30.0)
        log(f"reopened: pose displacement sum {s['pose']['displacement_sum']:.9g} (saved "
            f"{redone_pose['displacement_sum']:.9g}, drift {drift(s['pose'], redone_pose):.2e}) after "
            f"{s['solver']['iteration']} iterations")
        if drift(s["pose"], redone_pose) > UNDO_POSE_DRIFT:
            raise Failure("the reopened session settled in another pose than the one saved")
        # Saved converged, the pose is shown as saved, without iterating.
        if s["solver"]["iteration"] != 0 or s["pose"]["hash"] != saved_json["pose"]["hash"]:
            raise Failure(f"the reopened session took {s['solver']['iteration']} iterations and shows pose "
                          f"{s['pose']['hash']}, not the saved {saved_json['pose']['hash']} as it was")
        if s["solver"]["iteration"] > 10:
            raise Failure(f"the reopened session took {s['solver']['iteration']} iterations: did it start from rest?")
        # The same session without its pose, opened over this one with Ctrl+O: a solve from rest,
        # as in a fresh editor, not a continuation of the pose on screen (same mesh topology).
        nopose = os.path.join(work, "nopose.session.json")
        with open(nopose, "w") as f:
            json.dump({k: v for k, v in dict(saved_json, version="1.0").items() if k != "pose"}, f, indent=1)
        ed.open_file(nopose)
        s = ed.wait("the pose-less session's solve", lambda s: s["document"] == nopose and s["solver"]["phase"] in
                    ("converged", "capped") and s["solver"]["generation"] == s["solver"]["posted_generation"], 30.0)
        log(f"the same session without its pose, opened over it: {s['solver']['iteration']} iterations")
        if s["solver"]["iteration"] <= 10:
            raise Failure("a session without a pose, opened over another document, continued from its pose")
        # A newer minor version's session with a field this build does not read: Ctrl+S asks
        # before it replaces the file (the field would be lost), and Save anyway writes it.
        newer = os.path.join(work, "newer.session.json")
        with open(newer, "w") as f:
            json.dump(dict(saved_json, version="1.7", futurefield={"keep": True}), f, indent=1)
        newer_bytes = open(newer, "rb").read()
        ed.open_file(newer)
        s = ed.wait("the newer session opened", lambda s: s["document"] == newer and s["modal"] in ("", "warnings"))
        if s["modal"] == "warnings":
            ed.key("Escape")
            ed.wait("the warnings closed", lambda s: s["modal"] == "")
        saves = ed.status()["saves"]
        ed.key("ctrl+s")
        ed.wait("the question before dropping the unread field", lambda s: s["modal"] == "unread_fields")
        ed.frames(3)
        if open(newer, "rb").read() != newer_bytes:
            raise Failure("Ctrl+S replaced a newer session before asking about its unread field")
        # Save as from the question suggests another name (the file keeps its field).
        ed.click_widget("unread.save_as")
        s = ed.wait("the Save as dialog", lambda s: s["modal"] == "Save session as")
        if s["dialog_file_name"] == "newer.session.json":
            raise Failure("Save as from the unread-fields question suggested the file it protects")
        log(f"Save as from the question suggests {s['dialog_file_name']}")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
        ed.key("ctrl+s")
        ed.wait("the question again", lambda s: s["modal"] == "unread_fields")
        ed.click_widget("unread.save")
        ed.wait("the save after Save anyway", lambda s: s["saves"] == saves + 1 and s["modal"] == "")
        if "futurefield" in json.load(open(newer)):
            raise Failure("the saved session still has the field this build does not read?")
        log("Ctrl+S on a newer session asked before dropping 'futurefield', Save anyway saved it")
        ed.key("ctrl+q")
        ed.proc.wait(timeout=15)
        log("edit test passed")
    finally:
        ed.close()


def test_recovery(exe, out):
    work = os.path.join(out, "recovery")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    state = os.path.join(work, "state")
    ed = Editor(exe, work, state, "first")
    try:
        ed.ready()
        s, name, _ = select_and_make_group(ed, use_shortcut=True)
        drag_x_axis(ed, s, name)
        moved_x = next(g for g in ed.status()["groups"] if g["name"] == name)["translation"][0]
        s = ed.wait("an autosave", lambda s: s["autosaves"] >= 1 and s["modified"], 15.0)
        recovery = s["recovery_file"]

        def autosaved_edit():
            try:
                return saved_group(recovery, name)["translation"][0] == moved_x
            except (OSError, ValueError, Failure):
                return False

        ed.wait("the recovery file to hold the drag", lambda s: autosaved_edit(), 15.0)
        # The pose on screen is kept beside it once the solve has settled (the next autosave
        # after the pose changed writes it); the restore continues from there.
        settled_pose = ed.settled()["pose"]
        # Either of the pose's two slots (a new pose goes beside the one the session names).
        pose_slots = [recovery[: -len(".session.json")] + suffix for suffix in (".pose", ".2.pose")]

        def autosaved_pose():
            try:
                with open(recovery) as f:
                    pose = json.load(f).get("pose", {})
                # The settled pose, kept as the converged answer it is.
                named = os.path.join(os.path.dirname(recovery), pose.get("path", ""))
                return named if named in pose_slots and "converged" in pose and os.path.exists(named) else None
            except (OSError, ValueError):
                return None

        ed.wait("the recovery file to name the pose beside it", lambda s: autosaved_pose() is not None, 15.0)

        # A second window on the same document: the recovery file is the first one's live work,
        # neither offered there nor deleted.
        other = Editor(exe, work, state, "other-window")
        try:
            s2 = other.wait("the second window", lambda s: s["frame"] > 3 and "probe" in s, 30.0)
            if s2["recovery_offered"] or not any("Another arapedit window" in w for w in s2["warnings"]):
                raise Failure(f"the second window offered the first's recovery file or did not say why not: "
                              f"offered {s2['recovery_offered']}, warnings {s2['warnings']}")
            other.proc.terminate()
            other.proc.wait(timeout=15)
        finally:
            other.close()
        if not (os.path.exists(recovery) and autosaved_pose() is not None):
            raise Failure("a second window on the document removed the first's recovery files")
        log("a second window on the same document left the first's recovery files alone")
        ed.focus(ed.status())
        log(f"kill -9 the editor (pid {ed.proc.pid}); recovery file {recovery}")
        os.kill(ed.proc.pid, signal.SIGKILL)
        ed.proc.wait()
    finally:
        ed.close()
    if not os.path.exists(recovery):
        raise Failure("the recovery file did not survive kill -9")

    # Ctrl+Q at the recovery prompt leaves without answering: the files stay for the next start.
    ed = Editor(exe, work, state, "quit-at-prompt")
    try:
        s = ed.wait("the recovery prompt", lambda s: s["recovery_offered"] and s["modal"] == "recovery", 30.0)
        ed.focus(s)
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q at the recovery prompt")
    finally:
        ed.close()
    if not (os.path.exists(recovery) and autosaved_pose() is not None):
        raise Failure("quitting at the recovery prompt deleted the recovery files")
    log("Ctrl+Q at the recovery prompt quit and kept the recovery files")

    ed = Editor(exe, work, state, "second")
    try:
        s = ed.wait("the recovery prompt", lambda s: s["recovery_offered"] and s["modal"] == "recovery", 30.0)
        ed.focus(s)
        ed.click_widget("recovery.restore")

        def restored(s):
            g = next((g for g in s["groups"] if g["name"] == name), None)
            return g is not None and g["translation"][0] == moved_x and s["modified"] and s["modal"] == ""

        ed.wait("the restored edit", restored)
        s = ed.settled()
        log(f"restored '{name}' with x = {moved_x}: pose displacement sum {s['pose']['displacement_sum']:.9g} "
            f"(before the kill {settled_pose['displacement_sum']:.9g}, drift {drift(s['pose'], settled_pose):.2e}) "
            f"after {s['solver']['iteration']} iterations")
        if s["solver"]["iteration"] > 10:
            raise Failure(f"the restore took {s['solver']['iteration']} iterations: did it solve from rest?")
        if drift(s["pose"], settled_pose) > UNDO_POSE_DRIFT:
            raise Failure("the restore settled in another pose than the one on screen before the kill")
        if s["solver"]["iteration"] != 0 or s["pose"]["hash"] != settled_pose["hash"]:
            raise Failure(f"the restore took {s['solver']['iteration']} iterations and shows pose "
                          f"{s['pose']['hash']}, not the one on screen before the kill, {settled_pose['hash']}, as it was")

        # Ctrl+O of a file that cannot be read, its changes given up with "Don't save": the
        # edit must stay on screen as unsaved, its recovery file kept (once it was marked saved
        # and Ctrl+Q quit without asking).
        bad = os.path.join(work, "truncated.obj")
        with open(bad, "w") as f:
            f.write("v 0 0 0\nv 1 0 0\nv 0 1\n")
        ed.open_file(bad)
        ed.wait("the unsaved-changes prompt", lambda s: s["modal"] == "unsaved")
        ed.click_widget("unsaved.discard")
        s = ed.wait("the open error", lambda s: s["modal"] == "error" and len(s["errors"]) == 1)
        if "truncated.obj:3" not in s["errors"][0]:
            raise Failure(f"the open error does not name the file and line: {s['errors'][0]}")
        if not s["modified"] or not restored(dict(s, modal="")):
            raise Failure("a failed open after 'Don't save' dropped the unsaved mark or the edit")
        if not os.path.exists(recovery):
            raise Failure("a failed open after 'Don't save' deleted the recovery file")
        ed.key("Return")
        ed.wait("the error dismissed", lambda s: s["modal"] == "" and not s["errors"])
        log("a failed open kept the unsaved edit and its recovery file")

        # A .sel opened with Ctrl+O imports its groups into this document (one undo step).
        s = ed.status()
        groups_before = [g["name"] for g in s["groups"]]
        sel = os.path.join(work, "ends.sel")
        n = s["vertices"]
        with open(sel, "w") as f:
            f.write("# status per vertex\n" + "".join("0\n" if v < 50 else "2\n" if v >= n - 30 else "1\n" for v in range(n)))
        ed.open_file(sel)
        s = ed.wait("the imported groups", lambda s: [(g["name"], g["vertices"]) for g in s["groups"]] == [("fixed", 50), ("handle", 30)])
        ed.key("ctrl+z")
        s = ed.wait("the import undone", lambda s: [g["name"] for g in s["groups"]] == groups_before)
        log(f"imported ends.sel (fixed 50, handle 30), undone back to {groups_before}")
        # A .def beside it that throws the handle a million mesh sizes away is refused, naming
        # the .def, and the groups stay (every solve would have refused it, and a save kept it).
        far = os.path.join(work, "far.sel")
        with open(far, "w") as f:
            f.write("".join("0\n" if v < 50 else "2\n" if v >= n - 30 else "1\n" for v in range(n)))
        with open(os.path.join(work, "far.def"), "w") as f:
            f.write("1 0 0 1e300\n0 1 0 0\n0 0 1 0\n0 0 0 1\n")
        ed.open_file(far)
        s = ed.wait("the far .def refused", lambda s: s["modal"] != "" and any("far.def" in e for e in s["errors"]))
        if [g["name"] for g in s["groups"]] != groups_before:
            raise Failure(f"a refused import changed the groups: {[g['name'] for g in s['groups']]}")
        log(f"far.def refused: {[e for e in s['errors'] if 'far.def' in e][0][:140]}")
        ed.key("Return")
        ed.wait("the error dismissed", lambda s: s["modal"] == "" and not s["errors"])

        ed.key("ctrl+q")
        ed.wait("the unsaved-changes prompt", lambda s: s["modal"] == "unsaved")
        ed.click_widget("unsaved.discard")
        ed.expect_exit("Ctrl+Q, Don't save")
        if os.path.exists(recovery) or any(os.path.exists(p) for p in pose_slots):
            raise Failure("'Don't save' left a recovery file behind")
        log("recovery test passed")
    finally:
        ed.close()


def test_sr_arap_put_back(exe, out):
    """SR-ARAP's coupled rotations are solver state that a pose alone does not give back: undo,
    redo and reopening must show the pose left converged as it was (iteration 0, the same
    hash), where solving on from it had moved it."""
    work = os.path.join(out, "sr-arap")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    assets = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "assets")
    shutil.copy(os.path.join(assets, "cactus.obj"), work)
    with open(os.path.join(assets, "cactus.session.json")) as f:
        session = json.load(f)
    session["solver"]["energy"] = "sr-arap"
    session["solver"]["max_iterations"] = 5000  # converged, not capped: only those are kept as answers
    path = os.path.join(work, "sr.session.json")
    with open(path, "w") as f:
        json.dump(session, f, indent=2)
    state = os.path.join(work, "state")
    ed = Editor(exe, work, state, "sr-arap", extra=[path])
    try:
        ed.ready()
        s, name, _ = select_and_make_group(ed, True)
        s = ed.settled()
        if s["solver"]["phase"] != "converged":
            raise Failure(f"the SR-ARAP cactus ended {s['solver']['phase']}, not converged")
        grouped = s["pose"]
        drag_x_axis(ed, s, name)
        s = ed.settled()
        moved = s["pose"]
        ed.key("ctrl+z")
        ed.key("ctrl+shift+z")  # a quick pair: left again before its pose was confirmed
        ed.key("ctrl+z")
        s = ed.wait("the drag undone", lambda s: next(g for g in s["groups"] if g["name"] == name)["translation"][0]
                    < 0.5 and s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "converged")
        undone = s
        ed.key("ctrl+shift+z")
        s = ed.wait("the drag redone", lambda s: next(g for g in s["groups"] if g["name"] == name)["translation"][0]
                    > 0.5 and s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "converged")
        redone = s
        log(f"SR-ARAP: grouped {grouped['hash']}, moved {moved['hash']}; undone {undone['pose']['hash']} after "
            f"{undone['solver']['iteration']} iterations, redone {redone['pose']['hash']} after "
            f"{redone['solver']['iteration']}")
        if undone["pose"]["hash"] != grouped["hash"] or undone["solver"]["iteration"] != 0:
            raise Failure("undo did not bring the SR-ARAP pose back as it was left")
        if redone["pose"]["hash"] != moved["hash"] or redone["solver"]["iteration"] != 0:
            raise Failure("redo did not bring the SR-ARAP pose back as it was left")
        # Apply as rest pose, undone: the entry it left keeps its pose as the answer it was.
        ed.click_widget("solver.apply_rest_pose")
        s = ed.wait("the pose applied as rest", lambda s: s["pose"]["displacement_sum"] < 1e-6)
        ed.key("ctrl+z")
        s = ed.wait("the rest pose undone", lambda s: s["pose"]["displacement_sum"] > 1.0
                    and s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "converged")
        log(f"SR-ARAP: Apply as rest pose undone: {s['pose']['hash']} after {s['solver']['iteration']} iterations")
        if s["pose"]["hash"] != moved["hash"] or s["solver"]["iteration"] != 0:
            raise Failure("undoing Apply as rest pose did not bring the SR-ARAP pose back as it was left")
        ed.key("ctrl+s")
        ed.wait("saved", lambda s: not s["modified"])
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q on the saved SR-ARAP session")
    finally:
        ed.close()
    # The command line writes the same pose: deform --session does not solve on from it either.
    out_obj = os.path.join(work, "deformed.obj")
    run = subprocess.run([exe, "deform", "--session", path, "-o", out_obj], capture_output=True, text=True)
    if run.returncode != 0 or "written as it is" not in run.stdout:
        raise Failure(f"deform --session solved on from the SR-ARAP pose saved converged:\n{run.stdout}{run.stderr}")
    with open(os.path.join(work, "sr.pose"), "rb") as f:
        f.readline()
        saved_values = f.read()
    written = b"".join(struct.pack("<3d", *(float(x) for x in line.split()[1:4]))
                       for line in open(out_obj) if line.startswith("v "))
    if written != saved_values:
        raise Failure("deform --session wrote another pose than the one saved")
    log("SR-ARAP: deform --session wrote the saved pose bit for bit, without iterating")
    run = subprocess.run([exe, "render", "--session", path, "--deformed", "-o", os.path.join(work, "deformed.png")],
                         capture_output=True, text=True)
    if run.returncode != 0 or "shown as it is" not in run.stdout:
        raise Failure(f"render --deformed solved on from the SR-ARAP pose saved converged:\n{run.stdout}{run.stderr}")
    ed = Editor(exe, work, state, "sr-arap-reopen", extra=[path])
    try:
        ed.ready()
        s = ed.settled()
        log(f"SR-ARAP reopened: {s['pose']['hash']} after {s['solver']['iteration']} iterations")
        if s["pose"]["hash"] != moved["hash"] or s["solver"]["iteration"] != 0:
            raise Failure("the reopened SR-ARAP session does not show the pose saved as it was")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q on the reopened SR-ARAP session")
    finally:
        ed.close()
    log("SR-ARAP put-back test passed")


def test_history_click_onto_equal_groups(exe, out):
    """A move and its exact inverse leave the groups as they were but the pose in another of
    ARAP's minima: a click on an earlier history entry must bring back that entry's pose, though
    its groups equal the current ones."""
    work = cactus_session_folder(out, "history-click")
    ed = Editor(exe, work, os.path.join(work, "state"), "history-click",
                extra=[os.path.join(work, "cactus.session.json")])
    try:
        ed.ready()
        opened = ed.settled()
        ed.click_widget("group.1")
        ed.wait("the arm's group active", lambda s: s["active_group"] == 1)
        y0 = opened["groups"][1]["translation"][1]
        for amount, y in (("0.25", y0 + 0.25), ("-0.25", y0)):
            ed.key("g")
            ed.key("y")
            type_text(amount)
            ed.key("Return")
            ed.wait(f"the arm moved by {amount} in y",
                    lambda s: s["modal"] == "" and abs(s["groups"][1]["translation"][1] - y) < 1e-12
                    and s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "converged")
        back = ed.settled()
        log(f"history click: opened {opened['pose']['hash']}, after the move and its inverse {back['pose']['hash']}, "
            f"modified {back['modified']}")
        # Equal groups, another pose on screen: quitting must ask, or that pose is lost unasked.
        if back["pose"]["hash"] != opened["pose"]["hash"] and not back["modified"]:
            raise Failure("a move and its inverse left another pose on screen, and the document reads as unmodified")
        ed.click_widget("history.0")
        s = ed.wait("the first entry's pose", lambda s: s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "converged" and s["pose"]["hash"] != back["pose"]["hash"], 10.0) \
            if back["pose"]["hash"] != opened["pose"]["hash"] else ed.settled()
        log(f"history click: the first entry shows {s['pose']['hash']} after {s['solver']['iteration']} iterations")
        if s["pose"]["hash"] != opened["pose"]["hash"] or s["solver"]["iteration"] != 0:
            raise Failure("a click on the first history entry did not bring back its pose")
        if s["modified"]:
            raise Failure("back on the opened entry, with its pose, the document still reads as modified")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q back on the opened entry")
    finally:
        ed.close()
    log("history click test passed")


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def test_iteration_cap_of_one(exe, out):
    """A pose put back is kept when one iteration from it ends the solve converged; a cap of 1
    ends it there unconverged, and that iterate is the solve's answer: it must be shown, not the
    pose put back (the solver would go on from a pose nobody sees)."""
    work = cactus_session_folder(out, "cap-one")
    session = os.path.join(work, "cactus.session.json")
    # A saved pose three iterations from rest, not claimed converged: a start to solve on from.
    posed = os.path.join(work, "three.obj")
    subprocess.run([exe, "deform", "--session", session, "--iterations", "3", "-o", posed],
                   check=True, capture_output=True)
    vertices = [tuple(float(x) for x in line.split()[1:4]) for line in open(posed) if line.startswith("v ")]
    values = b"".join(struct.pack("<3d", *v) for v in vertices)
    with open(os.path.join(work, "cactus.pose"), "wb") as f:
        f.write(f"arapedit-pose 1 {len(vertices)}\n".encode() + values)
    saved = f"{fnv1a64(values):016x}"
    with open(session) as f:
        text = f.read()
    text = text.replace('"version": "1.0"', '"version": "1.1"').replace('"max_iterations": 200', '"max_iterations": 1')
    text = text.replace('\n  "groups": [', f'\n  "pose": {{"path": "cactus.pose", "hash": "{saved}"}},\n  "groups": [', 1)
    with open(session, "w") as f:
        f.write(text)
    ed = Editor(exe, work, os.path.join(work, "state"), "cap-one", extra=[session])
    try:
        ed.ready()
        s = ed.settled()
        log(f"cap one: saved {saved}, shown {s['pose']['hash']}, {s['solver']['phase']} at iteration {s['solver']['iteration']}")
        if s["solver"]["phase"] != "capped" or s["solver"]["iteration"] != 1 or s["pose"]["hash"] == saved:
            raise Failure("with an iteration cap of 1 the editor does not show the solve's iterate")
        # Capped, the solve can be run on from the pose shown: one more iteration, another pose.
        capped = s
        ed.click_widget("solver.solve_on")
        s = ed.wait("the solve run on", lambda s: s["solver"]["posted_generation"] > capped["solver"]["posted_generation"]
                    and s["solver"]["generation"] == s["solver"]["posted_generation"]
                    and s["solver"]["phase"] == "capped" and s["pose"]["hash"] != capped["pose"]["hash"])
        log(f"cap one: solved on to {s['pose']['hash']}, {s['solver']['phase']} at iteration {s['solver']['iteration']}; "
            f"modified {s['modified']}")
        if s["history_index"] != capped["history_index"]:
            raise Failure("running the solve on made an edit of the document")
        # Reopening would stop at the cap again: the pose solved on is unsaved work.
        ed.wait("the pose solved on counted as unsaved", lambda s: s["modified"])
        ed.key("ctrl+q")
        ed.wait("the unsaved-changes question", lambda s: s["modal"] == "unsaved")
        ed.close()
    finally:
        ed.close()
    log("iteration cap of one test passed")


def save_naming_located_mesh_and_quit(ed, exe, session, located, saves):
    """Ctrl+S (the editor's `saves`-th), then the CLI reads the session naming `located`; Ctrl+Q."""
    ed.key("ctrl+s")
    ed.wait("the save", lambda s: s["saves"] == saves and not s["modified"])
    info = subprocess.run([exe, "session", "info", session], capture_output=True, text=True)
    if info.returncode != 0 or located not in info.stdout:
        raise Failure(f"the saved session does not name the located mesh: {info.stdout}{info.stderr}")
    ed.key("ctrl+q")
    ed.expect_exit("Ctrl+Q after the save")


def test_relink_changed_mesh(exe, out):
    """A session whose mesh was nudged in another tool (same vertices, same order) is refused
    with an offer to take the mesh as it is. Asked from a modified document, the unsaved
    changes are asked about once (not again for the retry); taken, the session opens modified,
    saved it opens again without the offer; a mesh of another vertex count gets no offer."""
    work = cactus_session_folder(out, "relink")
    session = os.path.join(work, "cactus.session.json")
    mesh = os.path.join(work, "cactus.obj")
    lines = open(mesh).read().split("\n")
    first_vertex = next(i for i, line in enumerate(lines) if line.startswith("v "))
    x, y, z = (float(v) for v in lines[first_vertex].split()[1:4])
    lines[first_vertex] = f"v {x} {y + 1e-3} {z}"
    with open(mesh, "w") as f:
        f.write("\n".join(lines))
    ed = Editor(exe, work, os.path.join(work, "state"), "relink")
    try:
        ed.ready()
        ed.settled()
        ed.move_arm_along_y("0.1")  # the demo modified: leaving it asks first
        ed.wait("the demo modified", lambda s: s["modified"] and s["modal"] == "")
        ed.open_file(session)
        ed.wait("the unsaved-changes prompt", lambda s: s["modal"] == "unsaved")
        ed.click_widget("unsaved.discard")
        s = ed.wait("the refusal", lambda s: s["modal"] == "error" and s["errors"] and "error.relink" in s["widgets"])
        log(f"changed mesh refused: {s['errors'][0][:160]}...")
        ed.click_widget("error.relink")
        s = ed.wait("the session open with the mesh as it is",
                    lambda s: s["document"] == session and not s["errors"] and s["modal"] in ("", "unsaved")
                    and (s["modal"] == "unsaved" or s["modified"]))
        if s["modal"] == "unsaved":
            raise Failure("taking the mesh as it is asked about the unsaved changes a second time")
        if "as it is" not in s["notice"]:
            raise Failure(f"the relinked open does not say the mesh was taken as it is: {s['notice']!r}")
        if [g["name"] for g in s["groups"]] != ["base", "right arm tip"]:
            raise Failure(f"the relinked session lost its groups: {s['groups']}")
        log(f"taken as it is, modified until saved: {s['notice'][:120]}")
        ed.settled()
        ed.key("ctrl+s")
        s = ed.wait("the save", lambda s: s["saves"] == 1 and not s["modified"])
        if any("as it is" in w for w in s["warnings"]):
            raise Failure(f"the relink's note outlived the save that settled it: {s['warnings']}")
        info = subprocess.run([exe, "session", "info", session], capture_output=True, text=True)
        if info.returncode != 0:
            raise Failure(f"the saved session does not open: {info.stdout}{info.stderr}")
        ed.open_file(session)
        ed.wait("the saved session opened again, no error", lambda s: s["history_index"] == 0 and s["modal"] == ""
                and not s["errors"] and s["document"] == session and not s["modified"])
        # Another vertex count: the groups would name other vertices, so no offer to take it as
        # it is; locating the right file is offered.
        moved = os.path.join(work, "moved", "cactus.obj")
        os.makedirs(os.path.dirname(moved))
        shutil.copyfile(mesh, moved)  # the mesh as saved, elsewhere
        with open(mesh, "a") as f:
            f.write("\nv 9 9 9\n")
        ed.open_file(session)
        s = ed.wait("the refusal of another vertex count", lambda s: s["modal"] == "error" and s["errors"])
        ed.frames(3)
        s = ed.status()
        if "error.relink" in s["widgets"]:
            raise Failure("a mesh of another vertex count was offered to be taken as it is")
        if "error.locate" not in s["widgets"]:
            raise Failure("a session refused for its mesh gives no way to locate the right one")
        log(f"another vertex count refused without the offer: {s['errors'][0][-120:]}")
        ed.key("Return")
        ed.wait("the error dismissed", lambda s: s["modal"] == "" and not s["errors"])
        # The mesh gone from where the session says: located in the folder it moved to, the same
        # mesh, so the saved pose still applies; saved, the session names the new place.
        os.remove(mesh)
        ed.open_file(session)
        s = ed.wait("the missing mesh said", lambda s: s["modal"] == "error" and s["errors"]
                    and "does not exist" in s["errors"][0] and "error.locate" in s["widgets"])
        ed.click_widget("error.locate")
        s = ed.wait("the locate dialog", lambda s: s["modal"] == "Locate the session's mesh")
        if s["dialog_file_name"] != "cactus.obj":
            raise Failure(f"the locate dialog does not offer the mesh's old name: {s['dialog_file_name']!r}")
        ed.key("ctrl+a")
        type_text(moved)
        ed.frames(3)
        ed.key("Return")
        s = ed.wait("the session open with the located mesh",
                    lambda s: s["document"] == session and s["modal"] == "" and not s["errors"] and s["modified"])
        if "is now " + moved not in s["notice"]:
            raise Failure(f"the open does not say the session's mesh is now the located one: {s['notice']!r}")
        log(f"located, modified until saved: {s['notice'][:140]}")
        # The same mesh as saved: the pose saved for it still applies, shown without iterating.
        with open(session) as f:
            saved_pose = json.load(f).get("pose", {}).get("hash")
        s = ed.wait("the located session's solve", lambda s: s["solver"]["phase"] in ("converged", "capped")
                    and s["solver"]["generation"] == s["solver"]["posted_generation"])
        if saved_pose is None or s["solver"]["iteration"] != 0 or s["pose"]["hash"] != saved_pose:
            raise Failure(f"the located mesh did not keep the saved pose {saved_pose}: it shows {s['pose']['hash']} "
                          f"after {s['solver']['iteration']} iterations")
        save_naming_located_mesh_and_quit(ed, exe, session, moved, saves=2)
    finally:
        ed.close()
    log("relink test passed")


def test_recovery_of_moved_mesh(exe, out):
    """Work autosaved, the editor killed, the session's mesh moved before the next start: the
    session is opened by locating the mesh, and the recovery offered then restores the work
    onto that mesh (it names the mesh's old place); saved, the session names the new one."""
    work = cactus_session_folder(out, "recovery-moved")
    session = os.path.join(work, "cactus.session.json")
    state = os.path.join(work, "state")
    ed = Editor(exe, work, state, "before-crash", extra=[session])
    try:
        ed.ready()
        ed.settled()
        ed.move_arm_along_y("0.1")
        ed.wait("the move", lambda s: s["modified"] and s["modal"] == "")
        moved_y = next(g for g in ed.status()["groups"] if g["name"] == "right arm tip")["translation"][1]
        s = ed.wait("an autosave", lambda s: s["autosaves"] >= 1, 15.0)
        recovery = s["recovery_file"]
        ed.wait("the recovery file to hold the move",
                lambda s: os.path.exists(recovery) and saved_group(recovery, "right arm tip")["translation"][1] == moved_y,
                15.0)
        os.kill(ed.proc.pid, signal.SIGKILL)
        ed.proc.wait()
    finally:
        ed.close()
    moved = os.path.join(work, "elsewhere", "cactus.obj")
    os.makedirs(os.path.dirname(moved))
    shutil.move(os.path.join(work, "cactus.obj"), moved)
    ed = Editor(exe, work, state, "after-move", extra=[session])
    try:
        s = ed.wait("the missing mesh said", lambda s: s["modal"] == "error" and s["errors"]
                    and "does not exist" in s["errors"][0] and "error.locate" in s["widgets"], 30.0)
        ed.focus(s)
        ed.click_widget("error.locate")
        ed.wait("the locate dialog", lambda s: s["modal"] == "Locate the session's mesh")
        ed.key("ctrl+a")
        type_text(moved)
        ed.frames(3)
        ed.key("Return")
        s = ed.wait("the recovery prompt", lambda s: s["recovery_offered"] and s["modal"] == "recovery", 30.0)
        ed.click_widget("recovery.restore")
        s = ed.wait("the restored move", lambda s: s["modal"] == "" and s["modified"] and any(
            g["name"] == "right arm tip" and g["translation"][1] == moved_y for g in s["groups"]))
        if s["errors"]:
            raise Failure(f"restoring onto the located mesh failed: {s['errors']}")
        log(f"restored the move (y = {moved_y}) onto the located mesh: {s['notice'][:120]}")
        ed.settled()
        save_naming_located_mesh_and_quit(ed, exe, session, moved, saves=1)
    finally:
        ed.close()
    log("recovery of a moved mesh test passed")


def test_names_in_other_scripts(exe, out):
    """Group names in CJK, Hangul and fullwidth forms are drawn, not as '?': the atlas takes
    their glyphs from the system's fallback font once they are on screen."""
    fallbacks = ["/usr/share/fonts/truetype/wqy/wqy-microhei.ttc",
                 "/usr/share/fonts/truetype/droid/DroidSansFallbackFull.ttf",
                 "/usr/share/fonts/opentype/noto/NotoSansCJK-Regular.ttc",
                 "/usr/share/fonts/truetype/wqy/wqy-zenhei.ttc"]
    if not any(os.path.exists(f) for f in fallbacks):
        log("names in other scripts: skipped, no CJK fallback font installed (scripts/setup.sh installs one)")
        return
    work = cactus_session_folder(out, "scripts")
    session = os.path.join(work, "cactus.session.json")
    with open(session, encoding="utf-8") as f:
        data = json.load(f)
    data["groups"][0]["name"] = "\u5e95\u5ea7"                          # 底座
    data["groups"][1]["name"] = "\u53f3\u8155\u306e\u5148 \ud314 \uff46\uff55"  # 右腕の先 팔 ｆｕ
    with open(session, "w", encoding="utf-8") as f:
        json.dump(data, f, ensure_ascii=False, indent=2)
    ed = Editor(exe, work, os.path.join(work, "state"), "scripts", extra=[session])
    try:
        ed.ready()
        s = ed.wait("every shown character with a glyph", lambda s: s["missing_glyphs"] == 0 and len(s["groups"]) == 2)
        log(f"names in other scripts drawn: {[g['name'] for g in s['groups']]}, {s['missing_glyphs']} glyphs missing")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q")
    finally:
        ed.close()
    log("names in other scripts test passed")


def read_obj_triangles(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "v":
                vertices.append(tuple(float(x) for x in fields[1:4]))
            elif fields and fields[0] == "f":
                faces.append(tuple(int(x.split("/")[0]) - 1 for x in fields[1:4]))
    return vertices, faces


def subdivide_midpoint(vertices, faces):
    """One midpoint split (each triangle into four). The old vertices keep their indices, so a
    session's handle groups still name the same points."""
    vertices = list(vertices)
    midpoint = {}

    def middle(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoint:
            midpoint[key] = len(vertices)
            vertices.append(tuple((p + q) / 2 for p, q in zip(vertices[a], vertices[b])))
        return midpoint[key]

    out = []
    for a, b, c in faces:
        ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
        out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    return vertices, out


def mesh_fingerprint_hash(vertices, faces):
    """The session file's mesh hash (src/session/mesh_fingerprint.cpp): FNV-1a over the counts,
    the coordinates' bits and the indices, little-endian."""
    data = struct.pack("<QQ", len(vertices), len(faces))
    data += struct.pack(f"<{3 * len(vertices)}d", *(x for v in vertices for x in v))
    data += struct.pack(f"<{3 * len(faces)}I", *(i for f in faces for i in f))
    return f"{fnv1a64(data):016x}"


def slow_first_solve_session(work, levels=2, cap=1500):
    """WORK's cactus session on the cactus split LEVELS times (41k vertices at 2), solving to a
    tolerance of 1e-13 or CAP iterations: a first solve of many seconds on any machine, so that
    edits made after the window opens land while it runs (the 2.6k-vertex cactus's solve
    ends in a fraction of a second). Returns the session's path."""
    vertices, faces = read_obj_triangles(os.path.join(work, "cactus.obj"))
    for _ in range(levels):
        vertices, faces = subdivide_midpoint(vertices, faces)
    with open(os.path.join(work, "cactus-fine.obj"), "w") as f:
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in vertices)
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)
    session = os.path.join(work, "cactus-fine.session.json")
    with open(os.path.join(work, "cactus.session.json")) as f:
        data = json.load(f)
    data["mesh"] = {"path": "cactus-fine.obj", "vertex_count": len(vertices), "face_count": len(faces),
                    "hash": mesh_fingerprint_hash(vertices, faces)}
    data["solver"]["tolerance"] = 1e-13
    data["solver"]["max_iterations"] = cap
    with open(session, "w") as f:
        json.dump(data, f, indent=2)
    return session


def test_unsaved_pose(exe, out):
    """The pose on screen is unsaved work when the file would not bring it back: a save made while
    the solve was still running (reopening solves from the pose written, and may settle
    elsewhere). A document whose file holds no pose (the demo) is not modified by selecting or
    activating a group: the solve's first answer is what reopening shows."""
    work = cactus_session_folder(out, "unsaved-pose")
    ed = Editor(exe, work, os.path.join(work, "state"), "unsaved-pose-demo")
    try:
        ed.ready()
        ed.settled()
        ed.click_widget("group.1")
        s = ed.wait("the group active", lambda s: s["active_group"] == 1)
        if s["modified"]:
            raise Failure("activating a group of the demo marked it modified")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q on the demo after activating a group")
    finally:
        ed.close()
    # A slow solve, so the save lands while it runs: the cactus split once (10k vertices; on
    # the 2.6k-vertex one a quick machine had settled, 1071 iterations, before the save came).
    session = slow_first_solve_session(work, levels=1, cap=4000)
    ed = Editor(exe, work, os.path.join(work, "state"), "unsaved-pose", extra=[session])
    try:
        ed.ready()
        opened = ed.settled()
        ed.move_arm_along_y("0.25")
        ed.key("ctrl+s")
        ed.wait("the save", lambda s: s["saves"] >= 1)
        s = ed.settled()
        with open(os.path.join(work, "cactus-fine.pose"), "rb") as f:
            data = f.read()
        values = data[data.index(b"\n") + 1:]
        written = f"{fnv1a64(values):016x}"
        log(f"unsaved pose: saved {written}, settled at {s['pose']['hash']} after {s['solver']['iteration']} iterations, "
            f"modified {s['modified']}")
        if written == s["pose"]["hash"]:
            raise Failure("the save came after the solve had settled: this test needs a slower solve")
        if not s["modified"]:
            raise Failure("the solve went on after a save, and the document reads as unmodified")
        ed.key("ctrl+s")
        s = ed.wait("the second save", lambda s: s["saves"] >= 2)
        if s["modified"]:
            raise Failure("saved again once settled, the document still reads as modified")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q after saving the settled pose")
    finally:
        ed.close()
    log("unsaved pose test passed")


def test_edit_before_first_answer(exe, out):
    """A move and its exact inverse made while the opened file's first solve runs: the solve
    then settles from the moved iterate, not from the file's pose, so the pose on screen is not
    what reopening shows; the document must read as modified until undone back."""
    work = cactus_session_folder(out, "first-answer")
    # 800 iterations on 41k vertices: seconds to spare after the edits below (logged with the
    # iteration they landed at), and each of the three settles waited for here stays short.
    session = slow_first_solve_session(work, cap=800)
    # Selections and an undo between them during the first solve: the undo puts back the pose
    # its entry kept, an older iterate, and re-posts the file's own targets. No change.
    ed = Editor(exe, work, os.path.join(work, "state"), "first-answer-select", extra=[session])
    try:
        s = ed.ready()
        # The click only sets the scene (this part is about the first solve). The probe is the
        # arm's tip, which that solve is moving: on a slow machine the tip can leave the pixel
        # read from the status before the click lands there (a click on empty space, nothing
        # selected; seen once in CI), so it gets up to three tries, each logged.
        for attempt in range(3):
            ed.click(ed.status()["probe"]["pixel"])
            try:
                ed.wait("the vertex selected", lambda s: s["selected"] == 1, 8.0)
                break
            except Failure:
                if attempt == 2:
                    raise
                log(f"first answer: click {attempt + 1} selected nothing; clicking again")
        ed.key("a")
        ed.wait("all selected", lambda s: s["selected"] == s["vertices"])
        ed.key("ctrl+z")
        s = ed.wait("back to the one vertex", lambda s: s["selected"] == 1 and s["history_index"] == 1)
        log(f"first answer: the selection undone with the solver at iteration {s['solver']['iteration']} "
            f"({s['solver']['phase']}, generation {s['solver']['generation']})")
        if s["solver"]["phase"] in ("converged", "capped") and s["solver"]["posted_generation"] == 1:
            raise Failure("the first solve ended before the selection: this test needs a slower solve")
        s = ed.settled()
        log(f"first answer: after a selection and its undo during the first solve, modified {s['modified']}")
        if s["modified"]:
            raise Failure("a selection and its undo during the first solve read as a change")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q after a selection undone")
    finally:
        ed.close()
    ed = Editor(exe, work, os.path.join(work, "state"), "first-answer", extra=[session])
    try:
        s = ed.ready()
        y0 = s["groups"][1]["translation"][1]
        for amount in ("0.25", "-0.25"):
            ed.move_arm_along_y(amount)
        s = ed.wait("the move and its inverse", lambda s: s["modal"] == "" and s["history_index"] >= 2
                    and abs(s["groups"][1]["translation"][1] - y0) < 1e-12)
        log(f"first answer: the move and its inverse made with the solver at iteration {s['solver']['iteration']} "
            f"({s['solver']['phase']}, generation {s['solver']['generation']})")
        if s["solver"]["phase"] in ("converged", "capped") and s["solver"]["posted_generation"] == 1:
            raise Failure("the first solve ended before the edits: this test needs a slower solve")
        s = ed.settled()
        log(f"first answer: after the move and its inverse during the first solve, modified {s['modified']}")
        if not s["modified"]:
            raise Failure("a move and its inverse made during the first solve read as unmodified")
        for _ in range(s["history_index"]):
            ed.key("ctrl+z")
        ed.wait("back on the opened entry", lambda s: s["history_index"] == 0)
        s = ed.settled()
        if s["modified"]:
            raise Failure("undone back to the opened entry, the document still reads as modified")
        ed.key("ctrl+q")
        ed.expect_exit("Ctrl+Q back on the opened entry")
    finally:
        ed.close()
    log("edit before the first answer test passed")


def test_stop_signal(exe, out):
    """`kill` (SIGTERM) ends the editor without a question: with nothing unsaved its recovery lock
    goes; with an unsaved move, the move is written to the recovery file first, at once (not
    after the autosave's interval), and the next start offers it."""
    work = cactus_session_folder(out, "stop-signal")
    session = os.path.join(work, "cactus.session.json")
    state = os.path.join(work, "state")
    recovery_dir = os.path.join(state, "recovery")

    def leftovers():
        return sorted(os.listdir(recovery_dir)) if os.path.isdir(recovery_dir) else []

    ed = Editor(exe, work, state, "stop-clean", extra=[session])
    try:
        ed.ready()
        ed.settled()
        ed.proc.send_signal(signal.SIGTERM)
        ed.expect_exit("SIGTERM with nothing unsaved")
    finally:
        ed.close()
    if leftovers():
        raise Failure(f"SIGTERM with nothing unsaved left recovery files behind: {leftovers()}")
    ed = Editor(exe, work, state, "stop-unsaved", extra=[session, "--autosave-seconds", "600"])
    try:
        ed.ready()
        opened = ed.settled()
        ed.move_arm_along_y("0.25")
        moved = ed.wait("the move", lambda s: s["modal"] == "" and s["modified"])
        y = moved["groups"][1]["translation"][1]
        ed.proc.send_signal(signal.SIGTERM)
        ed.expect_exit("SIGTERM with an unsaved move")
    finally:
        ed.close()
    files = [f for f in leftovers() if f.endswith(".session.json")]
    if len(files) != 1:
        raise Failure(f"SIGTERM with an unsaved move kept no recovery session: {leftovers()}")
    with open(os.path.join(recovery_dir, files[0])) as f:
        kept = json.load(f)
    if abs(kept["groups"][1]["translation"][1] - y) > 1e-12 or y == opened["groups"][1]["translation"][1]:
        raise Failure(f"the recovery file does not hold the move: {kept['groups'][1]['translation']} against y {y}")
    ed = Editor(exe, work, state, "stop-again", extra=[session])
    try:
        ed.wait("the recovery prompt", lambda s: s["recovery_offered"] and s["modal"] == "recovery", 30.0)
        log("stop signal: the unsaved move was kept and is offered on the next start")
    finally:
        ed.close()
    log("stop signal test passed")


def test_typing_after_quick_select_all(exe, out):
    """Ctrl+A and the name typed after it, arriving in one frame (a slow frame on a big mesh or
    a busy machine): every character lands. The editor is stopped (SIGSTOP) while the keys are
    sent, so they all reach it in one batch. Before, the characters that came with Ctrl's held
    release were dropped as shortcuts ("id_after.obj" for "mid_after.obj")."""
    work = cactus_session_folder(out, "typing")
    ed = Editor(exe, work, os.path.join(work, "state"), "typing", extra=[os.path.join(work, "cactus.session.json")])
    try:
        ed.ready()
        ed.settled()
        for trial in range(3):
            ed.key("ctrl+e")
            ed.wait("the export dialog", lambda s: s["modal"] != "" and s.get("dialog_file_name") is not None)
            ed.frames(3)
            ed.proc.send_signal(signal.SIGSTOP)
            try:
                xdotool("key", "ctrl+a", "type", "--delay", "1", "mid_after.obj")
            finally:
                ed.proc.send_signal(signal.SIGCONT)
            s = ed.wait("the name typed", lambda s: s.get("dialog_file_name") == "mid_after.obj", 10.0)
            # Characters and a Ctrl chord after them in one batch: ImGui drops a frame's
            # characters when it sees Ctrl down, so the chord must wait for the next frame.
            ed.frames(3)
            ed.proc.send_signal(signal.SIGSTOP)
            try:
                xdotool("type", "--delay", "1", "xyz")  # type takes every argument after it as text
                xdotool("key", "ctrl+Left")
            finally:
                ed.proc.send_signal(signal.SIGCONT)
            s = ed.wait("the characters before the chord", lambda s: s.get("dialog_file_name") == "mid_after.objxyz", 10.0)
            ed.key("Escape")
            ed.wait("the dialog closed", lambda s: s["modal"] == "")
        log("typing: Ctrl+A and a name in one batch, then characters and Ctrl+Left in one, three times: every character kept")
        # One click on a Transform number field types into it (a double-click had been needed,
        # and the keys went to the viewport's shortcuts: A selected all, 3 changed the view).
        ed.click_widget("group.1")
        ed.wait("the arm's group active", lambda s: s["active_group"] == 1)
        r = ed.wait("the Translate fields", lambda s: "transform.translate" in s["widgets"])["widgets"]["transform.translate"]
        selected_before = ed.status()["selected"]
        ed.click((r[0] + 0.12 * (r[2] - r[0]), (r[1] + r[3]) / 2))
        ed.frames(3)
        ed.key("ctrl+a")
        type_text("0.375")
        ed.frames(2)
        ed.key("Return")
        s = ed.wait("the typed translation", lambda s: any(
            g["name"] == "right arm tip" and abs(g["translation"][0] - 0.375) < 1e-9 for g in s["groups"]))
        if s["selected"] != selected_before:
            raise Failure(f"typing into the Translate field also acted as shortcuts: {s['selected']} selected, "
                          f"{selected_before} before")
        log("typing: one click on Translate X, then 0.375 and Enter, moved the group there")
        # A value every solve would refuse (the arm a billion mesh sizes away) is not taken: the
        # group stays, the status bar says why, and there is nothing to undo. It had been kept
        # as an edit, with an input error until undone, and saved so.
        history = s["history"]
        ed.click((r[0] + 0.12 * (r[2] - r[0]), (r[1] + r[3]) / 2))
        ed.frames(3)
        ed.key("ctrl+a")
        type_text("1e9")
        ed.frames(2)
        ed.key("Return")
        s = ed.wait("the refusal", lambda s: "Translate refused: it would put vertex" in s["notice"])
        ed.frames(3)
        s = ed.status()
        arm = next(g for g in s["groups"] if g["name"] == "right arm tip")
        if abs(arm["translation"][0] - 0.375) > 1e-9 or s["history"] != history:
            raise Failure(f"a refused Translate value changed the group ({arm['translation']}) or the history "
                          f"({s['history']} entries, {history} before)")
        log(f"typing: Translate X 1e9 refused, the arm kept at 0.375, no history entry: {s['notice'][:110]}")
        # Capitals and underscores (Shift down and up around each) and the Enter after them in
        # one batch: the Enter lands as soon as after a name typed without Shift, not a frame or
        # two later for each Shift (117 frames for this name, against 8 without capitals).
        def frames_to_export(name):
            ed.key("ctrl+e")
            ed.wait("the export dialog", lambda s: s["modal"] != "" and s.get("dialog_file_name") is not None)
            ed.frames(3)
            ed.key("ctrl+a")
            ed.frames(3)
            ed.proc.send_signal(signal.SIGSTOP)
            try:
                start_frame = ed.status()["frame"]
                xdotool("type", "--delay", "1", name)
                xdotool("key", "Return")
            finally:
                ed.proc.send_signal(signal.SIGCONT)
            closed = None
            deadline = time.time() + 20.0
            while closed is None and time.time() < deadline:
                s = ed.status()
                if s is not None and s["modal"] == "":
                    closed = s
                time.sleep(0.005)
            if closed is None:
                raise Failure(f"the export dialog did not close after the typed name {name} and Enter")
            ed.wait("the export written", lambda s: os.path.exists(os.path.join(work, name)))
            return closed["frame"] - start_frame
        shifted = "Shifted_" + "".join(chr(ord("A") + i) + "_" for i in range(26)) + "Name.obj"
        plain = "plain-" + "".join(chr(ord("a") + i) + "-" for i in range(26)) + "name.obj"
        plain_frames = frames_to_export(plain)
        shifted_frames = frames_to_export(shifted)
        log(f"typing: {len(plain)} characters and Enter: the dialog closed {plain_frames} frames later; "
            f"{len(shifted)} with 54 Shift presses: {shifted_frames}")
        if shifted_frames > plain_frames + 6:
            raise Failure(f"the Enter after a typed name with capitals took {shifted_frames} frames to land, "
                          f"against {plain_frames} without them")
        # a.json and a.session.json write the same a.pose: saving as the one asks before the
        # other's pose is replaced, and says whose it is.
        first = os.path.join(work, "a.session.json")
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", first)
        ed.wait("the first save", lambda s: s["saves"] == 1 and s["modal"] == "" and os.path.exists(
            os.path.join(work, "a.pose")))
        second = os.path.join(work, "a.json")
        ed.enter_in_dialog("ctrl+shift+s", "Save session as", second)
        s = ed.wait("the replace question", lambda s: s["dialog_overwrite_asked"] == second)
        if "a.pose (the saved pose of a.session.json)" not in s["dialog_overwrite_names"]:
            raise Failure(f"the question does not say whose pose would be replaced: {s['dialog_overwrite_names']!r}")
        log(f"typing: save as a.json asks first: {s['dialog_overwrite_names']} already exists")
        ed.key("Escape")
        ed.wait("the dialog closed", lambda s: s["modal"] == "")
    finally:
        ed.close()
    log("typing test passed")


def test_brush_sweep(exe, out):
    """A brush stroke covers the mouse's whole path, not only where the frames sampled it: one
    jump of 200 px with the button held (one motion event, as on a slow frame of a big mesh)
    selects the swept band, not just a circle at each end. Then, left alone, the HUD's rate
    reads idle."""
    work = cactus_session_folder(out, "brush")
    ed = Editor(exe, work, os.path.join(work, "state"), "brush", extra=[os.path.join(work, "cactus.session.json")])
    try:
        s = ed.ready()
        s = ed.settled()
        ed.key("c")
        start = (s["probe"]["pixel"][0] - 10, s["probe"]["pixel"][1])
        end = (start[0] - 200, start[1])

        def stroke(a, b):
            ed.move(a)
            xdotool("mousedown", 1)
            ed.frames(2)
            if b != a:
                x, y = ed.at(b)
                xdotool("mousemove", x, y)
                ed.frames(3)
            xdotool("mouseup", 1)
            ed.frames(2)
            return ed.wait("the stroke's selection", lambda s: s["modal"] == "")["selected"]

        # Sampled only where the frames saw the mouse, the stroke would be these two dabs.
        ends = stroke(start, start) + stroke(end, end)
        swept = stroke(start, end)
        log(f"brush: dabs at the two ends select {ends} vertices together, a 200 px jump between them {swept}")
        if ends <= 0:
            raise Failure("brush dabs on the cactus selected nothing")
        if swept < 1.5 * ends:
            raise Failure(f"a 200 px brush stroke in one jump selected {swept} vertices, no more than its two end "
                          f"dabs ({ends}): the path between the frames was skipped")
        # B arms a box; C then gives the brush back (it had left the box armed), and a stroke that
        # starts off the mesh paints once it reaches it (it had orbited the view).
        ed.key("b")
        ed.wait("the box armed", lambda s: s["box_armed"])
        ed.key("c")
        ed.wait("the brush back, the box disarmed", lambda s: not s["box_armed"] and s["tool"] == "brush")
        ed.key("alt+a")
        ed.wait("nothing selected", lambda s: s["selected"] == 0)
        off = None
        for dx in range(60, 400, 20):
            ed.move((start[0] + dx, start[1]))
            if ed.status()["hover_vertex"] < 0:
                off = (start[0] + dx + 40, start[1])  # a brush radius clear of the silhouette
                break
        if off is None:
            raise Failure("found no point off the cactus to the right of the probe")
        from_off = stroke(off, start)
        log(f"brush: B then C leaves the brush on; a stroke from off the mesh onto it selects {from_off} vertices")
        if from_off <= 0:
            raise Failure("a brush stroke that started off the mesh selected nothing (it orbited the view?)")
        # The stroke's vertices (on the arm's tip) out of the arm's group and back in (Blender's
        # Remove / Assign): the group keeps its name and transform; Ctrl+Z takes a change back.
        ed.click_widget("group.1")
        s = ed.wait("the arm's group active, the stroke kept", lambda s: s["active_group"] == 1 and s["selected"] > 0)
        arm_before, history, stroke_count = s["groups"][1], s["history"], s["selected"]
        ed.click_widget("group.remove_selected")
        s = ed.wait("the stroke removed from the arm", lambda s: s["history"] == history + 1)
        removed = arm_before["vertices"] - s["groups"][s["active_group"]]["vertices"]
        if removed <= 0:
            raise Failure(f"Remove selected: the arm kept {s['groups'][s['active_group']]['vertices']} vertices ({s['notice']!r})")
        ed.click_widget("group.add_selected")
        s = ed.wait("the stroke added back", lambda s: s["history"] == history + 2)
        arm = s["groups"][s["active_group"]]
        if arm["name"] != arm_before["name"] or arm["translation"] != arm_before["translation"] \
                or arm["vertices"] != arm_before["vertices"]:
            raise Failure(f"Add selected: the group went from {arm_before} to {arm}")
        ed.key("ctrl+z")
        s = ed.wait("the addition undone", lambda s: s["groups"][s["active_group"]]["vertices"] == arm_before["vertices"] - removed)
        log(f"brush: Remove selected took {removed} of the stroke's {stroke_count} vertices from the arm's group, "
            f"Add selected gave them back ({arm['vertices']}, same name and transform), Ctrl+Z undid the addition")
        # A plain click on empty space still selects nothing and drops the active handle.
        ed.click_widget("group.1")
        ed.wait("the arm's group active", lambda s: s["active_group"] == 1)
        stroke(off, off)
        ed.wait("nothing selected, no active handle", lambda s: s["selected"] == 0 and s["active_group"] == -1)
        # Left alone, the editor waits for input: the HUD's rate must say so, not keep the strokes' rate.
        ed.park_mouse()
        ed.settled()
        idle = ed.wait("the HUD's rate to read idle", lambda s: s["fps"] == 0, 15.0)
        log(f"brush: left alone, the HUD reads idle at frame {idle['frame']}")
    finally:
        ed.close()
    log("brush sweep test passed")


def test_colour_view_toggle(exe, out):
    """The distortion view, left for the other colour views and back with the pose unchanged,
    shows the same colours again. Before, it showed a field of zeros (\"no distortion\") until
    the pose next changed: nothing asked for the pose on screen to be evaluated again."""
    work = cactus_session_folder(out, "colour")
    ed = Editor(exe, work, os.path.join(work, "state"), "colour", extra=[os.path.join(work, "cactus.session.json")])
    try:
        ed.ready()
        ed.settled()
        ed.park_mouse()
        box = (SCREEN[0] * 0.25, SCREEN[1] * 0.1, SCREEN[0] * 0.75, SCREEN[1] * 0.9)
        plain = os.path.join(work, "plain.ppm")
        first = os.path.join(work, "distortion-first.ppm")
        again = os.path.join(work, "distortion-again.ppm")

        def shot(path):
            ed.frames(3)
            time.sleep(0.5)
            ed.frames(2)
            screenshot(path)

        shot(plain)
        ed.key("v")
        ed.wait("the distortion view", lambda s: s["color_view"] == "distortion" and s["distortion_max"] > 0)
        shot(first)
        for view in ("stiffness", "ring_radius", "none"):
            ed.key("v")
            ed.wait(f"the {view} view", lambda s, view=view: s["color_view"] == view)
            ed.frames(2)
        ed.key("v")
        ed.wait("the distortion view again", lambda s: s["color_view"] == "distortion" and s["distortion_max"] > 0)
        shot(again)
        coloured = changed_pixels(plain, first, box)
        differ = changed_pixels(first, again, box)
        log(f"colour view: distortion changes {coloured} pixels of the plain view; back to it, {differ} differ")
        if coloured < 1000:
            raise Failure(f"the distortion view changed only {coloured} pixels of the plain view")
        if differ > 0.05 * coloured:
            raise Failure(f"back on the distortion view, {differ} pixels differ from its first showing "
                          f"(of {coloured} it colours): it does not show the pose's distortion again")
    finally:
        ed.close()
    log("colour view toggle test passed")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--arapedit", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--only", choices=["edit", "recovery", "sr-arap", "history-click", "cap-one", "unsaved-pose", "first-answer", "stop-signal", "typing", "brush", "colour", "relink", "recovery-moved", "scripts"])
    args = parser.parse_args()
    for tool in ("xdotool", "import"):
        if shutil.which(tool) is None:
            print(f"skipped: {tool} is not installed")
            return 0
    if not os.environ.get("DISPLAY"):
        print("error: no DISPLAY (run it under tests/e2e/with_xvfb.py)")
        return 1
    os.makedirs(args.out, exist_ok=True)
    started = time.time()
    try:
        if args.only in (None, "edit"):
            test_edit(args.arapedit, args.out)
        if args.only in (None, "recovery"):
            test_recovery(args.arapedit, args.out)
        if args.only in (None, "sr-arap"):
            test_sr_arap_put_back(args.arapedit, args.out)
        if args.only in (None, "history-click"):
            test_history_click_onto_equal_groups(args.arapedit, args.out)
        if args.only in (None, "cap-one"):
            test_iteration_cap_of_one(args.arapedit, args.out)
        if args.only in (None, "unsaved-pose"):
            test_unsaved_pose(args.arapedit, args.out)
        if args.only in (None, "first-answer"):
            test_edit_before_first_answer(args.arapedit, args.out)
        if args.only in (None, "stop-signal"):
            test_stop_signal(args.arapedit, args.out)
        if args.only in (None, "typing"):
            test_typing_after_quick_select_all(args.arapedit, args.out)
        if args.only in (None, "brush"):
            test_brush_sweep(args.arapedit, args.out)
        if args.only in (None, "colour"):
            test_colour_view_toggle(args.arapedit, args.out)
        if args.only in (None, "relink"):
            test_relink_changed_mesh(args.arapedit, args.out)
        if args.only in (None, "recovery-moved"):
            test_recovery_of_moved_mesh(args.arapedit, args.out)
        if args.only in (None, "scripts"):
            test_names_in_other_scripts(args.arapedit, args.out)
    except Failure as e:
        print(f"FAILED: {e}")
        return 1
    log(f"all passed in {time.time() - started:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
