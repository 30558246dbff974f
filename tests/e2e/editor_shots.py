#!/usr/bin/env python3
"""Screenshots and frame-rate measurements of the editor in Xvfb, driven by xdotool like
editor_e2e.py (same Editor helper; no test-only code path in the editor).

  rotate:  the cactus demo, a movable group on the right arm, rotate gizmo (E), a drag along
           the Z ring, the cursor left on the ring (hover highlight) -> OUT/editor-rotate.png
  paint:   the cactus posed by an X-axis drag, rigidity painted on the trunk (P), the distortion
           view (V) -> OUT/editor-paint.png, OUT/editor-distortion.png; checks the painted count,
           undo/redo of the stroke and a non-zero distortion.
  ring:    the cactus posed by an X-axis drag, the r-ring radius painted on the trunk (N) with the
           brush value 4 over the default r = 2 -> OUT/editor-ring.png; checks the painted count,
           the switch to the r-ring energy, undo/redo of the stroke, a Shift stroke lowering r to
           1, the panel's "Estimate r" (and its undo), and vertex_ring_radius in the autosaved
           session.
  fps:     MESH (e.g. the armadillo) opened, one vertex made a movable handle, its X axis dragged
           back and forth for SECONDS; prints the editor's own frame rate and frame-time split
           (update / scene / imgui / swap, from --debug-status) sampled during the drag.

  big:     a big MESH (e.g. /tmp/big/arma64.obj from arapedit_make_big_mesh, 2.7M vertices) opened
           in the background twice. (1) Ctrl+O over the cactus demo: the "Opening NAME (MB)…"
           modal and its phase in --debug-status, a screenshot of it -> OUT/editor-loading.png,
           Esc cancels (the cactus stays, the UI answers at once), Ctrl+Q quits while the reader
           still runs (the window goes at once). (2) MESH on the command line: phases sampled
           while it loads, time to first frame, a click + Ctrl+G handle, the factorization
           (waited for), a short X-axis drag, frame times, peak RSS (VmHWM) -> OUT/big.json.
           Minutes, not for CI.

Run in an X server, e.g. tests/e2e/with_xvfb.py --screen 1600x1000x24 -- editor_shots.py ...:
  editor_shots.py --arapedit BIN --out DIR --only rotate|paint|ring|fps|big [--mesh M] [--seconds S]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import editor_e2e as e2e  # noqa: E402

WINDOW = (1280, 800)


def window_png(ed, path):
    """The editor's window only (not the whole root), as PNG."""
    s = ed.status()
    x, y = s["window"]["x"], s["window"]["y"]
    w, h = s["window"]["width"], s["window"]["height"]
    tmp = path + ".ppm"
    e2e.screenshot(tmp)
    subprocess.run(["convert", tmp, "-crop", f"{w}x{h}+{x}+{y}", "+repage", "-strip", path], check=True)
    os.remove(tmp)
    e2e.log(f"wrote {path}")


def start(exe, work, name, extra=()):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    e2e.SCREEN = WINDOW
    ed = e2e.Editor(exe, work, os.path.join(work, "state"), name, extra)
    ed.ready()
    return ed


def shot_rotate(exe, out):
    ed = start(exe, os.path.join(out, "rotate"), "rotate")
    try:
        ed.park_mouse()
        # The demo's "right arm tip" handle: clicking one of its vertices makes it the active group.
        s0 = ed.settled()
        ed.click(s0["probe"]["pixel"])
        s = ed.wait("the arm's handle active", lambda s: s["active_group"] >= 0 and "gizmo" in s)
        e2e.log(f"active group {s['groups'][s['active_group']]['name']}")
        ed.key("e")
        s = ed.wait("the rotate gizmo", lambda s: s["gizmo"]["mode"] == "rotate" and len(s["gizmo"]["Z ring"]["points"]) > 8)
        pts = s["gizmo"]["Z ring"]["points"]
        a, b = pts[len(pts) // 4], pts[len(pts) // 4 + len(pts) // 6]
        e2e.log(f"drag the Z ring from {a} to {b}")
        ed.drag(a, b)
        ed.settled()
        s = ed.status()
        pts = s["gizmo"]["Z ring"]["points"]
        ed.move(pts[len(pts) // 2])  # hover: the ring under the cursor highlights
        ed.frames(4)
        time.sleep(0.3)
        window_png(ed, os.path.join(out, "editor-rotate.png"))
    finally:
        ed.close()


def pose_demo_arm(ed):
    """Poses the cactus demo: its "right arm tip" handle (found by the status probe) dragged 120
    pixels along its X arrow, then waits for the solve to settle."""
    ed.park_mouse()
    s0 = ed.settled()
    ed.click(s0["probe"]["pixel"])  # a vertex of the demo's "right arm tip" handle
    s = ed.wait("the arm's handle active", lambda s: s["active_group"] >= 0 and "gizmo" in s)
    e2e.drag_x_axis(ed, s, s["groups"][s["active_group"]]["name"], pixels=120)
    ed.settled()


def shot_paint(exe, out):
    ed = start(exe, os.path.join(out, "paint"), "paint")
    try:
        pose_demo_arm(ed)
        # Paint the trunk: a vertical stroke through the middle of the cactus on screen.
        empty = (WINDOW[0] / 2, 120)
        ed.click(empty)
        ed.wait("nothing active", lambda s: s["active_group"] == -1)
        ed.key("p")
        ed.wait("the paint tool", lambda s: s["tool"] == "paint")
        history = ed.status()["history"]
        cx = WINDOW[0] / 2 - 40
        ed.drag((cx, WINDOW[1] * 0.40), (cx, WINDOW[1] * 0.62), steps=24)
        s = ed.wait("painted vertices", lambda s: s["painted_vertices"] > 20 and s["history"] == history + 1)
        painted = s["painted_vertices"]
        e2e.log(f"{painted} vertices painted; history {history} -> {s['history']}")
        ed.settled()
        ed.move((cx + 160, WINDOW[1] * 0.5))
        time.sleep(0.3)
        window_png(ed, os.path.join(out, "editor-paint.png"))
        ed.key("ctrl+z")
        ed.wait("the stroke undone", lambda s: s["painted_vertices"] == 0)
        ed.key("ctrl+shift+z")
        ed.wait("the stroke redone", lambda s: s["painted_vertices"] == painted)
        ed.key("Escape")
        ed.key("v")
        s = ed.wait("the distortion view", lambda s: s["color_view"] == "distortion" and s["distortion_max"] > 0)
        e2e.log(f"distortion max {s['distortion_max']:.4g}")
        ed.settled()
        ed.park_mouse()
        time.sleep(0.5)
        window_png(ed, os.path.join(out, "editor-distortion.png"))
    finally:
        ed.close()


def shot_ring(exe, out):
    ed = start(exe, os.path.join(out, "ring"), "ring")
    try:
        pose_demo_arm(ed)
        ed.click((WINDOW[0] / 2, 120))
        ed.wait("nothing active", lambda s: s["active_group"] == -1)
        ed.key("n")
        s = ed.wait("the ring tool and its colour view",
                    lambda s: s["tool"] == "ring" and s["shown_field"] == "ring_radius")
        rr = s["ring_radius"]
        if rr["painted"] != 0 or rr["stored"] != 0 or s["energy"] == "r-ring":
            raise e2e.Failure(f"the demo should start unpainted with another energy: {rr}, {s['energy']}")
        energy_before = s["energy"]
        default_r, value = rr["default"], rr["brush_value"]
        history = s["history"]
        # Paint the trunk: the same vertical stroke as the rigidity shot.
        cx = WINDOW[0] / 2 - 40
        ed.drag((cx, WINDOW[1] * 0.40), (cx, WINDOW[1] * 0.62), steps=24)
        s = ed.wait("painted r", lambda s: s["ring_radius"]["painted"] > 20 and s["history"] == history + 1)
        rr = s["ring_radius"]
        painted = rr["painted"]
        e2e.log(f"{painted} vertices painted, r {rr['min']}..{rr['max']} (default {default_r}, brush {value}); "
                f"energy {energy_before} -> {s['energy']}; history {history} -> {s['history']}")
        if rr["max"] != value or rr["min"] != default_r or rr["stored"] != s["vertices"]:
            raise e2e.Failure(f"the stroke should paint r up to the brush value {value}: {rr}")
        if s["energy"] != "r-ring":
            raise e2e.Failure(f"painting r should select the r-ring energy, got {s['energy']}")
        s = ed.settled()
        ed.move((cx + 160, WINDOW[1] * 0.5))  # the brush circle and its "r 4" label beside the trunk
        time.sleep(0.3)
        window_png(ed, os.path.join(out, "editor-ring.png"))

        ed.key("ctrl+z")
        s = ed.wait("the stroke undone", lambda s: s["ring_radius"]["stored"] == 0 and s["energy"] == energy_before)
        ed.key("ctrl+shift+z")
        s = ed.wait("the stroke redone", lambda s: s["ring_radius"]["painted"] == painted and s["energy"] == "r-ring")
        e2e.log(f"undo/redo: painted {painted} -> 0 -> {s['ring_radius']['painted']}")

        # Shift lowers toward 1: a horizontal stroke across the trunk.
        history = s["history"]
        e2e.xdotool("keydown", "shift")
        try:
            ed.drag((cx - 60, WINDOW[1] * 0.5), (cx + 60, WINDOW[1] * 0.5), steps=24)
        finally:
            e2e.xdotool("keyup", "shift")
        s = ed.wait("r lowered to 1", lambda s: s["ring_radius"]["min"] == 1 and s["history"] == history + 1)
        e2e.log(f"Shift stroke: r {s['ring_radius']['min']}..{s['ring_radius']['max']}, "
                f"{s['ring_radius']['painted']} vertices differ from {default_r}")
        lowered = s["ring_radius"]

        # The panel's estimate: every vertex sized from the mesh, one undo step.
        history = s["history"]
        ed.click_widget("ring.estimate")
        s = ed.wait("the estimate", lambda s: s["history"] == history + 1)
        est = s["ring_radius"]
        e2e.log(f"Estimate r: r {est['min']}..{est['max']}, {est['painted']} vertices differ from {default_r}")
        if not (1 <= est["min"] <= est["max"] <= est["brush_max"]) or est == lowered:
            raise e2e.Failure(f"the estimate should change r within [1, max]: {est}")
        ed.key("ctrl+z")
        s = ed.wait("the estimate undone", lambda s: s["ring_radius"] == lowered)

        # The session carries the painted r: the autosaved recovery file comes to hold it. (Read
        # the file rather than count autosaves: one may land between the undo and this check.)
        def autosaved_solver(s):
            try:
                with open(s["recovery_file"]) as f:
                    return json.load(f)["solver"]
            except (OSError, ValueError, KeyError, TypeError):
                return None

        def holds_painted_r(s):
            solver = autosaved_solver(s)
            if not solver:
                return False
            r = solver.get("vertex_ring_radius", [])
            return solver.get("energy") == "r-ring" and len(r) == s["vertices"] and min(r) == 1 and \
                sum(1 for x in r if x != solver["ring_radius"]) == lowered["painted"]

        s = ed.wait("an autosave holding the painted r", holds_painted_r, 30.0)
        r = autosaved_solver(s)["vertex_ring_radius"]
        e2e.log(f"autosaved session: energy r-ring, {len(r)} vertex_ring_radius values, r {min(r)}..{max(r)}")
        ed.key("Escape")
        ed.wait("the select tool", lambda s: s["tool"] == "select")
    finally:
        ed.close()


def measure_fps(exe, out, mesh, seconds, full_detail, drag_triangles=None):
    extra = (mesh,) if drag_triangles is None else (mesh, "--drag-triangles", str(drag_triangles))
    ed = start(exe, os.path.join(out, "fps"), "fps", extra=extra)
    try:
        s = ed.wait("the mesh and its probe", lambda s: s["vertices"] > 0 and "probe" in s, 120)
        e2e.log(f"{s['vertices']} vertices, {s['faces']} triangles")
        if full_detail:
            ed.click_widget("view.simplify")  # the View panel's checkbox, as a user would
            ed.wait("simplification off", lambda s: not s["simplify_while_dragging"], 10)
        elif s["faces"] > 30000:
            s = ed.wait("the simplified drag surface", lambda s: s["simplified_faces"] > 0, 60)
            e2e.log(f"dragging draws {s['simplified_faces']} of {s['faces']} triangles")
        ed.park_mouse()
        s, name, _ = e2e.select_and_make_group(ed, use_shortcut=True)
        ed.settled()
        axis = s["gizmo"]["X axis"]
        a, b = axis["from"], axis["to"]
        length = math.hypot(b[0] - a[0], b[1] - a[1])
        d = ((b[0] - a[0]) / length, (b[1] - a[1]) / length)
        start_p = (a[0] + 0.6 * (b[0] - a[0]), a[1] + 0.6 * (b[1] - a[1]))
        ed.move(start_p)
        e2e.xdotool("mousedown", 1)
        ed.frames(2)
        samples = []
        t0 = time.time()
        i = 0
        next_sample = t0 + 1.5  # after the first factorization
        shot_at = t0 + seconds / 2  # what the user sees mid-drag
        while time.time() - t0 < seconds:
            # Back and forth along the axis, 2 px per step, ~60 moves a second.
            phase = (i % 120) / 60.0
            off = 60.0 * (phase if phase <= 1.0 else 2.0 - phase)
            x, y = ed.at((start_p[0] + off * d[0], start_p[1] + off * d[1]))
            e2e.xdotool("mousemove", x, y)
            i += 1
            time.sleep(1 / 60)
            if shot_at and time.time() >= shot_at:
                shot_at = None
                e2e.screenshot(os.path.join(out, "fps-during-drag.png"))
            if time.time() >= next_sample:
                next_sample += 1.0
                st = ed.status()
                if st:
                    e2e.log(f"frame {st['frame']} fps {st['fps']:.1f} frame_ms {st['frame_ms']} "
                            f"solver {st['solver']['phase']} {st['solver']['iterations_per_second']:.0f} it/s, "
                            f"{st['solver'].get('previews', -1)} of {st['solver'].get('frames', -1)} frames previews, "
                            f"update latency {st['solver'].get('update_latency_ms', -1):.1f} ms")
                    samples.append({"frame": st["frame"], "t": time.time(), "fps": st["fps"], **st["frame_ms"],
                                    "ips": st["solver"]["iterations_per_second"],
                                    "previews": st["solver"].get("previews", -1), "solver_frames": st["solver"].get("frames", -1),
                                    "update_latency_ms": st["solver"].get("update_latency_ms", -1),
                                    "simplified": st["drawing_simplified"],
                                    "factorization_seconds": st["solver"]["factorization_seconds"]})
        e2e.xdotool("mouseup", 1)
        ed.frames(2)
        ed.settled()
        e2e.screenshot(os.path.join(out, "fps-after-drag.png"))
        if not samples:
            raise e2e.Failure("no frame-rate samples during the drag")
        # Frames drawn per wall second over the sampled span: independent of the editor's own
        # estimate (which leaves out intervals > 200 ms as idle waits).
        span = samples[-1]["t"] - samples[0]["t"]
        drawn = (samples[-1]["frame"] - samples[0]["frame"]) / span if span > 0 else 0.0
        fps = sorted(x["fps"] for x in samples)
        median = fps[len(fps) // 2]
        keys = ("update", "scene", "imgui", "swap", "worst_total", "status_write")
        mean = {k: sum(x[k] for x in samples) / len(samples) for k in keys}
        ips = sum(x["ips"] for x in samples) / len(samples)
        result = {"mesh": mesh, "vertices": s["vertices"], "faces": s["faces"],
                  "drawn_faces": s["simplified_faces"] if all(x["simplified"] for x in samples) else s["faces"],
                  "simplified_in_every_sample": all(x["simplified"] for x in samples),
                  "samples": len(samples), "frames_per_wall_second": drawn,
                  "mouse_moves_per_second": i / seconds, "fps_median": median,
                  "fps_min": fps[0], "fps_max": fps[-1],
                  "factorization_seconds": samples[-1]["factorization_seconds"], "frame_ms_mean": mean, "solver_iterations_per_second": ips,
                  "solver_frames_during_drag": samples[-1]["solver_frames"] - samples[0]["solver_frames"],
                  "previews_during_drag": samples[-1]["previews"] - samples[0]["previews"],
                  "update_latency_ms_samples": [x["update_latency_ms"] for x in samples]}
        print(json.dumps(result, indent=1))
        with open(os.path.join(out, "fps.json"), "w") as f:
            json.dump(result, f, indent=1)
    finally:
        ed.close()


def proc_memory(pid):
    """VmRSS and VmHWM (peak RSS) of a process, in MiB."""
    out = {}
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key in ("VmRSS", "VmHWM"):
                    out[key] = int(value.split()[0]) / 1024.0
    except OSError:
        pass
    return out


def frame_time_samples(ed, seconds, label):
    """The editor's own frame-time split, sampled once a second for `seconds`."""
    samples = []
    end = time.time() + seconds
    while time.time() < end:
        time.sleep(1.0)
        st = ed.status()
        if st:
            samples.append({"frame": st["frame"], "t": time.time(), **st["frame_ms"],
                            "phase": st["solver"]["phase"]})
    if len(samples) < 2:
        return {}
    span = samples[-1]["t"] - samples[0]["t"]
    keys = ("update", "scene", "imgui", "swap", "worst_total", "status_write")
    result = {"frames_per_wall_second": (samples[-1]["frame"] - samples[0]["frame"]) / span if span > 0 else 0.0,
              **{k: samples[-1][k] for k in keys}}
    e2e.log(f"{label}: {result}")
    return result


def wait_loaded(ed, started, timeout, on_sample=None):
    """Samples the open progress until the opened mesh's first frame; returns the samples."""
    samples = []
    deadline = time.time() + timeout
    while time.time() < deadline:
        if ed.proc.poll() is not None:
            raise e2e.Failure(f"the editor exited (code {ed.proc.returncode}) while loading")
        st = ed.status()
        if st and "open" in st:
            o = st["open"]
            mem = proc_memory(ed.proc.pid)
            sample = {"t": round(time.time() - started, 2), "frame": st["frame"], "modal": st["modal"],
                      "phase": o.get("phase", "-") if o["busy"] else "done", "rss_mib": round(mem.get("VmRSS", 0))}
            if not samples or (sample["phase"], sample["modal"]) != (samples[-1]["phase"], samples[-1]["modal"]) or \
                    sample["t"] - samples[-1]["t"] >= 5:
                e2e.log(f"loading: {sample}")
            samples.append(sample)
            if on_sample:
                on_sample(st, sample)
            if not o["busy"] and o["last"]["first_frame"] > 0 and st["vertices"] == o["last"]["vertices"] and \
                    o["last"]["name"] != "cactus demo":
                return st, samples
        time.sleep(0.25)
    raise e2e.Failure(f"the mesh did not load within {timeout} s; last status {json.dumps(ed.status())[:2000]}")


def big_ctrl_o(exe, out, mesh):
    """Ctrl+O over the demo: the modal, its screenshot, Esc, then Ctrl+Q while the reader runs."""
    result = {}
    ed = start(exe, os.path.join(out, "big-open"), "big-open")
    try:
        demo_vertices = ed.status()["vertices"]
        ed.park_mouse()
        ed.key("ctrl+o")
        ed.wait("the open dialog", lambda s: s["dialog"] == 1 and s["modal"].startswith("Open "))
        e2e.xdotool("type", "--delay", "20", mesh)
        ed.frames(2)
        t0 = time.time()
        ed.key("Return")
        s = ed.wait("the opening modal", lambda s: s["modal"] == "opening" and s["open"]["busy"], 20)
        e2e.log(f"modal 'opening' {time.time() - t0:.2f} s after Enter: phase {s['open']['phase']}")
        if s["vertices"] != demo_vertices:
            raise e2e.Failure("the demo should stay open behind the modal")
        # Let the elapsed time and the bar move, then show it.
        ed.wait("a few seconds of reading", lambda s: s["open"]["busy"] and s["open"]["elapsed"] > 2.5, 30)
        frames_before = ed.status()["frame"]
        time.sleep(1.0)
        s = ed.status()
        result["frames_per_second_while_reading"] = s["frame"] - frames_before
        window_png(ed, os.path.join(out, "editor-loading.png"))
        s = ed.status()
        result["status_while_reading"] = s["open"]
        if not s["open"]["busy"] or s["modal"] != "opening":
            raise e2e.Failure(f"expected the opening modal still up: {s['open']}")
        t1 = time.time()
        ed.key("Escape")
        s = ed.wait("the open cancelled", lambda s: not s["open"]["busy"] and s["modal"] == "", 10)
        result["cancel_seconds"] = round(time.time() - t1, 2)
        if s["vertices"] != demo_vertices:
            raise e2e.Failure(f"after Esc the demo ({demo_vertices} vertices) should be shown, got {s['vertices']}")
        e2e.log(f"Esc: cancelled in {result['cancel_seconds']} s, the demo still shown")
        # Open again and quit while it reads: the window must go at once.
        ed.key("ctrl+o")
        ed.wait("the open dialog", lambda s: s["dialog"] == 1 and s["modal"].startswith("Open "))
        ed.key("ctrl+a")  # the field still holds the last path: type over it
        e2e.xdotool("type", "--delay", "20", mesh)
        ed.frames(2)
        ed.key("Return")
        ed.wait("the opening modal again", lambda s: s["modal"] == "opening", 20)
        time.sleep(1.0)
        t2 = time.time()
        # Not ed.key(): it waits for frames, and the point is that none come after the quit.
        e2e.xdotool("keydown", "ctrl+q")
        time.sleep(0.5)
        e2e.xdotool("keyup", "ctrl+q")
        gone = None
        while time.time() - t2 < 120:
            r = subprocess.run(["xdotool", "search", "--onlyvisible", "--name", " - arapedit$"], capture_output=True)
            if gone is None and r.returncode != 0:
                gone = time.time() - t2
            if ed.proc.poll() is not None:
                break
            time.sleep(0.1)
        result["quit_window_gone_seconds"] = round(gone, 2) if gone is not None else None
        result["quit_process_exit_seconds"] = round(time.time() - t2, 2)
        result["quit_exit_code"] = ed.proc.returncode
        e2e.log(f"Ctrl+Q while reading: window gone after {result['quit_window_gone_seconds']} s, "
                f"process exited after {result['quit_process_exit_seconds']} s (code {ed.proc.returncode})")
        if ed.proc.returncode != 0:
            raise e2e.Failure(f"the editor exited with {ed.proc.returncode}")
    finally:
        ed.close()
    return result


def big_command_line(exe, out, mesh):
    """The mesh as the command-line argument: phases, first frame, a handle, factorization, a drag."""
    result = {"mesh": mesh, "bytes": os.path.getsize(mesh)}
    work = os.path.join(out, "big")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    e2e.SCREEN = WINDOW
    started = time.time()
    ed = e2e.Editor(exe, work, os.path.join(work, "state"), "big", (mesh,))
    try:
        s, samples = wait_loaded(ed, started, 600)
        o = s["open"]["last"]
        result["vertices"] = s["vertices"]
        result["phases_seconds"] = {k: round(o[k], 2) for k in
                                    ("read", "subdivide", "fingerprint", "read_total", "install", "upload",
                                     "first_frame")}
        result["first_frame_scene_ms"] = round(o["first_frame_scene_ms"])
        result["first_frame_wall_seconds"] = round(time.time() - started, 1)
        result["modal_frames_while_loading"] = sum(1 for x in samples if x["modal"] == "opening")
        result["loading_samples"] = samples[::max(1, len(samples) // 40)]
        result["rss_after_load_mib"] = proc_memory(ed.proc.pid)
        e2e.log(f"loaded: {result['phases_seconds']}; memory {result['rss_after_load_mib']}")
        ed.focus(s)
        ed.park_mouse()
        result["frame_ms_loaded_idle"] = frame_time_samples(ed, 6, "idle after load")
        s = ed.wait("the picking structure and the probe",
                    lambda s: not s["open"]["picking_busy"] and s["open"]["last"]["picking_ready"] > 0 and "probe" in s, 120)
        result["picking_seconds"] = round(s["open"]["last"]["picking"], 2)
        result["picking_ready_seconds"] = round(s["open"]["last"]["picking_ready"], 2)
        e2e.log(f"picking ready {result['picking_ready_seconds']} s after the start (build {result['picking_seconds']} s)")
        probe = s["probe"]["pixel"]
        e2e.log(f"click vertex {s['probe']['vertex']} at {probe}")
        t0 = time.time()
        ed.click(probe)
        ed.wait("one selected vertex", lambda s: s["selected"] == 1, 60)
        ed.key("ctrl+g")
        s = ed.wait("the new movable group and its gizmo",
                    lambda s: len(s["groups"]) == 1 and "gizmo" in s, 60)
        result["click_to_group_seconds"] = round(time.time() - t0, 1)
        name = s["groups"][0]["name"]
        t1 = time.time()
        shot = False
        fact = None
        while time.time() - t1 < 900:
            st = ed.status()
            if st:
                phase = st["solver"]["phase"]
                if phase == "factorizing" and not shot and time.time() - t1 > 3:
                    window_png(ed, os.path.join(work, "factorizing.png"))
                    shot = True
                if phase in ("solving", "converged", "capped") and fact is None:
                    fact = time.time() - t1
                    e2e.log(f"factorized after {fact:.1f} s (phase {phase})")
                    break
            time.sleep(0.5)
        if fact is None:
            raise e2e.Failure("the factorization did not finish within 900 s")
        result["factorization_wall_seconds"] = round(fact, 1)
        result["rss_after_factorization_mib"] = proc_memory(ed.proc.pid)
        s = ed.status()
        e2e.drag_x_axis(ed, s, name, pixels=40)
        result["frame_ms_after_drag"] = frame_time_samples(ed, 15, "after the drag (solving)")
        s = ed.status()
        result["solver_after_drag"] = s["solver"]
        result["memory_end_mib"] = proc_memory(ed.proc.pid)
        e2e.log(f"memory {result['memory_end_mib']}")
    finally:
        ed.close()
    return result


def shot_big(exe, out, mesh):
    if not os.path.exists(mesh):
        raise e2e.Failure(f"{mesh} does not exist (make it with arapedit_make_big_mesh)")
    result = {"ctrl_o": big_ctrl_o(exe, out, mesh), "command_line": big_command_line(exe, out, mesh)}
    print(json.dumps(result, indent=1))
    with open(os.path.join(out, "big.json"), "w") as f:
        json.dump(result, f, indent=1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--arapedit", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--only", choices=["rotate", "paint", "ring", "fps", "big"], required=True)
    p.add_argument("--mesh", default=os.path.join(os.path.dirname(__file__), "../../../shared/meshes/armadillo.obj"))
    p.add_argument("--seconds", type=float, default=8.0)
    p.add_argument("--drag-triangles", type=int, help="fps: the editor's --drag-triangles budget")
    p.add_argument("--full-detail", action="store_true", help="fps: untick 'Simplify while dragging' first")
    p.add_argument("--window", default="1280x800", help="editor window size WxH (fps: pixel cost)")
    a = p.parse_args()
    a.arapedit = os.path.abspath(a.arapedit)
    global WINDOW
    WINDOW = tuple(int(v) for v in a.window.split("x"))
    os.makedirs(a.out, exist_ok=True)
    try:
        if a.only == "rotate":
            shot_rotate(a.arapedit, a.out)
        elif a.only == "paint":
            shot_paint(a.arapedit, a.out)
        elif a.only == "ring":
            shot_ring(a.arapedit, a.out)
        elif a.only == "big":
            shot_big(a.arapedit, a.out, os.path.abspath(a.mesh))
        else:
            measure_fps(a.arapedit, a.out, os.path.abspath(a.mesh), a.seconds, a.full_detail, a.drag_triangles)
    except e2e.Failure as e:
        print(f"FAILED: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
