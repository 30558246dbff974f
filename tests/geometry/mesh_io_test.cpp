// Mesh IO: format features (OBJ/OFF/PLY variants), exact round trips, warnings, and the
// error paths that do not need a corpus file (missing file, unknown extension, bad writes).
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "test_support.h"

using arapedit::InvalidInputError;
using arapedit::IOError;
using arapedit::Mesh;
using arapedit::MeshReadReport;
using arapedit::read_mesh;
using arapedit::write_mesh;

namespace {

std::filesystem::path write_text(const std::filesystem::path& dir, const std::string& name,
                                 const std::string& content) {
  std::filesystem::path p = dir / name;
  std::ofstream out(p, std::ios::binary);
  out << content;
  return p;
}

/// The message of the exception `f` throws as type E ("" when it throws nothing or another type).
template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (...) {
    return "<other exception>";
  }
  return "<no exception>";
}

/// "e<i><ext>", built by append (GCC 12 warns falsely, -Wrestrict, on "e" + std::string).
std::string numbered(int i, const char* ext) {
  std::string s = "e";
  s.append(std::to_string(i)).append(ext);
  return s;
}

bool has_warning(const MeshReadReport& r, const std::string& part) {
  for (const auto& w : r.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

/// A random mesh with awkward doubles (tiny, huge, negative, many digits) and all attributes.
Mesh random_mesh(int nv, int nf, bool attributes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-30, 30);
  Mesh m;
  m.V.resize(nv, 3);
  for (int i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) m.V(i, k) = u(rng) * std::pow(10.0, e(rng));
  m.V(0, 0) = 0.1;
  m.V(0, 1) = 1.0 / 3.0;
  m.V(0, 2) = 5e-324;  // smallest subnormal
  m.F.resize(nf, 3);
  for (int t = 0; t < nf; ++t) m.F.row(t) << t % nv, (t + 1) % nv, (t + 2) % nv;
  if (attributes) {
    m.UV.resize(nv + 1, 2);
    for (int i = 0; i <= nv; ++i) m.UV.row(i) << u(rng), u(rng);
    m.F_uv = m.F;
    m.F_uv(0, 0) = nv;  // a seam: UV indexing differs from vertex indexing
    m.N.resize(nv, 3);
    for (int i = 0; i < nv; ++i) m.N.row(i) << u(rng), u(rng), u(rng);
    m.F_normal = m.F;
  }
  return m;
}

Mesh with_byte_colors(Mesh m, unsigned seed) {
  std::mt19937 rng(seed);
  m.vertex_colors.resize(m.V.rows(), 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int k = 0; k < 3; ++k) m.vertex_colors(i, k) = static_cast<double>(rng() % 256) / 255.0;
  return m;
}

}  // namespace

TEST_CASE("OBJ round trip is bit-exact, with UVs and normals") {
  auto dir = arapedit::test::scratch_dir("obj_round_trip");
  Mesh m = random_mesh(50, 60, true, 1);
  write_mesh(dir / "m.obj", m);
  Mesh back = read_mesh(dir / "m.obj");
  CHECK(back.V == m.V);
  CHECK(back.F == m.F);
  CHECK(back.UV == m.UV);
  CHECK(back.F_uv == m.F_uv);
  CHECK(back.N == m.N);
  CHECK(back.F_normal == m.F_normal);
  CHECK(back.vertex_colors.rows() == 0);
}

TEST_CASE("OBJ round trip keeps vertex colours (v x y z r g b)") {
  auto dir = arapedit::test::scratch_dir("obj_colors");
  Mesh m = with_byte_colors(random_mesh(10, 8, false, 2), 3);
  write_mesh(dir / "m.obj", m);
  Mesh back = read_mesh(dir / "m.obj");
  CHECK(back.V == m.V);
  CHECK(back.vertex_colors == m.vertex_colors);
}

TEST_CASE("OBJ vertex colours outside 0..1 are clamped with a warning, as OFF's and PLY's are") {
  MeshReadReport report;
  const Mesh m = read_mesh_from_buffer("v 0 0 0 1.5 0.5 -0.25\nv 1 0 0 0 0 0\nv 0 1 0 1 1 1\nf 1 2 3\n", "c.obj", &report);
  CHECK(m.vertex_colors.row(0) == Eigen::RowVector3d(1.0, 0.5, 0.0));
  bool warned = false;
  for (const auto& w : report.warnings) warned = warned || w.find("clamped 2 vertex colour components") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("OFF: what follows a face's indices (a per-face colour, or junk) is dropped with a warning") {
  MeshReadReport report;
  const Mesh m = read_mesh_from_buffer("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 255 0 0\n3 1 3 2 junk\n",
                                       "f.off", &report);
  CHECK(m.num_faces() == 2);
  REQUIRE(report.warnings.size() == 1);
  CHECK(report.warnings[0] ==
        "ignored what follows the vertex indices (a per-face colour is not kept) on 2 face line(s), from line 7");
  MeshReadReport clean;
  (void)read_mesh_from_buffer("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "c.off", &clean);
  CHECK(clean.warnings.empty());
}

TEST_CASE("OFF round trip is bit-exact; COFF when colours are present") {
  auto dir = arapedit::test::scratch_dir("off_round_trip");
  Mesh m = random_mesh(40, 70, false, 4);
  write_mesh(dir / "m.off", m);
  Mesh back = read_mesh(dir / "m.off");
  CHECK(back.V == m.V);
  CHECK(back.F == m.F);

  Mesh c = with_byte_colors(m, 5);
  write_mesh(dir / "c.off", c);
  std::ifstream in(dir / "c.off");
  std::string header;
  std::getline(in, header);
  CHECK(header == "COFF");
  Mesh cb = read_mesh(dir / "c.off");
  CHECK(cb.V == c.V);
  CHECK(cb.vertex_colors == c.vertex_colors);
}

TEST_CASE("PLY round trip is bit-exact (binary little-endian), with colours") {
  auto dir = arapedit::test::scratch_dir("ply_round_trip");
  Mesh m = with_byte_colors(random_mesh(30, 45, false, 6), 7);
  write_mesh(dir / "m.ply", m);
  Mesh back = read_mesh(dir / "m.ply");
  CHECK(back.V == m.V);
  CHECK(back.F == m.F);
  CHECK(back.vertex_colors == m.vertex_colors);
}

TEST_CASE("PLY round trip keeps per-vertex normals and UVs; OBJ-style seams are not PLY's") {
  auto dir = arapedit::test::scratch_dir("ply_attributes");
  Mesh m = random_mesh(20, 25, false, 10);
  m.N = Eigen::MatrixX3d::Random(20, 3);
  m.F_normal = m.F;
  m.UV = Eigen::MatrixX2d::Random(20, 2);
  m.F_uv = m.F;
  write_mesh(dir / "m.ply", m);
  Mesh back = read_mesh(dir / "m.ply");
  CHECK(back.V == m.V);
  CHECK(back.N == m.N);
  CHECK(back.F_normal == m.F);
  CHECK(back.UV == m.UV);
  CHECK(back.F_uv == m.F);

  // UVs indexed apart from vertices (a seam) cannot be stored per vertex: PLY drops them.
  Mesh seam = random_mesh(20, 25, true, 11);
  write_mesh(dir / "seam.ply", seam);
  Mesh sb = read_mesh(dir / "seam.ply");
  CHECK(sb.V == seam.V);
  CHECK(sb.UV.rows() == 0);
  // What each format drops is said beforehand (deform and the editor's export warn with it).
  CHECK(what_write_mesh_drops(dir / "m.ply", m).empty());
  CHECK(what_write_mesh_drops(dir / "seam.ply", seam) ==
        std::vector<std::string>{"per-corner texture coordinates (PLY keeps one per vertex)"});
  CHECK(what_write_mesh_drops(dir / "m.off", m) ==
        std::vector<std::string>{"texture coordinates (the OFF writer keeps none)",
                                 "normals (the OFF writer keeps none)"});
  CHECK(what_write_mesh_drops(dir / "seam.obj", seam).empty());
}

TEST_CASE("OBJ: vertex colours on only some vertices are dropped with a warning") {
  auto dir = arapedit::test::scratch_dir("obj_partial_colours");
  MeshReadReport r;
  const Mesh m = read_mesh(write_text(dir, "p.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0\nf 1 2 3\n"), &r);
  CHECK(m.vertex_colors.rows() == 0);
  CHECK(has_warning(r, "vertex colours dropped: only 2 of 3 vertices have them"));
}

TEST_CASE("PLY writer: normals and UVs without corner indices are left out, not compared out of bounds") {
  auto dir = arapedit::test::scratch_dir("ply_unindexed");
  Mesh m = random_mesh(20, 25, false, 12);
  m.N = Eigen::MatrixX3d::Random(20, 3);  // one per vertex, but F_normal empty: validate_mesh takes it
  m.UV = Eigen::MatrixX2d::Random(20, 2);
  m.F_normal.resize(0, 3);
  m.F_uv.resize(0, 3);
  write_mesh(dir / "m.ply", m);
  const Mesh back = read_mesh(dir / "m.ply");
  CHECK(back.V == m.V);
  CHECK(back.N.rows() == 0);
  CHECK(back.UV.rows() == 0);
}

TEST_CASE("the extension is case-insensitive") {
  auto dir = arapedit::test::scratch_dir("ext_case");
  Mesh m = random_mesh(5, 3, false, 8);
  write_mesh(dir / "m.OFF", m);
  CHECK(read_mesh(dir / "m.OFF").V == m.V);
}

TEST_CASE("OBJ: polygons are fan-triangulated from the first corner, in file order") {
  auto dir = arapedit::test::scratch_dir("obj_fan");
  auto p = write_text(dir, "pent.obj",
                      "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\nf 1 2 3\n");
  MeshReadReport r;
  Mesh m = read_mesh(p, &r);
  REQUIRE(m.num_faces() == 4);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F.row(1) == Eigen::RowVector3i(0, 2, 3));
  CHECK(m.F.row(2) == Eigen::RowVector3i(0, 3, 4));
  CHECK(m.F.row(3) == Eigen::RowVector3i(0, 1, 2));
  CHECK(has_warning(r, "triangulated 1 polygon"));
}

TEST_CASE("OBJ: negative (relative) indices, v/vt/vn forms, CRLF, comments, ignored statements") {
  auto dir = arapedit::test::scratch_dir("obj_forms");
  auto p = write_text(dir, "forms.obj",
                      "# header comment\r\n"
                      "mtllib missing.mtl\r\n"
                      "o thing\r\n"
                      "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0 # trailing comment\r\n"
                      "vt 0 0\r\nvt 1 0\r\nvt 0 1\r\n"
                      "vn 0 0 1\r\n"
                      "usemtl red\r\ng group\r\ns 1\r\n"
                      "f -3/-3/-1 -2/-2/-1 -1/-1/-1 # comment after a face\r\n"
                      "l 1 2\r\n"
                      "frobnicate 12\r\n");
  MeshReadReport r;
  Mesh m = read_mesh(p, &r);
  REQUIRE(m.num_vertices() == 3);
  REQUIRE(m.num_faces() == 1);
  CHECK(m.F.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F_uv.row(0) == Eigen::RowVector3i(0, 1, 2));
  CHECK(m.F_normal.row(0) == Eigen::RowVector3i(0, 0, 0));
  CHECK(m.V(2, 1) == 1.0);
  CHECK(has_warning(r, "ignored 1 line/point"));
  CHECK(has_warning(r, "unknown keywords (first: 'frobnicate' at line 16)"));

  auto q = write_text(dir, "vn_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  Mesh n = read_mesh(q);
  CHECK(n.F_normal.rows() == 1);
  CHECK(n.F_uv.rows() == 0);
}

TEST_CASE("OBJ: UVs on only some faces are dropped with a warning") {
  auto dir = arapedit::test::scratch_dir("obj_mixed_uv");
  auto p = write_text(dir, "mixed.obj",
                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                      "f 1/1 2/2 3/3\nf 2 4 3\n");
  MeshReadReport r;
  Mesh m = read_mesh(p, &r);
  CHECK(m.num_faces() == 2);
  CHECK(m.F_uv.rows() == 0);
  CHECK(m.UV.rows() == 0);
  CHECK(has_warning(r, "texture coordinates dropped: only 1 of 2 faces"));
}

TEST_CASE("OBJ error messages name the file and line") {
  auto dir = arapedit::test::scratch_dir("obj_errors");
  struct Case {
    const char* content;
    const char* expected;
  };
  const Case cases[] = {
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", ":4: face index 4 out of range [1, 3]"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", ":4: face index 0 is invalid"},
      {"v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n", ":3: relative face index -3 out of range: only 2"},
      {"v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", ":2: non-numeric token 'x'"},
      {"v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n", ":2: value 'nan' is not finite"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", ":4: face has 2 vertices"},
      {"v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", ":2: vertex has 2 coordinates"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/5 2 3\n", ":4: texture coordinate index 5 out of range [1, 0]"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n", ":4: malformed face vertex '1/1/1/1'"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", ":4: non-integer face index '3.5'"},
      {"v 0 0 0\n", "no faces"},
      {"# nothing\n", "no vertices"},
  };
  int i = 0;
  for (const Case& c : cases) {
    auto p = write_text(dir, numbered(i++, ".obj"), c.content);
    std::string msg = message_of<InvalidInputError>([&] { read_mesh(p); });
    CAPTURE(msg);
    CHECK(msg.find(p.string() + (c.expected[0] == ':' ? "" : ": ") + c.expected) != std::string::npos);
  }
}

TEST_CASE("OFF variants: counts on the header line, comments, edge counts, face colours, NOFF, STOFF") {
  auto dir = arapedit::test::scratch_dir("off_variants");
  auto a = write_text(dir, "a.off",
                      "# leading comment\nOFF 4 1 5 # counts on the header line\n"
                      "0 0 0\n# between vertices\n1 0 0\n\n1 1 0\n0 1 0\n"
                      "4 0 1 2 3 255 0 0\n");
  MeshReadReport ra;
  Mesh ma = read_mesh(a, &ra);
  CHECK(ma.num_vertices() == 4);
  CHECK(ma.num_faces() == 2);  // the quad, fan-triangulated; the face colour is ignored
  CHECK(has_warning(ra, "triangulated 1 polygon"));

  auto b = write_text(dir, "b.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  Mesh mb = read_mesh(b);
  REQUIRE(mb.N.rows() == 3);
  CHECK(mb.N(2, 2) == 1.0);
  CHECK(mb.F_normal == mb.F);

  auto c = write_text(dir, "c.off", "STOFF\n3 1 0\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n");
  Mesh mc = read_mesh(c);
  REQUIRE(mc.UV.rows() == 3);
  CHECK(mc.UV(1, 0) == 1.0);

  // COFF with 0..1 floats and RGB without alpha.
  auto d = write_text(dir, "d.off", "COFF\n3 1 0\n0 0 0 0.5 0.25 1\n1 0 0 0 0 0\n0 1 0 1 1 1\n3 0 1 2\n");
  Mesh md = read_mesh(d);
  REQUIRE(md.vertex_colors.rows() == 3);
  CHECK(md.vertex_colors(0, 0) == 0.5);
  CHECK(md.vertex_colors(0, 1) == 0.25);
  CHECK(md.vertex_colors(2, 2) == 1.0);
  // Integers are 0..255 (Geomview's rule), even where none is above 1 but the alpha: this is
  // near black, not white.
  auto dark = write_text(dir, "dark.off", "COFF\n3 1 0\n0 0 0 1 1 1 255\n1 0 0 0 0 1 255\n0 1 0 1 0 0 255\n3 0 1 2\n");
  Mesh mdark = read_mesh(dark);
  REQUIRE(mdark.vertex_colors.rows() == 3);
  CHECK(mdark.vertex_colors(0, 0) == 1.0 / 255.0);
  CHECK(mdark.vertex_colors(1, 2) == 1.0 / 255.0);
  CHECK(mdark.vertex_colors(1, 0) == 0.0);
  // Without alpha, nothing above 1: the integer form alone says 0..255.
  auto ints = write_text(dir, "ints.off", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0 1 0\n0 1 0 0 0 1\n3 0 1 2\n");
  const Mesh mints = read_mesh(ints);
  REQUIRE(mints.vertex_colors.rows() == 3);
  CHECK(mints.vertex_colors(0, 0) == 1.0 / 255.0);
  CHECK(mints.vertex_colors(2, 2) == 1.0 / 255.0);

  // Headerless OFF (counts first) and trailing content.
  MeshReadReport re;
  auto e = write_text(dir, "e.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n");
  Mesh me = read_mesh(e, &re);
  CHECK(me.num_faces() == 1);
  CHECK(has_warning(re, "ignored 1 line(s) after the last declared face (from line 6)"));
}

TEST_CASE("OFF error messages name the file and line") {
  auto dir = arapedit::test::scratch_dir("off_errors");
  struct Case {
    const char* content;
    const char* expected;
  };
  const Case cases[] = {
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ":6: face index 3 out of range [0, 3)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", ":6: face index -1 out of range [0, 3)"},
      {"OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", ":4: vertex 1: coordinate 'inf' is not finite"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ":6: face 0 has 2 vertices"},
      {"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", ":6: face 0 declares 4 vertex indices but the line has only 3"},
      {"OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ":6: truncated: expected 2 faces, found 1"},
      {"OFF\n1000000000 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ":2: truncated: the header declares 1000000000 vertices"},
      {"OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", ""},  // valid: no edge count
      {"PLY\n3 1 0\n", ":1: not an OFF file"},
      {"4OFF\n3 1 0\n", ":1: '4OFF' (4D or n-dimensional vertices) is not supported"},
      {"OFF\nthree 1 0\n", ":2: expected integer vertex/face/edge counts, found 'three'"},
      {"OFF\n0 0 0\n", ":2: no vertices"},
      {"", "empty file"},
  };
  int i = 0;
  for (const Case& c : cases) {
    auto p = write_text(dir, numbered(i++, ".off"), c.content);
    std::string msg = message_of<InvalidInputError>([&] { read_mesh(p); });
    CAPTURE(c.content);
    CAPTURE(msg);
    if (std::string(c.expected).empty()) {
      CHECK(msg == "<no exception>");
    } else {
      CHECK(msg.find(p.string() + (c.expected[0] == ':' ? "" : ": ") + c.expected) != std::string::npos);
    }
  }
}

namespace {
template <typename T>
void put_be(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}
template <typename T>
void put_le(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native != std::endian::little) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}
}  // namespace

TEST_CASE("PLY ASCII with extra properties and elements skipped, colours, quads") {
  auto dir = arapedit::test::scratch_dir("ply_ascii");
  auto p = write_text(dir, "a.ply",
                      "ply\nformat ascii 1.0\ncomment hello\nobj_info x\n"
                      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                      "property float confidence\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                      "property list uchar int extra_list\n"
                      "element face 1\nproperty list uchar int vertex_indices\nproperty int flags\n"
                      "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                      "end_header\n"
                      "0 0 0 nan 255 0 0 2 7 8\n1 0 0 0.5 0 255 0 0\n1 1 0 1 0 0 255 1 9\n0 1 0 1 10 20 30 0\n"
                      "4 0 1 2 3 77\n"
                      "0 1\n");
  MeshReadReport r;
  Mesh m = read_mesh(p, &r);
  CHECK(m.num_vertices() == 4);
  CHECK(m.num_faces() == 2);
  CHECK(m.V(2, 1) == 1.0);
  REQUIRE(m.vertex_colors.rows() == 4);
  CHECK(m.vertex_colors(0, 0) == 1.0);
  CHECK(m.vertex_colors(3, 2) == doctest::Approx(30.0 / 255.0));
  CHECK(has_warning(r, "triangulated 1 polygon"));
}

TEST_CASE("PLY binary big-endian and little-endian with uint indices and int counts") {
  auto dir = arapedit::test::scratch_dir("ply_binary");
  for (bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                    "property short junk\n"
                    "element face 1\nproperty list int uint vertex_indices\nend_header\n";
    const double coords[9] = {0.1, 0.2, 0.3, 1.0 / 3.0, 0, 0, 0, 1, -7e-300};
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) big ? put_be(s, coords[3 * i + k]) : put_le(s, coords[3 * i + k]);
      big ? put_be(s, std::int16_t{-5}) : put_le(s, std::int16_t{-5});
    }
    big ? put_be(s, std::int32_t{3}) : put_le(s, std::int32_t{3});
    for (std::uint32_t idx : {2u, 1u, 0u}) big ? put_be(s, idx) : put_le(s, idx);
    auto p = write_text(dir, big ? "be.ply" : "le.ply", s);
    Mesh m = read_mesh(p);
    CAPTURE(big);
    REQUIRE(m.num_vertices() == 3);
    CHECK(m.V(0, 0) == 0.1);
    CHECK(m.V(1, 0) == 1.0 / 3.0);
    CHECK(m.V(2, 2) == -7e-300);
    CHECK(m.F.row(0) == Eigen::RowVector3i(2, 1, 0));
  }
}

TEST_CASE("PLY error messages") {
  auto dir = arapedit::test::scratch_dir("ply_errors");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string float_head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar double vertex_indices\nend_header\n";
  struct Case {
    std::string content;
    const char* expected;
  };
  const Case cases[] = {
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ":13: face 0: face index 3 out of range [0, 3)"},
      // Float indices are checked as doubles: casting 1e30 to an integer is undefined.
      {float_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1e30\n", ":13: face 0: face index 1e+30 out of range [0, 3)"},
      {float_head + "0 0 0\n1 0 0\n0 1 0\n3 0 -2 1\n", ":13: face 0: face index -2 out of range [0, 3)"},
      {float_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", ":13: face 0: vertex index 1.500000 is not an integer"},
      {head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ":13: face 0: face has 2 vertices"},
      // One element a line: a short line is its own error, not the next line's (which it had
      // been: "13: face 0: face has 0 vertices" for a vertex line of two values).
      {head + "0 0 0\n1 0 0\n0 1\n3 0 1 2\n",
       ":12: vertex 2: the line ends after 2 value(s): the header's vertex properties need more"},
      {head + "0 0 0 7\n1 0 0\n0 1 0\n3 0 1 2\n",
       ":10: vertex 0: more values on the line than the header's vertex properties take (3 read)"},
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n2\n", ":13: face 0: the line ends after 3 value(s)"},
      // ASCII integers within their declared type, as binary holds them: a uchar count of 300
      // had been read as 300 ("truncated"), and a uchar coordinate of -1 taken as -1.
      {head + "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n", ":13: face 0: value 300 does not fit the header's uchar [0, 255]"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty uchar x\nproperty short y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 -32769 0\n0 1 0\n3 0 1 2\n",
       ":11: vertex 1: value -32769 does not fit the header's short [-32768, 32767]"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty uchar x\nproperty short y\nproperty float z\n"
       "element face 1\nproperty list uchar uint vertex_indices\nend_header\n255 -32768 0\n1 32767 0\n0 1 0\n3 0 1 2\n",
       nullptr},  // the ends of the ranges
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "property char flag\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0 200\n1 0 0 1\n0 1 0 1\n3 0 1 2\n",
       nullptr},  // a property not read is skipped whatever it holds, as in binary
      {head + "0 0 0  \r\n1 0 0\t\r\n\n0 1 0\r\n3 0 1 2 \r\n", nullptr},  // spaces, CRLF, a blank line
      {head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", ":11: vertex 1: non-numeric token 'zero'"},
      {head + "0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2\n", ":12: vertex 2: value '-inf' is not finite"},
      {head + "0 0 0\n1 0 0\n", ":3: truncated: the header declares 3 'vertex' elements"},
      {"ply\nformat ascii 1.0\nelement vertex 3\n", ":3: truncated: the PLY header has no 'end_header'"},
      {"ply\nformat ascii 2.0\nend_header\n", ":2: unsupported PLY version"},
      {"plx\n", ":1: not a PLY file"},
      {"ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n",
       ":3: truncated: the header declares 1000000000 'vertex' elements"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float x\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       ":6: element 'vertex' declares property 'x' beside 'x' (line 4): which one to read is ambiguous"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar diffuse_red\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 1 2 3 4\n1 0 0 1 2 3 4\n"
       "0 1 0 1 2 3 4\n3 0 1 2\n",
       ":10: element 'vertex' declares property 'diffuse_red' beside 'red' (line 7): which one to read is ambiguous"},
      // A property this reader does not read may repeat (and another element's are skipped).
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "property float quality\nproperty float quality\nelement face 1\nproperty list uchar int vertex_indices\n"
       "end_header\n0 0 0 1 1\n1 0 0 1 1\n0 1 0 1 1\n3 0 1 2\n", nullptr},
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", nullptr},  // the control: the same header, once each
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nelement vertex 3\nproperty float x\nend_header\n",
       ":9: a second 'vertex' element (the first is on line 3): which one holds the mesh is ambiguous"},
  };
  int i = 0;
  for (const Case& c : cases) {
    auto p = write_text(dir, numbered(i++, ".ply"), c.content);
    if (!c.expected) {
      CHECK(read_mesh(p).num_faces() == 1);
      continue;
    }
    std::string msg = message_of<InvalidInputError>([&] { read_mesh(p); });
    CAPTURE(msg);
    CHECK(msg.find(p.string() + (c.expected[0] == ':' ? "" : ": ") + c.expected) != std::string::npos);
  }

  // Binary: the location is a byte offset.
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                  "property float y\nproperty float z\nelement face 1\n"
                  "property list uchar int vertex_indices\nend_header\n";
  for (int k = 0; k < 9; ++k) put_le(s, 0.5f);
  put_le(s, std::uint8_t{3});
  for (std::int32_t idx : {0, 1, 99}) put_le(s, idx);
  auto p = write_text(dir, "bin.ply", s);
  std::string msg = message_of<InvalidInputError>([&] { read_mesh(p); });
  CAPTURE(msg);
  CHECK(msg.find("face 0 (byte offset 36): face index 99 out of range [0, 3)") != std::string::npos);
}

TEST_CASE("degenerate triangles are dropped with a warning; unreferenced vertices are reported") {
  auto dir = arapedit::test::scratch_dir("degenerate");
  auto p = write_text(dir, "d.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n9 9 9\n3 0 1 2\n3 1 1 3\n3 1 3 2\n");
  MeshReadReport r;
  Mesh m = read_mesh(p, &r);
  CHECK(m.num_vertices() == 5);  // unreferenced vertices stay, in place
  CHECK(m.num_faces() == 2);
  CHECK(m.F.row(1) == Eigen::RowVector3i(1, 3, 2));
  CHECK(has_warning(r, "dropped 1 degenerate triangle with a repeated vertex index"));
  CHECK(has_warning(r, "1 unreferenced vertex"));

  auto all = write_text(dir, "all.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n");
  CHECK(message_of<InvalidInputError>([&] { read_mesh(all); }).find("no faces: all 1 triangle has a repeated") !=
        std::string::npos);
}

TEST_CASE("missing files, folders and unknown extensions") {
  auto dir = arapedit::test::scratch_dir("io_errors");
  CHECK(message_of<IOError>([&] { read_mesh(dir / "nope.obj"); }) == (dir / "nope.obj").string() + ": no such file");
  std::filesystem::create_directories(dir / "folder.off");
  CHECK(message_of<IOError>([&] { read_mesh(dir / "folder.off"); }) == (dir / "folder.off").string() + ": is a directory");
  std::string msg = message_of<InvalidInputError>([&] { read_mesh(dir / "mesh.stl"); });
  CHECK(msg == (dir / "mesh.stl").string() + ": unknown mesh format '.stl' (supported: .obj, .off, .ply)");
  CHECK(message_of<InvalidInputError>([&] { read_mesh(dir / "mesh"); }).find("(no extension)") != std::string::npos);
  CHECK(arapedit::supported_mesh_extensions() == std::vector<std::string>{".obj", ".off", ".ply"});
}

TEST_CASE("a FIFO or a device named as a mesh is refused at once, not waited on or read for ever") {
  auto dir = arapedit::test::scratch_dir("io_fifo");
  const auto fifo = dir / "fifo.obj";
  std::filesystem::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(message_of<IOError>([&] { read_mesh(fifo); }) ==
        fifo.string() + ": a FIFO, not a file: only regular files are read");
  const auto zero = dir / "zero.obj";
  std::filesystem::remove(zero);
  std::filesystem::create_symlink("/dev/zero", zero);
  CHECK(message_of<IOError>([&] { read_mesh(zero); }) ==
        zero.string() + ": a device, not a file: only regular files are read");
}

TEST_CASE("write_mesh errors: unknown extension, empty mesh, missing folder") {
  auto dir = arapedit::test::scratch_dir("write_errors");
  Mesh m = random_mesh(4, 2, false, 9);
  CHECK(message_of<InvalidInputError>([&] { write_mesh(dir / "m.stl", m); }).find("unknown mesh format") != std::string::npos);
  CHECK(message_of<InvalidInputError>([&] { write_mesh(dir / "e.obj", Mesh{}); }).find("refusing to write an empty mesh") !=
        std::string::npos);
  Mesh nan = m;
  nan.V(1, 2) = std::nan("");
  CHECK(message_of<InvalidInputError>([&] { write_mesh(dir / "nan.off", nan); }) ==
        (dir / "nan.off").string() + ": refusing to write an invalid mesh: mesh.V(1, 2) = nan is not finite");
  Mesh bad_index = m;
  bad_index.F(0, 0) = 4;
  CHECK(message_of<InvalidInputError>([&] { write_mesh(dir / "idx.obj", bad_index); }).find("mesh.F(0, 0) = 4 out of range [0, 4)") !=
        std::string::npos);
  CHECK(!std::filesystem::exists(dir / "nan.off"));
  std::string msg = message_of<IOError>([&] { write_mesh(dir / "no" / "such" / "m.obj", m); });
  CAPTURE(msg);
  CHECK(msg == (dir / "no" / "such" / "m.obj").string() + ": the folder " + (dir / "no" / "such").string() +
                   " does not exist");
}
