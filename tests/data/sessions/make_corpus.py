#!/usr/bin/env python3
"""Writes the session bad-input corpus (issue 9) next to this script, plus MANIFEST.txt.

Every file is a small mutation of one valid session for tetra.off. MANIFEST.txt lists, one
per line, `FILE<TAB>error|ok<TAB>SUBSTRING`: for `error` the load must throw a message
containing SUBSTRING; for `ok` it must load and one warning must contain SUBSTRING (or
SUBSTRING is '-' for no expectation). tests/session/session_corpus_test.cpp checks it.
Rerun after changing the format; the output is deterministic.
"""
import copy
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def tetra_hash():
    # FNV-1a 64 over: vertex count (8 bytes LE), face count (8), coordinates as IEEE bits
    # (8 each, row by row), face indices (4 each) -- as arapedit::fingerprint_of.
    V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    F = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    data = struct.pack("<qq", len(V), len(F))
    for v in V:
        data += struct.pack("<ddd", *map(float, v))
    for f in F:
        data += struct.pack("<iii", *f)
    h = 0xCBF29CE484222325
    for b in data:
        h ^= b
        h = (h * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


BASE = {
    "format": "arapedit-session",
    "version": "1.0",
    "mesh": {"path": "tetra.off", "vertex_count": 4, "face_count": 4, "hash": tetra_hash()},
    "solver": {"energy": "spokes", "weights": "clamped", "max_iterations": 50, "tolerance": 1e-6,
               "anderson_history": 0, "sr_alpha": 0.02, "ring_radius": 2, "material_lambda": 10.0},
    "groups": [
        {"name": "base", "role": "anchor", "translation": [0, 0, 0],
         "rotation": {"w": 1, "x": 0, "y": 0, "z": 0}, "pivot": [0.5, 0, 0],
         "color": [0.2, 0.4, 0.9], "visible": True, "vertices": [0, 1]},
        {"name": "tip", "role": "movable", "translation": [0, 0, 0.5],
         "rotation": {"w": 1, "x": 0, "y": 0, "z": 0}, "pivot": [0, 0, 1],
         "color": [0.9, 0.5, 0.1], "visible": True, "vertices": [3]},
    ],
    "camera": {"target": [0.25, 0.25, 0.25], "yaw_degrees": 30, "pitch_degrees": 20,
               "distance": 3, "fov_degrees": 45},
}

entries = []


def text(name, content, kind, expect):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(content if isinstance(content, bytes) else content.encode("utf-8"))
    entries.append((name, kind, expect))


def mutate(name, fn, kind, expect):
    s = copy.deepcopy(BASE)
    fn(s)
    text(name, json.dumps(s, indent=2) + "\n", kind, expect)


def setv(path, value):
    def fn(s):
        node = s
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = value
    return fn


def delete(path):
    def fn(s):
        node = s
        for key in path[:-1]:
            node = node[key]
        del node[path[-1]]
    return fn


valid = json.dumps(BASE, indent=2) + "\n"
text("valid.json", valid, "ok", "-")

# Not JSON at all, or broken JSON.
text("empty.json", "", "error", "not valid JSON")
text("whitespace_only.json", "  \n\t\n", "error", "not valid JSON")
text("plain_text.json", "hello session\n", "error", "not valid JSON")
text("truncated.json", valid[: len(valid) // 2], "error", "not valid JSON")
text("trailing_garbage.json", valid + "}}\n", "error", "not valid JSON")
text("binary_garbage.json", bytes(range(256)) * 4, "error", ":1: NUL byte: this is binary data, not a session (JSON text)")
# The message quotes the bad byte escaped, not raw (which garbled the terminal).
text("invalid_utf8_name.json", valid.replace('"base"', '"ba\xff\xfese"').encode("latin-1"), "error",
     "not valid JSON: syntax error while parsing value - invalid string: ill-formed UTF-8 byte; last read: '\"ba\\xff'")
text("nan_literal.json", valid.replace('"translation": [\n        0,\n        0,\n        0.5', '"translation": [\n        NaN,\n        0,\n        0.5'), "error", "NaN and Infinity are not valid JSON numbers")
text("infinity_literal.json", valid.replace('"tolerance": 1e-06', '"tolerance": Infinity'), "error", "NaN and Infinity are not valid JSON numbers")
text("number_overflow.json", valid.replace('"tolerance": 1e-06', '"tolerance": 1e999'), "error", ":14:18: the number 1e999 is beyond double's range")
# The same digits in a string before it are no number: the position is the number's.
text("number_overflow_after_string.json",
     valid.replace('"tolerance": 1e-06', '"tolerance": 1e999')
          .replace('"format": "arapedit-session",', '"format": "arapedit-session", "note": "1e999 x",'),
     "error", ":14:18: the number 1e999 is beyond double's range")
text("duplicate_key.json", valid.replace('"name": "tip",', '"name": "tip",\n      "name": "tip2",'), "error", "key 'name' appears twice")
text("deep_nesting.json", valid.replace('"format"', '"x": ' + "[" * 200 + "]" * 200 + ',\n  "format"'), "error", "nested deeper than")
text("top_level_array.json", "[" + valid + "]", "error", "(top level): expected a JSON object, got an array")
text("top_level_string.json", '"arapedit-session"', "error", "expected a JSON object, got a string")

# Format and version.
mutate("missing_format.json", delete(["format"]), "error", "format: missing or wrong")
mutate("wrong_format.json", setv(["format"], "blender-scene"), "error", "format: missing or wrong")
mutate("format_number.json", setv(["format"], 1), "error", "format: missing or wrong")
mutate("missing_version.json", delete(["version"]), "error", "version: missing (required field)")
mutate("version_number.json", setv(["version"], 1.0), "error", "version: expected a string, got the number 1.0")
mutate("version_no_minor.json", setv(["version"], "1"), "error", "is not of the form MAJOR.MINOR")
mutate("version_letters.json", setv(["version"], "one.zero"), "error", "is not of the form MAJOR.MINOR")
mutate("version_major_2.json", setv(["version"], "2.0"), "error", "format version 2.0 is not supported")
mutate("version_major_0.json", setv(["version"], "0.9"), "error", "format version 0.9 is not supported")

# mesh.
mutate("missing_mesh.json", delete(["mesh"]), "error", "mesh: missing (required field)")
mutate("mesh_string.json", setv(["mesh"], "tetra.off"), "error", "mesh: expected an object, got a string")
mutate("missing_mesh_path.json", delete(["mesh", "path"]), "error", "mesh.path: missing (required field)")
mutate("mesh_path_number.json", setv(["mesh", "path"], 7), "error", "mesh.path: expected a string, got the integer 7")
mutate("mesh_path_empty.json", setv(["mesh", "path"], ""), "error", "mesh.path: is empty")
mutate("mesh_file_missing.json", setv(["mesh", "path"], "no_such_mesh.off"), "error", "does not exist")
mutate("missing_vertex_count.json", delete(["mesh", "vertex_count"]), "error", "mesh.vertex_count: missing (required field)")
mutate("vertex_count_string.json", setv(["mesh", "vertex_count"], "4"), "error", "mesh.vertex_count: expected an integer, got a string")
mutate("vertex_count_float.json", setv(["mesh", "vertex_count"], 4.0), "error", "mesh.vertex_count: expected an integer, got the number 4.0")
mutate("vertex_count_negative.json", setv(["mesh", "vertex_count"], -4), "error", "mesh.vertex_count: must be in [0, 2147483647], got -4")
mutate("vertex_count_huge.json", setv(["mesh", "vertex_count"], 10**15), "error", "mesh.vertex_count: must be in [0, 2147483647], got 1000000000000000")
mutate("missing_face_count.json", delete(["mesh", "face_count"]), "error", "mesh.face_count: missing (required field)")
mutate("face_count_null.json", setv(["mesh", "face_count"], None), "error", "mesh.face_count: expected an integer, got null")
mutate("missing_hash.json", delete(["mesh", "hash"]), "error", "mesh.hash: missing (required field)")
mutate("hash_number.json", setv(["mesh", "hash"], 12345), "error", "mesh.hash: expected a string, got the integer 12345")
mutate("hash_short.json", setv(["mesh", "hash"], "abc"), "error", "mesh.hash: 'abc' is not 16 lower-case hexadecimal digits")
mutate("hash_not_hex.json", setv(["mesh", "hash"], "zzzzzzzzzzzzzzzz"), "error", "is not 16 lower-case hexadecimal digits")

# solver.
mutate("solver_array.json", setv(["solver"], []), "error", "solver: expected an object, got an array")
mutate("energy_unknown.json", setv(["solver", "energy"], "stretchy"), "error", "solver.energy:")
mutate("energy_number.json", setv(["solver", "energy"], 3), "error", "solver.energy: expected a string, got the integer 3")
mutate("weights_unknown.json", setv(["solver", "weights"], "uniform"), "error", "solver.weights:")
mutate("max_iterations_zero.json", setv(["solver", "max_iterations"], 0), "error", "solver.max_iterations: must be in [1, 2147483647], got 0")
mutate("max_iterations_2_40.json", setv(["solver", "max_iterations"], 2**40), "error", "solver.max_iterations: must be in [1, 2147483647], got 1099511627776")
mutate("max_iterations_string.json", setv(["solver", "max_iterations"], "50"), "error", "solver.max_iterations: expected an integer, got a string")
mutate("max_iterations_float.json", setv(["solver", "max_iterations"], 50.5), "error", "solver.max_iterations: expected an integer, got the number 50.5")
mutate("max_iterations_bool.json", setv(["solver", "max_iterations"], True), "error", "solver.max_iterations: expected an integer, got true")
mutate("tolerance_negative.json", setv(["solver", "tolerance"], -1e-3), "error", "solver.tolerance: must be a finite number >= 0")
mutate("tolerance_string.json", setv(["solver", "tolerance"], "1e-4"), "error", "solver.tolerance: expected a number, got a string")
mutate("anderson_negative.json", setv(["solver", "anderson_history"], -2), "error", "solver.anderson_history: must be in [0, 50], got -2")
mutate("anderson_huge.json", setv(["solver", "anderson_history"], 1000000000), "error", "solver.anderson_history: must be in [0, 50], got 1000000000")
mutate("ring_radius_zero.json", setv(["solver", "ring_radius"], 0), "error", "solver.ring_radius: must be in [1, 32], got 0")
mutate("ring_radius_huge.json", setv(["solver", "ring_radius"], 1000000), "error", "solver.ring_radius: must be in [1, 32], got 1000000")
mutate("material_lambda_zero.json", setv(["solver", "material_lambda"], 0.0), "error", "solver.material_lambda: must be a finite number > 0")


def energy_with(energy, field, value):
    def fn(s):
        s["solver"]["energy"] = energy
        s["solver"][field] = value
    return fn


# From ~1e24 the penalty swamps the cell's energy in double precision: wrong poses, "converged".
# The bounds are the solver's, for the energy in use (another energy's large value loads).
mutate("material_lambda_1e40.json", energy_with("material", "material_lambda", 1e40), "error",
       "solver.material_lambda: must be in (0, 1e+12] for material, got 1e+40")
mutate("material_lambda_just_over.json", energy_with("material", "material_lambda", 1.0000001e12), "error",
       "got 1000000100000")
mutate("material_lambda_1e40_unused.json", setv(["solver", "material_lambda"], 1e40), "ok", "-")
mutate("sr_alpha_1e308.json", energy_with("sr-arap", "sr_alpha", 1e308), "error",
       "solver.sr_alpha: must be in [0, 1e+06] for sr-arap, got 1e+308")
mutate("stiffness_not_array.json", setv(["solver", "vertex_stiffness"], 1.0), "error", "solver.vertex_stiffness: expected an array, got the number 1.0")
mutate("stiffness_wrong_length.json", setv(["solver", "vertex_stiffness"], [1.0, 1.0]), "error", "solver.vertex_stiffness: has 2 entries but the mesh has 4 vertices")
mutate("stiffness_zero.json", setv(["solver", "vertex_stiffness"], [1.0, 0.0, 1.0, 1.0]), "error", "solver.vertex_stiffness[1]: must be in [1e-06, 1e+06], got 0")
# One cell a trillion times stiffer than its neighbours had set the solve's zero energy: it
# stopped at once, "converged", with the mesh torn.
mutate("stiffness_1e18.json", setv(["solver", "vertex_stiffness"], [1.0, 1e18, 1.0, 1.0]), "error", "solver.vertex_stiffness[1]: must be in [1e-06, 1e+06], got 1e+18")
mutate("stiffness_range_ends.json", setv(["solver", "vertex_stiffness"], [1e-6, 1e6, 1.0, 1.0]), "ok", "-")
mutate("stiffness_null.json", setv(["solver", "vertex_stiffness"], [1.0, None, 1.0, 1.0]), "error", "solver.vertex_stiffness[1]: expected a number, got null")

# groups.
mutate("missing_groups.json", delete(["groups"]), "error", "groups: missing (required field)")
mutate("groups_object.json", setv(["groups"], {"base": {}}), "error", "groups: expected an array, got an object")
mutate("group_not_object.json", setv(["groups", 1], [3]), "error", "groups[1]: expected an object, got an array")
mutate("group_missing_name.json", delete(["groups", 1, "name"]), "error", "groups[1].name: missing (required field)")
mutate("group_name_number.json", setv(["groups", 0, "name"], 5), "error", "groups[0].name: expected a string, got the integer 5")
mutate("group_missing_role.json", delete(["groups", 0, "role"]), "error", "groups[0].role: missing (required field)")
mutate("group_role_unknown.json", setv(["groups", 0, "role"], "fixed"), "error", "groups[0].role: unknown handle role 'fixed'")
mutate("group_missing_translation.json", delete(["groups", 1, "translation"]), "error", "groups[1].translation: missing (required field)")
mutate("group_translation_short.json", setv(["groups", 1, "translation"], [0, 0]), "error", "groups[1].translation: expected an array of 3 numbers, got an array of 2")
mutate("group_translation_string.json", setv(["groups", 1, "translation"], "0 0 1"), "error", "groups[1].translation: expected an array of 3 numbers, got a string")
mutate("group_translation_null.json", setv(["groups", 1, "translation"], [0, None, 0.5]), "error", "groups[1].translation[1]: expected a number, got null")
mutate("group_translation_bool.json", setv(["groups", 1, "translation"], [0, 0, False]), "error", "groups[1].translation[2]: expected a number, got false")
mutate("group_missing_rotation.json", delete(["groups", 1, "rotation"]), "error", "groups[1].rotation: missing (required field)")
mutate("group_rotation_array.json", setv(["groups", 1, "rotation"], [1, 0, 0, 0]), "error", "groups[1].rotation: expected an object, got an array")
mutate("group_rotation_missing_w.json", delete(["groups", 1, "rotation", "w"]), "error", "groups[1].rotation.w: missing (required field)")
mutate("group_rotation_string.json", setv(["groups", 1, "rotation", "x"], "0"), "error", "groups[1].rotation.x: expected a number, got a string")
mutate("group_rotation_zero.json", setv(["groups", 1, "rotation"], {"w": 0, "x": 0, "y": 0, "z": 0}), "error", "groups[1].rotation: quaternion has zero length")
mutate("group_rotation_huge.json", setv(["groups", 1, "rotation"], {"w": 1e200, "x": 0, "y": 0, "z": 0}), "ok", "groups[1].rotation: quaternion has length 1e+200; normalised")
mutate("group_missing_pivot.json", delete(["groups", 1, "pivot"]), "error", "groups[1].pivot: missing (required field)")
mutate("group_color_out_of_range.json", setv(["groups", 0, "color"], [0.2, 1.5, 0.9]), "error", "groups[0].color[1]: must be in [0, 1]")
mutate("group_color_string.json", setv(["groups", 0, "color"], "#ff8800"), "error", "groups[0].color: expected an array of 3 numbers, got a string")
mutate("group_visible_string.json", setv(["groups", 0, "visible"], "yes"), "error", "groups[0].visible: expected true or false, got a string")
mutate("group_missing_vertices.json", delete(["groups", 0, "vertices"]), "error", "groups[0].vertices: missing (required field)")
mutate("group_vertices_string.json", setv(["groups", 0, "vertices"], "0 1"), "error", "groups[0].vertices: expected an array, got a string")
mutate("group_vertex_string.json", setv(["groups", 0, "vertices"], [0, "1"]), "error", "groups[0].vertices[1]: expected an integer, got a string")
mutate("group_vertex_float.json", setv(["groups", 0, "vertices"], [0, 1.5]), "error", "groups[0].vertices[1]: expected an integer, got the number 1.5")
mutate("group_vertex_negative.json", setv(["groups", 0, "vertices"], [0, -1]), "error", "groups[0].vertices[1]: vertex index -1 is negative")
mutate("group_vertex_2_63.json", setv(["groups", 0, "vertices"], [0, 2**63]), "error", "groups[0].vertices[1]: must be in [0, 2147483647], got 9223372036854775808")
mutate("group_vertex_out_of_range.json", setv(["groups", 1, "vertices"], [4]), "error", "groups[1].vertices[0]: vertex index 4 is outside [0, 4) (the mesh has 4 vertices)")
mutate("group_vertex_huge.json", setv(["groups", 1, "vertices"], [10**12]), "error", "groups[1].vertices[0]: must be in [0, 2147483647], got 1000000000000")
mutate("group_vertex_twice.json", setv(["groups", 0, "vertices"], [0, 1, 0]), "error", "groups[0].vertices[2]: vertex 0 is listed twice in this group (also at vertices[0])")
mutate("group_vertex_in_two_groups.json", setv(["groups", 1, "vertices"], [3, 1]), "error", "groups[1].vertices[1]: vertex 1 is already in groups[0] ('base')")

# camera.
mutate("camera_array.json", setv(["camera"], [0, 0, 0]), "error", "camera: expected an object, got an array")
mutate("camera_missing_target.json", delete(["camera", "target"]), "error", "camera.target: missing (required field)")
mutate("camera_distance_negative.json", setv(["camera", "distance"], -3), "error", "camera.distance: must be a finite number > 0")
mutate("camera_pitch_1000.json", setv(["camera", "pitch_degrees"], 1000), "ok", "camera.pitch_degrees: 1000 is outside [-89, 89]; read as 89")
mutate("camera_fov_180.json", setv(["camera", "fov_degrees"], 180), "error", "camera.fov_degrees: must be in (0, 180)")
mutate("camera_fov_175.json", setv(["camera", "fov_degrees"], 175), "ok", "camera.fov_degrees: 175 is outside [1, 170]; read as 170")

# pose.converged (format 1.2): the claim that the saved pose was the solve's answer.
def posed(converged):
    def fn(s):
        s["version"] = "1.2"
        s["pose"] = {"path": "tetra.pose", "hash": "0123456789abcdef", "converged": converged}
    return fn
# A damaged claim is dropped with a warning; the session loads (the pose is only a start).
mutate("ok_pose_converged_string.json", posed("yes"), "ok", "pose.converged: expected an object, got a string; the claim is ignored")
mutate("ok_pose_converged_no_hash.json", posed({"energy": 0.5}), "ok", "pose.converged.session_hash: missing (required field); the claim is ignored")
mutate("ok_pose_converged_energy_negative.json", posed({"session_hash": "0123456789abcdef", "energy": -1}), "ok",
       "pose.converged.energy: must be >= 0, got -1; the claim is ignored")
mutate("ok_pose_converged_energy_string.json", posed({"session_hash": "0123456789abcdef", "energy": "low"}), "ok",
       "pose.converged.energy: expected a number, got a string; the claim is ignored")
# Another session's claim (the file was edited since): loads, said, the pose only a start.
mutate("ok_pose_converged_other_session.json", posed({"session_hash": "0123456789abcdef", "energy": 0.5}), "ok",
       "pose.converged: the session was edited since its pose was saved converged")

# Loads, with the expected warning.
def newer_minor(s):
    s["version"] = "1.7"
    s["thumbnail"] = "data:image/png;base64,AAAA"
    s["groups"][1]["falloff"] = {"kind": "smooth", "radius": 0.3}
text_newer = None
mutate("ok_newer_minor_unknown_fields.json", newer_minor, "ok", "ignored unknown field 'groups[1].falloff' (the file is format 1.7, this build reads 1.3)")
mutate("ok_unknown_field_same_version.json", setv(["groups", 0, "colour"], [1, 0, 0]), "ok", "ignored unknown field 'groups[0].colour' (misspelt?)")
mutate("ok_unnormalised_quaternion.json", setv(["groups", 1, "rotation"], {"w": 2, "x": 0, "y": 0, "z": 0}), "ok", "groups[1].rotation: quaternion has length 2.0; normalised")
def minimal(s):
    del s["solver"]
    del s["camera"]
    for g in s["groups"]:
        del g["color"]
        del g["visible"]
mutate("ok_duplicate_group_name.json", setv(["groups", 1, "name"], "base"), "ok", "groups[1].name: 'base' is also groups[0]'s name")
mutate("ok_blank_group_name.json", setv(["groups", 1, "name"], "   "), "ok", "groups[1].name: blank")
mutate("ok_minimal.json", minimal, "ok", "-")
mutate("ok_no_groups.json", setv(["groups"], []), "ok", "-")
mutate("ok_empty_group.json", setv(["groups", 1, "vertices"], []), "ok", "-")
text("ok_utf8_bom.json", "\ufeff" + valid, "ok", "-")

with open(os.path.join(HERE, "MANIFEST.txt"), "w") as f:
    f.write("# FILE<TAB>error|ok<TAB>expected message (error) or warning (ok) substring; '-' = none.\n")
    f.write("# Generated by make_corpus.py.\n")
    for name, kind, expect in entries:
        f.write("%s\t%s\t%s\n" % (name, kind, expect))
print("%d files" % len(entries))
