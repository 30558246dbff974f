// The .sel/.def and .dmat importers, on the real shared files and on broken ones.
#include <doctest/doctest.h>

#include <bit>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "session/dmat_import.h"
#include "session/sel_def_import.h"
#include "session/session.h"
#include "session_test_helpers.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

// Independent count of the statuses in a .sel file (comment lines start with '#').
std::vector<int> count_statuses(const std::filesystem::path& sel) {
  std::ifstream in(sel);
  std::vector<int> counts(3, 0);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    counts.at(static_cast<std::size_t>(std::stoi(line)))++;
  }
  return counts;
}

Eigen::Matrix4d cactus_def_by_hand() {
  Eigen::Matrix4d m;
  m << 0.999641, 0.021031, 0.016579, -0.019322,  //
      -0.022776, 0.342021, 0.939416, -0.134331,  //
      0.014087, -0.939457, 0.342378, 0.821073,   //
      0, 0, 0, 1;
  return m;
}

std::string binary_dmat(int cols, int rows, const std::vector<double>& values) {
  std::string out = "0 0\n" + std::to_string(cols) + " " + std::to_string(rows) + "\n";
  for (double v : values) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xff));
  }
  return out;
}

}  // namespace

TEST_CASE("import .sel/.def: the cactus benchmark") {
  auto off = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel"), def = shared_mesh("cactus.def");
  if (!off || !sel || !def) return;
  const Mesh mesh = read_mesh(*off);
  REQUIRE(mesh.num_vertices() == 620);
  const std::vector<int> counts = count_statuses(*sel);
  REQUIRE(counts == std::vector<int>{68, 465, 87});  // fixed, free, handle: counted from the file

  std::vector<std::string> warnings;
  const Session s = import_sel_def(mesh, *off, *sel, *def, &warnings);
  CHECK(warnings.empty());  // the 6-digit matrix is a rotation to 1e-5
  CHECK(s.fingerprint == fingerprint_of(mesh));
  CHECK(s.fingerprint.vertex_count == 620);
  REQUIRE(s.groups.size() == 2);
  CHECK(s.groups[0].name == "fixed");
  CHECK(s.groups[0].role == HandleRole::anchor);
  CHECK(s.groups[0].vertices.size() == 68);
  CHECK(s.groups[1].name == "handle");
  CHECK(s.groups[1].role == HandleRole::movable);
  CHECK(s.groups[1].vertices.size() == 87);
  CHECK(s.groups[1].vertices[0] == 22);  // lines 25 and 26 of the file are the first 2s
  CHECK(s.groups[1].vertices[1] == 23);

  // The pivot is the handle's centroid and the targets are the .def's M·p.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : s.groups[1].vertices) c += mesh.V.row(v).transpose();
  c /= 87.0;
  CHECK((s.groups[1].pivot - c).norm() < 1e-14);
  const Eigen::Matrix4d m = cactus_def_by_hand();
  const Constraints k = session_constraints(s, mesh.V);
  REQUIRE(k.indices.size() == 155);
  double worst = 0.0;
  for (std::size_t i = 0; i < k.indices.size(); ++i) {
    const Eigen::Vector3d p = mesh.V.row(k.indices[i]).transpose();
    const Eigen::Vector3d expected = i < 68 ? p : Eigen::Vector3d((m * p.homogeneous()).head<3>());
    worst = std::max(worst, (k.targets.row(static_cast<Eigen::Index>(i)).transpose() - expected).norm());
  }
  // The matrix has 6 digits, so its nearest rotation differs from it by ~1e-6.
  CHECK(worst < 1e-5);
  CHECK(worst > 0.0);
  MESSAGE("cactus handle targets differ from M p by at most " << worst);

  // It saves and loads like any session.
  const auto dir = scratch_dir("import_cactus");
  save_session(dir / "cactus.session.json", s);
  const Session back = load_session(dir / "cactus.session.json");
  CHECK(back.groups[1].vertices == s.groups[1].vertices);
  CHECK(std::filesystem::equivalent(back.mesh_path, *off));
}

TEST_CASE("import .sel without .def: the handle starts at rest") {
  auto off = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel");
  if (!off || !sel) return;
  const Mesh mesh = read_mesh(*off);
  const Session s = import_sel_def(mesh, *off, *sel, std::nullopt);
  const Constraints k = session_constraints(s, mesh.V);
  for (std::size_t i = 0; i < k.indices.size(); ++i)
    CHECK(k.targets.row(static_cast<Eigen::Index>(i)) == mesh.V.row(k.indices[i]));
}

TEST_CASE("import .sel: broken files are refused by file and line") {
  const auto dir = scratch_dir("import_sel_broken");
  const Mesh mesh = make_box(1, 1, 1, 1, 1, 1);  // 8 vertices
  REQUIRE(mesh.num_vertices() == 8);
  const auto sel = dir / "x.sel";
  write_bytes(sel, "# comment\n0\n0\n1\n1\n1\n1\n2\n2\n");
  CHECK(read_sel_file(sel, 8) == std::vector<int>{0, 0, 1, 1, 1, 1, 2, 2});
  write_bytes(sel, "0 0 1 1 # on one line\n1 1 2 2\n");
  CHECK(read_sel_file(sel, 8).size() == 8);

  write_bytes(sel, "0\n0\n1\n3\n1\n1\n2\n2\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8),
                       (sel.string() + ":4: vertex status '3' is not 0 (fixed), 1 (free) or 2 (handle)").c_str(),
                       InvalidInputError);
  write_bytes(sel, "0\n0\n1\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8), doctest::Contains("truncated: 3 statuses for a mesh of 8 vertices"),
                       InvalidInputError);
  write_bytes(sel, "0\n0\n1\n1\n1\n1\n2\n2\n2\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8), doctest::Contains(":9: more statuses than the mesh's 8 vertices"),
                       InvalidInputError);
  // A count gone wrong names the first line with more than one status, the likely cause.
  write_bytes(sel, "0\n0\n1\n1 2\n1\n1\n2\n2\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8),
                       doctest::Contains("more statuses than the mesh's 8 vertices; line 4 holds more than one"),
                       InvalidInputError);
  write_bytes(sel, "0\n0\n1 1\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8), doctest::Contains("(one per vertex expected); line 3 holds more than one"),
                       InvalidInputError);
  write_bytes(sel, "0\n0.5\n");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8), doctest::Contains(":2: vertex status '0.5'"), InvalidInputError);
  write_bytes(sel, "");
  CHECK_THROWS_WITH_AS(read_sel_file(sel, 8), doctest::Contains("truncated: 0 statuses"), InvalidInputError);
  CHECK_THROWS_AS(read_sel_file(dir / "missing.sel", 8), IOError);
  // Saved by a Windows editor: the byte-order mark is not part of the first status.
  write_bytes(sel, "\xEF\xBB\xBF" "0\n0\n1\n1\n1\n1\n2\n2\n");
  CHECK(read_sel_file(sel, 8) == std::vector<int>{0, 0, 1, 1, 1, 1, 2, 2});
  std::filesystem::create_directories(dir / "folder.sel");
  CHECK_THROWS_WITH_AS(read_sel_file(dir / "folder.sel", 8), doctest::Contains("folder.sel: is a directory"), IOError);
}

TEST_CASE("import .def: only rigid 4x4 transforms") {
  const auto dir = scratch_dir("import_def");
  const auto def = dir / "x.def";
  write_bytes(def, "# 4x4\n0 -1 0 1\n1 0 0 2\n0 0 1 3\n0 0 0 1\n");
  const Eigen::Matrix4d m = read_def_file(def);
  CHECK(m(0, 1) == -1.0);
  CHECK(m(2, 3) == 3.0);
  const RigidMotion r = rigid_motion_from_matrix(m, "x.def");
  CHECK((r.rotation - m.topLeftCorner<3, 3>()).norm() < 1e-15);
  CHECK(r.translation == Eigen::Vector3d(1, 2, 3));

  write_bytes(def, "1 0 0 0\n0 1 0 0\n0 0 1\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains("truncated: 11 numbers, expected 16"), InvalidInputError);
  write_bytes(def, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1 7\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains(":4: more than 16 numbers"), InvalidInputError);
  // The first line that is not a row of four is named when the count is wrong.
  write_bytes(def, "1 0 0 0\n0 1 0 0 0\n0 0 1 0\n0 0 0 1\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains("; line 2 holds more than 4 (the matrix is 4 lines of 4)"),
                       InvalidInputError);
  write_bytes(def, "1 0 0 0\n0 1 0\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains("truncated: 7 numbers, expected 16 (a 4x4 matrix, row by row); line 2 holds 3"),
                       InvalidInputError);
  write_bytes(def, "# nothing\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains("x.def: no numbers: expected a 4x4 matrix"), InvalidInputError);
  write_bytes(def, "1 0 0 0\n0 one 0 0\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains(":2: 'one' is not a number"), InvalidInputError);
  write_bytes(def, "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 nan\n");
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains(":4: 'nan' is not finite"), InvalidInputError);
  write_bytes(def, "1 0 0 0x10\n");  // decimal only, as in every mesh format
  CHECK_THROWS_WITH_AS(read_def_file(def), doctest::Contains(":1: '0x10' is not a number"), InvalidInputError);

  Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
  scaled(1, 1) = 1.5;
  CHECK_THROWS_WITH_AS(rigid_motion_from_matrix(scaled, "s.def"),
                       "s.def: the 3x3 part scales or shears (singular values 1.5, 1, 1); a session stores only "
                       "rotations and translations",
                       InvalidInputError);
  Eigen::Matrix4d sheared = Eigen::Matrix4d::Identity();
  sheared(0, 1) = 0.2;
  CHECK_THROWS_WITH_AS(rigid_motion_from_matrix(sheared, "s.def"), doctest::Contains("scales or shears"),
                       InvalidInputError);
  Eigen::Matrix4d mirrored = Eigen::Matrix4d::Identity();
  mirrored(2, 2) = -1.0;
  CHECK_THROWS_WITH_AS(rigid_motion_from_matrix(mirrored, "s.def"), doctest::Contains("a reflection or a collapse"),
                       InvalidInputError);
  Eigen::Matrix4d projective = Eigen::Matrix4d::Identity();
  projective(3, 0) = 0.1;
  CHECK_THROWS_WITH_AS(rigid_motion_from_matrix(projective, "s.def"), doctest::Contains("not 0 0 0 1"),
                       InvalidInputError);
  Eigen::Matrix4d nearly = Eigen::Matrix4d::Identity();
  nearly(0, 0) = 1.0001;
  std::vector<std::string> warnings;
  const RigidMotion fixed = rigid_motion_from_matrix(nearly, "n.def", &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("using the nearest rotation") != std::string::npos);
  CHECK((fixed.rotation - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("import .dmat: the decimated knight selection (ASCII, then the same as binary)") {
  auto off = shared_mesh("decimated-knight.off"), dmat = shared_mesh("decimated-knight-selection.dmat");
  if (!off || !dmat) return;
  const Mesh mesh = read_mesh(*off);
  REQUIRE(mesh.num_vertices() == 502);
  const DmatMatrix raw = read_dmat_file(*dmat);
  CHECK(raw.cols == 1);
  CHECK(raw.rows == 502);

  const Session s = import_dmat_selection(mesh, *off, *dmat);
  REQUIRE(s.groups.size() == 3);
  CHECK(s.groups[0].name == "group 0");
  CHECK(s.groups[2].name == "group 2");
  // Counted from the file: 429 free (-1), 21 in group 0, 27 in group 1, 25 in group 2.
  CHECK(s.groups[0].vertices.size() == 21);
  CHECK(s.groups[1].vertices.size() == 27);
  CHECK(s.groups[2].vertices.size() == 25);
  for (const auto& g : s.groups) {
    CHECK(g.role == HandleRole::movable);
    for (int v : g.vertices) CHECK(raw.values[static_cast<std::size_t>(v)] == std::stod(g.name.substr(6)));
  }

  const auto dir = scratch_dir("import_dmat_binary");
  write_bytes(dir / "knight.dmat", binary_dmat(1, 502, raw.values));
  const Session b = import_dmat_selection(mesh, *off, dir / "knight.dmat");
  REQUIRE(b.groups.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) CHECK(b.groups[i].vertices == s.groups[i].vertices);
}

TEST_CASE("import .dmat: broken files are refused without allocating what they declare") {
  const auto dir = scratch_dir("import_dmat_broken");
  const auto f = dir / "x.dmat";
  const Mesh mesh = make_box(1, 1, 1, 1, 1, 1);  // 8 vertices

  write_bytes(f, "1 8\n-1 0 0 1 -1 -1 1 -1\n");
  CHECK(import_dmat_selection(mesh, "m.obj", f).groups.size() == 2);
  write_bytes(f, "8 1\n-1 0 0 1 -1 -1 1 -1\n");  // a row vector is accepted too
  CHECK(import_dmat_selection(mesh, "m.obj", f).groups.size() == 2);
  write_bytes(f, "\xEF\xBB\xBF" "1 8\n-1 0 0 1 -1 -1 1 -1\n");  // a UTF-8 byte-order mark, as the other formats
  CHECK(import_dmat_selection(mesh, "m.obj", f).groups.size() == 2);
  write_bytes(f, "99999999999999999999999 8\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("column count '99999999999999999999999' is an integer too large"),
                       InvalidInputError);
  write_bytes(f, "1 8\n-1 0 0 99999999999 -1 -1 1 -1\n");
  CHECK_THROWS_WITH_AS(import_dmat_selection(mesh, "m.obj", f), doctest::Contains("is above 2147483647, the largest group id"),
                       InvalidInputError);

  write_bytes(f, "");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("empty file"), InvalidInputError);
  write_bytes(f, "one 8\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":1: header: column count 'one' is not an integer"),
                       InvalidInputError);
  write_bytes(f, "1 -8\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("header: row count -8 is negative"), InvalidInputError);
  write_bytes(f, "1 8\n10 20 30 40 50\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":3: truncated: 5 values, declared 1x8 = 8"), InvalidInputError);
  write_bytes(f, "1 2\n1 2 3\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":2: more values than the declared 1x2"), InvalidInputError);
  write_bytes(f, "1 2\n1 x\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":2: 'x' is not a number"), InvalidInputError);
  write_bytes(f, "1 2\n1 inf\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":2: 'inf' is not finite"), InvalidInputError);
  write_bytes(f, "1 2\n1 0x1\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains(":2: '0x1' is not a number"), InvalidInputError);
  // 10^9 × 10^9 declared with 3 values present: refused from the size alone.
  write_bytes(f, "1000000000 1000000000\n1 2 3\n");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("declares 1000000000x1000000000 values but the file holds at most"),
                       InvalidInputError);
  write_bytes(f, binary_dmat(1, 1000000000, {1.0, 2.0, 3.0}));
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("doubles in its binary part"), InvalidInputError);
  std::string cut = binary_dmat(1, 8, std::vector<double>(8, 0.0));
  write_bytes(f, cut + "abc");
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("binary part has 67 bytes, expected 64"), InvalidInputError);
  cut.resize(cut.size() - 3);
  write_bytes(f, cut);
  CHECK_THROWS_WITH_AS(read_dmat_file(f), doctest::Contains("declares 1x8 values but the file holds at most 7 doubles"),
                       InvalidInputError);

  write_bytes(f, "1 7\n-1 0 0 1 -1 -1 1\n");
  CHECK_THROWS_WITH_AS(import_dmat_selection(mesh, "m.obj", f),
                       doctest::Contains("selection is 1 column(s) x 7 row(s); expected one value per vertex (8x1)"),
                       InvalidInputError);
  write_bytes(f, "1 8\n-1 0 0.5 1 -1 -1 1 -1\n");
  CHECK_THROWS_WITH_AS(import_dmat_selection(mesh, "m.obj", f), doctest::Contains("vertex 2: group id 0.5"),
                       InvalidInputError);
  write_bytes(f, "1 8\n-1 0 0 1 -2 -1 1 -1\n");
  CHECK_THROWS_WITH_AS(import_dmat_selection(mesh, "m.obj", f), doctest::Contains("vertex 4: group id -2"),
                       InvalidInputError);
  CHECK_THROWS_AS(read_dmat_file(dir / "missing.dmat"), IOError);
}
