// The session file: round trip, atomic save, versions, mesh paths, fingerprints.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "session/session.h"
#include "session/session_pose.h"
#include "session_test_helpers.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

void check_same_session(const Session& a, const Session& b) {
  CHECK(std::filesystem::absolute(a.mesh_path).lexically_normal() ==
        std::filesystem::absolute(b.mesh_path).lexically_normal());
  CHECK(a.fingerprint == b.fingerprint);
  REQUIRE(a.groups.size() == b.groups.size());
  for (std::size_t i = 0; i < a.groups.size(); ++i) {
    const HandleGroup& x = a.groups[i];
    const HandleGroup& y = b.groups[i];
    CHECK(x.name == y.name);
    CHECK(x.vertices == y.vertices);
    CHECK(x.role == y.role);
    // Exact equality, bit for bit: doubles must round-trip through the text.
    CHECK(x.translation == y.translation);
    CHECK(std::signbit(x.translation.y()) == std::signbit(y.translation.y()));
    CHECK(x.rotation.coeffs() == y.rotation.coeffs());
    CHECK(x.pivot == y.pivot);
    CHECK(x.color == y.color);
    CHECK(x.visible == y.visible);
  }
  CHECK(a.solver.energy == b.solver.energy);
  CHECK(a.solver.weights == b.solver.weights);
  CHECK(a.solver.sr_alpha == b.solver.sr_alpha);
  CHECK(a.solver.vertex_stiffness == b.solver.vertex_stiffness);
  CHECK(a.max_iterations == b.max_iterations);
  CHECK(a.tolerance == b.tolerance);
  CHECK(a.anderson_history == b.anderson_history);
  REQUIRE(a.camera.has_value() == b.camera.has_value());
  if (a.camera) {
    CHECK(a.camera->target == b.camera->target);
    CHECK(a.camera->yaw_degrees == b.camera->yaw_degrees);
    CHECK(a.camera->distance == b.camera->distance);
  }
}

}  // namespace

TEST_CASE("session: save, load, save is byte-identical and loses nothing") {
  SessionFixture f = make_session_fixture("session_round_trip");
  // Saved quaternions are normalised, so compare against the normalised original.
  f.session.groups[1].rotation.normalize();
  const auto first = f.dir / "pose.session.json";
  save_session(first, f.session);
  std::vector<std::string> warnings;
  const Session loaded = load_session(first, &warnings);
  CHECK(warnings.empty());
  check_same_session(f.session, loaded);
  const auto second = f.dir / "pose2.session.json";
  save_session(second, loaded);
  CHECK(read_bytes(first) == read_bytes(second));
  // And once more through a load, for good measure (normalisation must not drift).
  save_session(second, load_session(second));
  CHECK(read_bytes(first) == read_bytes(second));
}

TEST_CASE("session: the file is readable JSON with a stable layout") {
  SessionFixture f = make_session_fixture("session_layout");
  const auto path = f.dir / "s.json";
  save_session(path, f.session);
  const std::string text = read_bytes(path);
  // Fixed key order: format first, then version, mesh, solver, groups, camera.
  const auto at = [&](const char* key) { return text.find(std::string("\"") + key + "\""); };
  CHECK(at("format") < at("version"));
  CHECK(at("version") < at("mesh"));
  CHECK(at("mesh") < at("solver"));
  CHECK(at("solver") < at("groups"));
  CHECK(at("groups") < at("camera"));
  CHECK(text.find("\"version\": \"1.0\"") != std::string::npos);
  CHECK(text.find("\"path\": \"bar.obj\"") != std::string::npos);  // relative to the session file
  CHECK(text.find("\"translation\": [0.3333333333333333, -0.0, 5e-324]") != std::string::npos);
  // Index lists wrap: no line is longer than ~140 characters even for the stiffness array.
  std::size_t longest = 0, start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i)
    if (i == text.size() || text[i] == '\n') {
      longest = std::max(longest, i - start);
      start = i + 1;
    }
  CHECK(longest < 140);
  // threads is a machine property and is not saved.
  CHECK(text.find("threads") == std::string::npos);
}

TEST_CASE("session: saving equal sessions twice gives equal bytes (deterministic)") {
  SessionFixture f = make_session_fixture("session_deterministic");
  save_session(f.dir / "a.json", f.session);
  save_session(f.dir / "b.json", f.session);
  CHECK(read_bytes(f.dir / "a.json") == read_bytes(f.dir / "b.json"));
}

TEST_CASE("session: the mesh path is stored relative to the session file and resolved back") {
  SessionFixture f = make_session_fixture("session_relative_path");
  const auto sub = f.dir / "poses" / "today";
  std::filesystem::create_directories(sub);
  save_session(sub / "s.json", f.session);
  CHECK(read_bytes(sub / "s.json").find("\"path\": \"../../bar.obj\"") != std::string::npos);
  const Session loaded = load_session(sub / "s.json");
  CHECK(std::filesystem::equivalent(loaded.mesh_path, f.mesh_path));
  // Moving the session and its mesh together keeps it working.
  const auto moved = scratch_dir("session_relative_path_moved");
  std::filesystem::copy_file(f.mesh_path, moved / "bar.obj");
  save_session(f.dir / "s.json", f.session);
  std::filesystem::copy_file(f.dir / "s.json", moved / "s.json");
  const LoadedSession opened = open_session_with_mesh(moved / "s.json");
  CHECK(std::filesystem::equivalent(opened.session.mesh_path, moved / "bar.obj"));
  CHECK(opened.mesh.num_vertices() == f.mesh.num_vertices());
}

TEST_CASE("session: a save that fails midway keeps the previous file intact") {
  SessionFixture f = make_session_fixture("session_atomic_save");
  const auto path = f.dir / "work.session.json";
  save_session(path, f.session);
  const std::string before = read_bytes(path);
  REQUIRE(before.size() > 200);

  f.session.groups[1].translation.x() += 1.0;
  set_atomic_write_failure_after_bytes_for_testing(100);  // a full disk 100 bytes in
  CHECK_THROWS_AS(save_session(path, f.session), IOError);
  set_atomic_write_failure_after_bytes_for_testing(0);
  CHECK(read_bytes(path) == before);
  CHECK_NOTHROW(load_session(path));
  // No temporary file is left behind.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(f.dir)) {
    (void)e;
    ++entries;
  }
  CHECK(entries == 2);  // bar.obj and the session

  // With the failure gone the new version is written.
  save_session(path, f.session);
  CHECK(read_bytes(path) != before);
  CHECK(load_session(path).groups[1].translation.x() == f.session.groups[1].translation.x());
}

TEST_CASE("session: an invalid session is refused before anything is written") {
  SessionFixture f = make_session_fixture("session_save_refuses");
  const auto path = f.dir / "s.json";
  save_session(path, f.session);
  const std::string before = read_bytes(path);
  f.session.groups[1].translation.y() = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH_AS(save_session(path, f.session), doctest::Contains("groups[1].translation[1]: is not finite"),
                       InvalidInputError);
  CHECK(read_bytes(path) == before);
}

TEST_CASE("session: open_session_with_mesh refuses an edited or different mesh") {
  SessionFixture f = make_session_fixture("session_fingerprint");
  const auto path = f.dir / "s.json";
  save_session(path, f.session);
  CHECK_NOTHROW(open_session_with_mesh(path));

  SUBCASE("one coordinate nudged") {
    Mesh edited = f.mesh;
    edited.V(5, 1) += 1e-3;
    write_mesh(f.mesh_path, edited);
    const MeshFingerprint now = fingerprint_of(read_mesh(f.mesh_path));
    CHECK(now.vertex_count == f.session.fingerprint.vertex_count);
    CHECK(now.hash != f.session.fingerprint.hash);
    CHECK_THROWS_WITH_AS(open_session_with_mesh(path),
                         doctest::Contains(("was made for a mesh with " + describe(f.session.fingerprint) + ", but " +
                                            f.mesh_path.string() + " has " + describe(now)).c_str()),
                         InvalidInputError);
  }
  SUBCASE("another mesh") {
    write_mesh(f.mesh_path, make_box(4, 2, 2, 4.0, 1.0, 1.0));
    CHECK_THROWS_WITH_AS(open_session_with_mesh(path), doctest::Contains("vertices"), InvalidInputError);
  }
  SUBCASE("faces reordered") {
    Mesh edited = f.mesh;
    edited.F.row(0).swap(edited.F.row(1));
    write_mesh(f.mesh_path, edited);
    CHECK_THROWS_WITH_AS(open_session_with_mesh(path), doctest::Contains("the mesh was edited or replaced"),
                         InvalidInputError);
  }
}

TEST_CASE("session: a changed mesh of the same vertex count is taken as it is only when asked") {
  SessionFixture f = make_session_fixture("session_take_as_is");
  const auto path = f.dir / "s.json";
  save_session(path, f.session);
  Mesh edited = f.mesh;
  edited.V(5, 1) += 1e-3;  // nudged in another tool
  write_mesh(f.mesh_path, edited);
  const MeshFingerprint now = fingerprint_of(read_mesh(f.mesh_path));
  bool refused_as_relinkable = false;
  try {
    (void)open_session_with_mesh(path);
  } catch (const MeshMismatchError& e) {
    refused_as_relinkable = e.relinkable();
  }
  CHECK(refused_as_relinkable);

  const LoadedSession taken = open_session_with_mesh(path, MeshChange::take_as_is);
  CHECK(taken.relinked);
  CHECK(taken.session.fingerprint == now);
  CHECK(taken.session.groups.size() == f.session.groups.size());
  CHECK(taken.mesh.V(5, 1) == edited.V(5, 1));
  REQUIRE_FALSE(taken.relink_notes.empty());
  CHECK(taken.relink_notes.front().find("as it is") != std::string::npos);
  CHECK(taken.warnings.empty());  // nothing else was wrong
  CHECK(load_session(path).fingerprint == f.session.fingerprint);  // the file is unchanged

  // Another vertex count is never taken: the groups would name other vertices.
  write_mesh(f.mesh_path, make_box(4, 2, 2, 4.0, 1.0, 1.0));
  bool refused_other_count = false;
  try {
    (void)open_session_with_mesh(path, MeshChange::take_as_is);
  } catch (const MeshMismatchError& e) {
    refused_other_count = !e.relinkable();
  }
  CHECK(refused_other_count);
}

TEST_CASE("session: a mesh located for a session: the same one moved keeps its pose, an edited one is taken as it is") {
  SessionFixture f = make_session_fixture("session_locate_mesh");
  const auto path = f.dir / "s.json";
  Eigen::MatrixX3d posed = f.mesh.V;
  posed.col(1).array() += 0.25;
  write_pose_file(f.dir / "s.pose", posed);
  f.session.pose = SessionPose{f.dir / "s.pose", pose_hash(posed)};
  save_session(path, f.session);
  // The very file the session names: an ordinary open, nothing relinked.
  const LoadedSession same = open_session_with_mesh_at(path, f.mesh_path);
  CHECK_FALSE(same.relinked);
  CHECK(same.relink_notes.empty());
  CHECK(same.pose);
  const std::filesystem::path moved = f.dir / "elsewhere" / "bar.obj";
  std::filesystem::create_directories(moved.parent_path());
  std::filesystem::rename(f.mesh_path, moved);

  // Gone from where the session says: its own error type, so the editor can offer to locate it.
  CHECK_THROWS_WITH_AS((void)open_session_with_mesh(path), doctest::Contains("does not exist"), MeshMissingError);
  try {
    (void)load_session(path);
  } catch (const MeshMissingError& e) {
    CHECK(e.mesh_path() == f.mesh_path);  // where the session says: the editor's dialog starts there
  }

  const LoadedSession found = open_session_with_mesh_at(path, moved);
  CHECK(found.relinked);
  CHECK(found.session.mesh_path == std::filesystem::absolute(moved));
  CHECK(found.session.fingerprint == f.session.fingerprint);
  REQUIRE(found.pose);
  CHECK(found.pose->isApprox(posed));  // the same mesh: its pose still applies
  REQUIRE(found.relink_notes.size() == 1);
  CHECK(found.relink_notes[0].find("is now " + moved.string()) != std::string::npos);
  CHECK_THROWS_AS((void)load_session(path), MeshMissingError);  // reading wrote nothing: the file names the old place
  // Saved, it opens again on its own.
  std::filesystem::remove(f.dir / "s.pose");  // a relinked save writes its pose anew (the editor does)
  Session relinked = found.session;
  relinked.pose.reset();
  save_session(path, relinked);
  CHECK(open_session_with_mesh(path).session.mesh_path == std::filesystem::absolute(moved));

  SUBCASE("an edited copy: taken as it is, the old pose dropped") {
    save_session(path, f.session);  // names the old place again, with its pose
    write_pose_file(f.dir / "s.pose", posed);
    Mesh edited = read_mesh(moved);
    edited.V(3, 2) += 1e-3;
    write_mesh(moved, edited);
    const LoadedSession taken = open_session_with_mesh_at(path, moved);
    CHECK(taken.relinked);
    CHECK(taken.session.fingerprint == fingerprint_of(read_mesh(moved)));
    CHECK_FALSE(taken.pose);
    CHECK_FALSE(taken.session.pose);
    REQUIRE(taken.relink_notes.size() == 2);
    CHECK(taken.relink_notes[0].find("took " + moved.string() + " as the session's mesh") != std::string::npos);
    CHECK(taken.relink_notes[0].find("made for " + describe(f.session.fingerprint)) != std::string::npos);
    CHECK(taken.relink_notes[1].find("not carried over") != std::string::npos);
  }
  SUBCASE("another vertex count: refused, not relinkable") {
    write_mesh(moved, make_box(4, 2, 2, 4.0, 1.0, 1.0));
    bool refused_other_count = false;
    try {
      (void)open_session_with_mesh_at(path, moved);
    } catch (const MeshMismatchError& e) {
      refused_other_count = !e.relinkable() && std::string(e.what()).find("vertex count must match") != std::string::npos;
    }
    CHECK(refused_other_count);
  }
}

TEST_CASE("session: relink_session takes the new fingerprint, drops the old mesh's pose, refuses another count") {
  SessionFixture f = make_session_fixture("session_relink");
  Session s = f.session;
  s.pose = SessionPose{f.dir / "old.pose", 0x1234, true, 0.5};
  Mesh edited = f.mesh;
  edited.F.row(0).swap(edited.F.row(1));
  const MeshFingerprint now = fingerprint_of(edited);
  std::vector<std::string> warnings;
  relink_session(s, f.dir / "moved.obj", now, warnings);
  CHECK(s.fingerprint == now);
  CHECK(s.mesh_path == std::filesystem::absolute(f.dir / "moved.obj"));
  CHECK_FALSE(s.pose);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("not carried over") != std::string::npos);

  Session other = f.session;
  const MeshFingerprint box = fingerprint_of(make_box(4, 2, 2, 4.0, 1.0, 1.0));
  CHECK_THROWS_WITH_AS(relink_session(other, f.dir / "box.obj", box, warnings),
                       doctest::Contains("the vertex count must match"), InvalidInputError);
  CHECK(other.fingerprint == f.session.fingerprint);
  CHECK(other.mesh_path == f.session.mesh_path);
}

TEST_CASE("session: fingerprints see every bit of the rest pose") {
  Mesh m = make_box(2, 2, 2, 1.0, 1.0, 1.0);
  const MeshFingerprint a = fingerprint_of(m);
  CHECK(a.vertex_count == m.num_vertices());
  CHECK(a.face_count == m.num_faces());
  m.V(0, 0) = std::nextafter(m.V(0, 0), 1.0);
  CHECK(fingerprint_of(m).hash != a.hash);
  m.V(0, 0) = std::nextafter(m.V(0, 0), -1.0);
  CHECK(fingerprint_of(m) == a);
  std::swap(m.F(0, 1), m.F(0, 2));
  CHECK(fingerprint_of(m).hash != a.hash);
  CHECK(describe(a).find(std::to_string(a.vertex_count) + " vertices, ") == 0);
}

TEST_CASE("session: versions") {
  SessionFixture f = make_session_fixture("session_versions");
  const std::string text = session_to_json(f.session, f.dir);
  const auto with_version = [&](const std::string& v) {
    std::string t = text;
    t.replace(t.find("\"1.0\""), 5, "\"" + v + "\"");
    return t;
  };
  SUBCASE("a newer minor version loads, ignoring unknown fields with a warning naming each") {
    std::string t = with_version("1.4");
    t.replace(t.find("\"mesh\""), 0, "\"layers\": [1, 2],\n  ");
    t.replace(t.find("\"visible\""), 0, "\"falloff\": 0.5, ");
    std::vector<std::string> warnings;
    const Session s = parse_session(t, "new.json", f.dir, &warnings);
    CHECK(s.groups.size() == f.session.groups.size());
    REQUIRE(warnings.size() == 2);
    CHECK(warnings[0] == "new.json: ignored unknown field 'layers' (the file is format 1.4, this build reads 1.3)");
    CHECK(warnings[1].find("'groups[0].falloff'") != std::string::npos);
  }
  SUBCASE("another major version is refused") {
    CHECK_THROWS_WITH_AS(parse_session(with_version("2.0"), "future.json", f.dir),
                         "future.json: version: format version 2.0 is not supported: this build reads version 1.x "
                         "(a file from a newer arapedit; update arapedit)",
                         InvalidInputError);
  }
}

TEST_CASE("session: a Z-up camera is format 1.1; every other session stays 1.0") {
  SessionFixture f = make_session_fixture("session_up_axis");
  REQUIRE(f.session.camera);
  CHECK_FALSE(f.session.camera->z_up);
  const std::string y_up = session_to_json(f.session, f.dir);
  CHECK(y_up.find("\"version\": \"1.0\"") != std::string::npos);
  CHECK(y_up.find("\"up\"") == std::string::npos);

  f.session.camera->z_up = true;
  const std::string z_up = session_to_json(f.session, f.dir);
  CHECK(z_up.find("\"version\": \"1.1\"") != std::string::npos);
  CHECK(z_up.find("\"fov_degrees\": 40.0,\n    \"up\": \"z\"\n  }") != std::string::npos);
  std::vector<std::string> warnings;
  const Session loaded = parse_session(z_up, "z.json", f.dir, &warnings);
  CHECK(warnings.empty());
  REQUIRE(loaded.camera);
  CHECK(loaded.camera->z_up);
  CHECK(session_to_json(loaded, f.dir) == z_up);  // byte-identical round trip

  std::string explicit_y = y_up;
  explicit_y.replace(explicit_y.find("\"fov_degrees\""), 0, "\"up\": \"y\", ");
  CHECK_FALSE(parse_session(explicit_y, "y.json", f.dir).camera->z_up);
  std::string bad = y_up;
  bad.replace(bad.find("\"fov_degrees\""), 0, "\"up\": \"x\", ");
  CHECK_THROWS_WITH_AS(parse_session(bad, "bad.json", f.dir), "bad.json: camera.up: expected \"y\" or \"z\", got 'x'",
                       InvalidInputError);
  std::string number = y_up;
  number.replace(number.find("\"fov_degrees\""), 0, "\"up\": 2, ");
  CHECK_THROWS_WITH_AS(parse_session(number, "n.json", f.dir), doctest::Contains("camera.up: expected a string"),
                       InvalidInputError);
}

TEST_CASE("session: load refuses a missing session file and a missing mesh") {
  const auto dir = scratch_dir("session_missing_files");
  CHECK_THROWS_WITH_AS(load_session(dir / "none.json"), doctest::Contains("none.json: no such file"), IOError);
  SessionFixture f = make_session_fixture("session_missing_mesh");
  save_session(f.dir / "s.json", f.session);
  std::filesystem::remove(f.mesh_path);
  CHECK_THROWS_WITH_AS(load_session(f.dir / "s.json"),
                       doctest::Contains(("mesh.path: '" + f.mesh_path.string() + "' does not exist").c_str()), IOError);
  std::filesystem::create_directories(f.mesh_path);  // a folder where the mesh was
  CHECK_THROWS_WITH_AS(load_session(f.dir / "s.json"),
                       doctest::Contains(("mesh.path: '" + f.mesh_path.string() + "' is a directory").c_str()), IOError);
}

TEST_CASE("save -> load -> save is byte-identical for a quaternion a few ulps off unit length") {
  // Found by fuzz_session_reader: the writer renormalised an already-unit quaternion on every
  // save, so its last bits drifted and the second save differed from the first.
  const std::filesystem::path dir = "/nonexistent/arapedit-regression";
  std::ifstream in(test_data("regressions/session_quaternion_near_unit.json"), std::ios::binary);
  REQUIRE(in);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> warnings;
  const Session loaded = parse_session(text, "session_quaternion_near_unit.json", dir, &warnings);
  const std::string first = session_to_json(loaded, dir);
  const std::string second = session_to_json(parse_session(first, "first save", dir), dir);
  CHECK(first == second);
}

TEST_CASE("session: a group with no colour in the file takes its role's default colour") {
  SessionFixture f = make_session_fixture("session_no_colours");
  std::string text = session_to_json(f.session, f.dir);
  // Another tool's file: the same groups without "color".
  std::string stripped;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string line = text.substr(start, end - start);
    if (line.find("\"color\"") == std::string::npos) stripped += line + "\n";
    start = end + 1;
  }
  REQUIRE(stripped.size() < text.size());
  const Session s = parse_session(stripped, "other-tool.json", f.dir);
  int anchors = 0, movables = 0;
  for (const HandleGroup& g : s.groups) {
    int& earlier = g.role == HandleRole::anchor ? anchors : movables;
    CHECK(g.color == group_role_color(g.role, earlier++));
  }
  CHECK(anchors >= 1);
  CHECK(movables >= 1);
}

TEST_CASE("session: a mesh named where a session belongs is said to be one; JSON under a mesh's name still reads") {
  SessionFixture f = make_session_fixture("session_mesh_named");
  std::string message;
  try {
    load_session(f.mesh_path);
  } catch (const InvalidInputError& e) {
    message = e.what();
  }
  CHECK(message.find("a mesh (.obj), not a session") != std::string::npos);
  const auto renamed = f.dir / "from-another-tool.obj";
  {
    std::ofstream out(renamed, std::ios::binary);
    out << session_to_json(f.session, f.dir);
  }
  CHECK(load_session(renamed).groups.size() == f.session.groups.size());
}
