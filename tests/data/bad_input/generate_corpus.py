#!/usr/bin/env python3
"""Writes the bad-input mesh corpus and its manifest expected.txt (run from anywhere).

Every case is a small file written here by hand (as a Python literal) so the corpus can be
regenerated and reviewed. expected.txt lines: name<TAB>kind<TAB>detail, where kind is OK
(detail "V=<vertices> F=<triangles>"), InvalidInputError or IOError (detail: a substring of
the message; when it starts with ':' the test requires "<path><detail>", i.e. the file and
line; otherwise the message must start with the path and contain the detail).
"""
import os
import random
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
cases = []  # (name, bytes, kind, detail)


def case(name, data, kind, detail):
    if isinstance(data, str):
        data = data.encode("utf-8")
    cases.append((name, data, kind, detail))


TRI_V = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
OFF_TRI = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n"
rng = random.Random(20240611)
garbage = bytes(rng.randrange(256) for _ in range(2048))

# ---------------------------------------------------------------- OBJ
case("obj_empty.obj", "", "InvalidInputError", "empty file")
case("obj_whitespace_only.obj", "  \n\t\n\r\n", "InvalidInputError", "empty file")
case("obj_only_comments.obj", "# exported by nothing\n# still nothing\n", "InvalidInputError", "no vertices")
case("obj_no_faces.obj", TRI_V, "InvalidInputError", "no faces: the file has 3 vertices but no 'f' lines")
case("obj_faces_no_vertices.obj", "f 1 2 3\n", "InvalidInputError", "no vertices")
case("obj_truncated_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1", "InvalidInputError", ":3: vertex has 2 coordinates (3 needed)")
case("obj_truncated_face.obj", TRI_V + "f 1 2", "InvalidInputError", ":4: face has 2 vertices (a face needs at least 3)")
case("obj_truncated_mid_number.obj", TRI_V + "f 1 2 3\nv 0.5 0.5 1e", "InvalidInputError", ":5: non-numeric token '1e'")
case("obj_non_numeric.obj", "v 0 0 0\nv 1 0 abc\nv 0 1 0\nf 1 2 3\n", "InvalidInputError", ":2: non-numeric token 'abc' in 'v' line")
case("obj_nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "InvalidInputError", ":2: value 'nan' is not finite (NaN or Inf)")
case("obj_inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n", "InvalidInputError", ":3: value '-inf' is not finite")
case("obj_overflow.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "InvalidInputError", ":2: value '1e999' is not finite")
case("obj_nan_uv.obj", TRI_V + "vt 0 NaN\nf 1/1 2/1 3/1\n", "InvalidInputError", ":4: value 'NaN' is not finite (NaN or Inf) in 'vt' line")
case("obj_index_zero.obj", TRI_V + "f 0 1 2\n", "InvalidInputError", ":4: face index 0 is invalid (OBJ indices start at 1)")
case("obj_index_out_of_range.obj", TRI_V + "f 1 2 4\n", "InvalidInputError", ":4: face index 4 out of range [1, 3]")
case("obj_index_huge.obj", TRI_V + "f 1 2 99999999999\n", "InvalidInputError", ":4: face index 99999999999 out of range [1, 3]")
case("obj_negative_out_of_range.obj", TRI_V + "f -1 -2 -4\n", "InvalidInputError", ":4: relative face index -4 out of range: only 3 defined before this line")
# The most negative int64: its negation overflows (found by fuzz_obj_reader under UBSan).
case("obj_negative_int64_min.obj", TRI_V + "f -1 -2 -9223372036854775808\n", "InvalidInputError",
     ":4: relative face index -9223372036854775808 out of range: only 3 defined before this line")
case("obj_negative_forward.obj", "v 0 0 0\nf -1 -2 -3\nv 1 0 0\nv 0 1 0\n", "InvalidInputError", ":2: relative face index -2 out of range: only 1 defined")
case("obj_negative_ok.obj", TRI_V + "f -3 -2 -1\n", "OK", "V=3 F=1")
case("obj_vt_out_of_range.obj", TRI_V + "vt 0 0\nf 1/1 2/2 3/1\n", "InvalidInputError", ":5: texture coordinate index 2 out of range [1, 1]")
case("obj_vn_out_of_range.obj", TRI_V + "vn 0 0 1\nf 1//1 2//1 3//-2\n", "InvalidInputError", ":5: relative normal index -2 out of range: only 1 defined")
case("obj_malformed_slash.obj", TRI_V + "f 1/ 2/ 3/\n", "InvalidInputError", ":4: malformed face vertex '1/'")
case("obj_too_many_slashes.obj", TRI_V + "f 1/1/1/1 2 3\n", "InvalidInputError", ":4: malformed face vertex '1/1/1/1'")
case("obj_float_index.obj", TRI_V + "f 1.0 2 3\n", "InvalidInputError", ":4: non-integer face index '1.0'")
case("obj_too_many_values.obj", "v 1 2 3 4 5 6 7 8\n" + TRI_V + "f 1 2 3\n", "InvalidInputError", ":1: too many values on a 'v' line")
case("obj_binary_garbage.obj", garbage, "InvalidInputError", "NUL byte: this is binary data, not an OBJ text file")
case("obj_broken_utf8_token.obj", b"v 0 0 0\nv 1 \xff\xfe 0\nv 0 1 0\nf 1 2 3\n", "InvalidInputError", ":2: non-numeric token '\\xff\\xfe'")
case("obj_broken_utf8_names.obj", b"# caf\xe9 \xc3\x28 \xf0\x28\x8c\xbc\no \xed\xa0\x80name\xff\ng \xc0\xaf\nusemtl \xfe\n" + TRI_V.encode() + b"f 1 2 3\n", "OK", "V=3 F=1")
case("obj_repeated_indices.obj", TRI_V + "v 1 1 0\nf 1 2 3\nf 2 2 4\nf 4 4 4\n", "OK", "V=4 F=1")
case("obj_all_degenerate.obj", TRI_V + "f 1 1 2\nf 3 3 3\n", "InvalidInputError", "no faces: all 2 triangles have a repeated vertex index")
case("obj_one_triangle.obj", TRI_V + "f 1 2 3\n", "OK", "V=3 F=1")
case("obj_utf8_bom.obj", b"\xef\xbb\xbf" + TRI_V.encode() + b"f 1 2 3\n", "OK", "V=3 F=1")
case("off_utf8_bom.off", b"\xef\xbb\xbf" + (OFF_TRI + "3 0 1 2\n").encode(), "OK", "V=3 F=1")
case("obj_vtab_formfeed_separators.obj", "v 0\v0 0\nv 1\f0 0\nv 0 1 0\nf 1\f2\v3\n", "OK", "V=3 F=1")
case("obj_crlf_no_final_newline.obj", TRI_V.replace("\n", "\r\n") + "f 1 2 3", "OK", "V=3 F=1")
soup = "".join("v %d 0 0\nv %d 1 0\nv %d 0 1\n" % (3 * i, 3 * i, 3 * i) for i in range(10))
soup += "".join("f %d %d %d\n" % (3 * i + 1, 3 * i + 2, 3 * i + 3) for i in range(10))
case("obj_triangle_soup.obj", soup, "OK", "V=30 F=10")
big_poly = "".join("v %r %r 0\n" % (i * 0.01, (i % 2) * 0.01) for i in range(300))
case("obj_polygon_300_corners.obj", big_poly + "f " + " ".join(str(i + 1) for i in range(300)) + "\n", "OK", "V=300 F=298")
case("obj_huge_token.obj", "v 0 0 " + "9" * 4000 + "\n" + TRI_V + "f 1 2 3\n", "InvalidInputError", ":1: value '9999999999999999999999999999999999999999...' is not finite")
case("obj_unreferenced_vertices.obj", TRI_V + "v 5 5 5\nv 6 6 6\nf 1 2 3\n", "OK", "V=5 F=1")
case("obj_quads_and_ngon.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf 1 2 3 4\nf 4 3 5\nf 1 2 3 5 4\n", "OK", "V=5 F=6")

# ---------------------------------------------------------------- OFF
case("off_empty.off", "", "InvalidInputError", "empty file")
case("off_header_only.off", "OFF\n", "InvalidInputError", ":1: truncated: the header has no vertex and face counts")
case("off_only_comments.off", "# OFF\n# 3 1 0\n", "InvalidInputError", "no OFF header")
case("off_bad_header.off", "OOF\n3 1 0\n", "InvalidInputError", ":1: not an OFF file: expected a header like OFF, COFF, NOFF or STOFF, found 'OOF'")
case("off_4off.off", "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n", "InvalidInputError", ":1: '4OFF' (4D or n-dimensional vertices) is not supported")
case("off_binary_keyword.off", "OFF BINARY\n", "InvalidInputError", ":1: binary OFF is not supported")
case("off_binary_garbage.off", garbage, "InvalidInputError", "NUL byte: this is binary data, not an OFF text file")
case("off_declared_1e9_vertices.off", OFF_TRI.replace("3 1 0", "1000000000 1 0") + "3 0 1 2\n", "InvalidInputError", ":2: truncated: the header declares 1000000000 vertices and 1 faces, but only 26 bytes follow")
case("off_declared_1e9_faces.off", OFF_TRI.replace("3 1 0", "3 1000000000 0") + "3 0 1 2\n", "InvalidInputError", ":2: truncated: the header declares 3 vertices and 1000000000 faces")
case("off_declared_int_max_plus.off", "OFF\n2147483648 1 0\n", "InvalidInputError", ":2: header declares more than 2^31-1 vertices or faces")
case("off_count_overflow.off", "OFF\n99999999999999999999999 1 0\n", "InvalidInputError", ":2: expected integer vertex/face/edge counts, found '99999999999999999999999'")
case("off_negative_count.off", "OFF\n-3 1 0\n0 0 0\n", "InvalidInputError", ":2: negative count in the header")
case("off_missing_face_count.off", "OFF\n3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":2: expected 'vertices faces edges' counts after the header")
case("off_zero_vertices.off", "OFF\n0 0 0\n", "InvalidInputError", ":2: no vertices: the header declares 0 vertices")
case("off_zero_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "InvalidInputError", ":2: no faces: the header declares 0 faces")
case("off_too_few_vertices.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":6: vertex 3: this line reads as a face of 3 vertices: is the header's vertex count (5) too large?")
case("off_vertex_extra_value.off", "OFF\n3 1 0\n0 0 0 7\n1 0 0 7\n0 1 0 7\n3 0 1 2\n", "OK", "V=3 F=1")
case("off_pentagon_as_vertex.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n5 0 1 2 3 4\n", "InvalidInputError", ":7: vertex 4: this line reads as a face of 5 vertices: is the header's vertex count (5) too large?")
case("off_too_few_faces.off", OFF_TRI.replace("3 1 0", "3 3 0") + "3 0 1 2\n", "InvalidInputError", ":6: truncated: expected 3 faces, found 1")
case("off_truncated_mid_vertex.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1", "InvalidInputError", ":5: vertex 2: expected x y z, found 2 values")
case("off_index_out_of_range.off", OFF_TRI + "3 0 1 3\n", "InvalidInputError", ":6: face index 3 out of range [0, 3)")
case("off_negative_index.off", OFF_TRI + "3 0 -1 2\n", "InvalidInputError", ":6: face index -1 out of range [0, 3)")
case("off_huge_index.off", OFF_TRI + "3 0 1 4294967296\n", "InvalidInputError", ":6: face index 4294967296 out of range [0, 3)")
case("off_nan.off", "OFF\n3 1 0\n0 0 0\n1 NaN 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":4: vertex 1: coordinate 'NaN' is not finite (NaN or Inf)")
case("off_inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 infinity\n3 0 1 2\n", "InvalidInputError", ":5: vertex 2: coordinate 'infinity' is not finite")
case("off_non_numeric.off", "OFF\n3 1 0\n0 0 0\n1 0 0,5\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":4: vertex 1: non-numeric token '0,5'")
case("off_face_two_vertices.off", OFF_TRI + "2 0 1\n", "InvalidInputError", ":6: face 0 has 2 vertices (a face needs at least 3)")
case("off_face_zero_vertices.off", OFF_TRI + "0\n", "InvalidInputError", ":6: face 0 has 0 vertices")
case("off_face_short_line.off", OFF_TRI + "4 0 1 2\n", "InvalidInputError", ":6: face 0 declares 4 vertex indices but the line has only 3")
case("off_face_count_1e9.off", OFF_TRI + "1000000000 0 1 2\n", "InvalidInputError", ":6: face 0 declares 1000000000 vertex indices but the line has only 3")
case("off_face_float_index.off", OFF_TRI + "3 0 1 2.0\n", "InvalidInputError", ":6: face 0: non-integer vertex index '2.0'")
case("off_coff_two_colour_values.off", "COFF\n3 1 0\n0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n", "InvalidInputError", ":3: vertex 0: expected x y z r g b [a], found 5 values")
case("off_broken_utf8.off", b"OFF\n3 1 0\n0 0 0\n1 \xc3\x28 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":4: vertex 1: non-numeric token '\\xc3('")
case("off_repeated_indices.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 1 3\n3 3 3 3\n", "OK", "V=4 F=1")
case("off_one_triangle.off", OFF_TRI + "3 0 1 2\n", "OK", "V=3 F=1")
case("off_comments_everywhere.off", "# a\nOFF # b\n# c\n3 1 0 # d\n\n0 0 0 # e\n# f\n1 0 0\n0 1 0\n# g\n3 0 1 2 # h\n# i\n", "OK", "V=3 F=1")
case("off_counts_on_header_line.off", "OFF 3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "OK", "V=3 F=1")
case("off_face_colours.off", OFF_TRI + "3 0 1 2 0.1 0.2 0.3 1.0\n", "OK", "V=3 F=1")
case("off_coff_rgba.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n", "OK", "V=3 F=1")
case("off_triangle_soup.off", "OFF\n9 3 0\n" + "".join("%d 0 0\n%d 1 0\n%d 0 1\n" % (i, i, i) for i in range(3)) + "3 0 1 2\n3 3 4 5\n3 6 7 8\n", "OK", "V=9 F=3")

# ---------------------------------------------------------------- PLY
PLY_HEAD = ("ply\nformat %s 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n")
ASCII_HEAD = PLY_HEAD % "ascii"
BIN_HEAD = (PLY_HEAD % "binary_little_endian").encode()
TRI_F32 = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
case("ply_empty.ply", "", "InvalidInputError", "empty file")
case("ply_not_ply.ply", "plyx\nformat ascii 1.0\n", "InvalidInputError", ":1: not a PLY file: the first line must be 'ply'")
case("ply_binary_garbage.ply", b"ply\n" + garbage, "InvalidInputError", "PLY header")
case("ply_no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n", "InvalidInputError", ":4: truncated: the PLY header has no 'end_header'")
case("ply_no_format.ply", "ply\nelement vertex 0\nend_header\n", "InvalidInputError", "the PLY header has no 'format' line")
case("ply_unknown_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "InvalidInputError", ":2: unknown PLY format 'binary_middle_endian'")
case("ply_bad_property_type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n", "InvalidInputError", ":4: expected 'property <type> <name>' with a known type")
case("ply_property_before_element.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n", "InvalidInputError", ":3: 'property' before any 'element'")
case("ply_no_xyz.ply", ASCII_HEAD.replace("property float z\n", "property float w\n") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":3: the vertex element lacks an x, y or z property")
case("ply_no_face_element.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n", "InvalidInputError", "no faces: the PLY has no (or an empty) 'face' element")
case("ply_declared_1e9_vertices.ply", ASCII_HEAD.replace("vertex 3", "vertex 1000000000") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":3: truncated: the header declares 1000000000 'vertex' elements")
case("ply_declared_1e9_binary.ply", BIN_HEAD.replace(b"vertex 3", b"vertex 1000000000") + TRI_F32 + struct.pack("<B3i", 3, 0, 1, 2), "InvalidInputError", ":3: truncated: the header declares 1000000000 'vertex' elements, which need at least 12 bytes each")
case("ply_truncated_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1", "InvalidInputError", ":13: face 0: truncated: a list of 3 items does not fit in the 4 bytes left")
case("ply_truncated_binary_face.ply", BIN_HEAD + TRI_F32 + struct.pack("<B2i", 3, 0, 1), "InvalidInputError", "face 0 (byte offset 36): truncated: a list of 3 items does not fit in the 8 bytes left")
case("ply_truncated_binary_vertex.ply", BIN_HEAD + TRI_F32[:30], "InvalidInputError", ":3: truncated: the header declares 3 'vertex' elements, which need at least 12 bytes each, but only 30 bytes of data follow")
case("ply_huge_list_count.ply", BIN_HEAD.replace(b"list uchar int", b"list uint int") + TRI_F32 + struct.pack("<I3i", 4000000000, 0, 1, 2), "InvalidInputError", "face 0 (byte offset 36): truncated: a list of 4000000000 items does not fit")
case("ply_negative_list_count.ply", BIN_HEAD.replace(b"list uchar int", b"list char int") + TRI_F32 + struct.pack("<b3i", -1, 0, 1, 2), "InvalidInputError", "face 0 (byte offset 36): negative list length -1")
case("ply_index_out_of_range_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "InvalidInputError", ":13: face 0: face index 3 out of range [0, 3)")
case("ply_negative_index_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "InvalidInputError", ":13: face 0: face index -1 out of range [0, 3)")
case("ply_index_out_of_range_binary.ply", BIN_HEAD + TRI_F32 + struct.pack("<B3i", 3, 0, 1, 7), "InvalidInputError", "face 0 (byte offset 36): face index 7 out of range [0, 3)")
case("ply_huge_uint_index.ply", BIN_HEAD.replace(b"uchar int", b"uchar uint") + TRI_F32 + struct.pack("<B3I", 3, 0, 1, 4294967295), "InvalidInputError", "face index 4294967295 out of range [0, 3)")
case("ply_nan_ascii.ply", ASCII_HEAD + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":11: vertex 1: value 'nan' is not finite")
case("ply_nan_binary.ply", BIN_HEAD + struct.pack("<4f", 0, 0, 0, 1) + struct.pack("<I", 0x7FC00000) + struct.pack("<4f", 0, 0, 1, 0) + struct.pack("<B3i", 3, 0, 1, 2), "InvalidInputError", "vertex 1 (byte offset 12): value is not finite (NaN or Inf)")
case("ply_inf_binary.ply", BIN_HEAD + struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, float("inf"), 0) + struct.pack("<B3i", 3, 0, 1, 2), "InvalidInputError", "vertex 2 (byte offset 24): value is not finite")
case("ply_face_two_vertices.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "InvalidInputError", ":13: face 0: face has 2 vertices (a face needs at least 3)")
case("ply_non_numeric_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n", "InvalidInputError", ":12: vertex 2: non-numeric token 'one'")
case("ply_float_index_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n", "InvalidInputError", ":13: face 0: expected an integer, found '2.5'")
case("ply_one_triangle_ascii.ply", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "OK", "V=3 F=1")
case("ply_one_triangle_binary.ply", BIN_HEAD + TRI_F32 + struct.pack("<B3i", 3, 0, 1, 2), "OK", "V=3 F=1")
case("ply_repeated_indices.ply", ASCII_HEAD.replace("face 1", "face 2") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 2 0\n", "OK", "V=3 F=1")
case("ply_extra_elements_and_properties.ply",
     "ply\nformat ascii 1.0\ncomment skip me\nelement material 2\nproperty list uchar float values\nproperty int id\n"
     "element vertex 4\nproperty double x\nproperty double y\nproperty double z\nproperty float quality\n"
     "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
     "element face 2\nproperty uchar flags\nproperty list uchar uint vertex_indices\nproperty list uchar float texcoord\n"
     "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
     "3 0.1 0.2 0.3 7\n0 8\n"
     "0 0 0 nan 255 0 0 255\n1 0 0 1 0 255 0 255\n1 1 0 1 0 0 255 255\n0 1 0 1 9 9 9 255\n"
     "1 3 0 1 2 6 0 0 1 0 0 1\n0 3 0 2 3 0\n0 2\n",
     "OK", "V=4 F=2")

case("ply_huge_element_without_properties.ply",  # found by fuzzing: looped over 2e11 empty instances
     "ply\nformat ascii 1.0\nelement marker 218701509440\n" + ASCII_HEAD.split("\n", 2)[2] + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
     "OK", "V=3 F=1")

# ---------------------------------------------------------------- any format
case("unknown_extension.stl", "solid x\nendsolid x\n", "InvalidInputError", "unknown mesh format '.stl' (supported: .obj, .off, .ply)")
case("no_extension", OFF_TRI + "3 0 1 2\n", "InvalidInputError", "unknown mesh format '(no extension)'")
case("off_content_in_obj.obj", OFF_TRI + "3 0 1 2\n", "InvalidInputError", "no vertices: the file has no 'v' lines")
case("ply_content_in_off.off", ASCII_HEAD + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "InvalidInputError", ":1: not an OFF file")

names = set()
manifest = ["# name\tkind\tdetail (written by generate_corpus.py; see its docstring)"]
for name, data, kind, detail in cases:
    assert name not in names, name
    assert "\t" not in detail and "\n" not in detail
    names.add(name)
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)
    manifest.append("%s\t%s\t%s" % (name, kind, detail))
with open(os.path.join(HERE, "expected.txt"), "w") as f:
    f.write("\n".join(manifest) + "\n")
print("wrote %d cases" % len(cases))
