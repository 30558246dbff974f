// The pose saved beside a session: the file round trip (bit-exact), every way a pose file can be
// wrong (each refused by message, none crashes), the session's reference to it (format 1.1,
// byte-identical round trip), and open_session_with_mesh, which takes a good pose and warns
// about a bad one instead of failing the open.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "session/fnv1a_hash.h"
#include "session/session_pose.h"
#include "session_test_helpers.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

Eigen::MatrixX3d bent(const Eigen::MatrixX3d& rest) {
  Eigen::MatrixX3d X = rest;
  for (Eigen::Index v = 0; v < X.rows(); ++v) X(v, 1) += 0.1 * X(v, 0) * X(v, 0) + 1.0 / 3.0;
  X(0, 2) = -0.0;
  X(1, 2) = 4.9e-324;
  return X;
}

}  // namespace

TEST_CASE("pose file: written and read back bit for bit; the name follows the session's") {
  SessionFixture f = make_session_fixture("pose_round_trip");
  const Eigen::MatrixX3d X = bent(f.mesh.V);
  const auto path = f.dir / "bar.pose";
  write_pose_file(path, X);
  const std::string bytes = read_bytes(path);
  CHECK(bytes.starts_with("arapedit-pose 1 " + std::to_string(X.rows()) + "\n"));
  const Eigen::MatrixX3d back = read_pose_file(path, f.mesh.num_vertices(), pose_hash(X));
  REQUIRE(back.rows() == X.rows());
  for (Eigen::Index v = 0; v < X.rows(); ++v)
    for (int c = 0; c < 3; ++c) CHECK(std::signbit(back(v, c)) == std::signbit(X(v, c)));
  CHECK(back == X);
  CHECK(pose_path_for("/a/arm.session.json") == std::filesystem::path("/a/arm.pose"));
  CHECK(pose_path_for("/a/arm.SESSION.JSON") == std::filesystem::path("/a/arm.pose"));
  CHECK(pose_path_for("pose.json") == std::filesystem::path("pose.pose"));
  // The editor names the mesh copy beside a session after the same stem.
  CHECK(session_stem("/a/arm.session.json") == "arm");
  CHECK(session_stem("arm.Json") == "arm");
  CHECK(session_stem("/a/.json") == ".json");  // nothing would be left: the whole name
  CHECK(session_stem("notes.txt") == "notes.txt");
  CHECK(pose_hash(X) != pose_hash(f.mesh.V));
}

TEST_CASE("is_saved_pose: a finite pose of the mesh's size other than its rest positions") {
  SessionFixture f = make_session_fixture("pose_worth_saving");
  const Eigen::MatrixX3d X = bent(f.mesh.V);
  CHECK(is_saved_pose(X, f.mesh.V));
  CHECK_FALSE(is_saved_pose(f.mesh.V, f.mesh.V));  // at rest: no pose file, reopening starts there
  CHECK_FALSE(is_saved_pose(X.topRows(X.rows() - 1), f.mesh.V));
  Eigen::MatrixX3d broken = X;
  broken(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(is_saved_pose(broken, f.mesh.V));
}

TEST_CASE("pose file: every kind of damage is refused, naming the file") {
  SessionFixture f = make_session_fixture("pose_damage");
  const Eigen::MatrixX3d X = bent(f.mesh.V);
  const int n = f.mesh.num_vertices();
  const std::uint64_t hash = pose_hash(X);
  const auto path = f.dir / "bar.pose";
  write_pose_file(path, X);
  const std::string good = read_bytes(path);
  const auto refused = [&](const std::string& bytes, const std::string& expected) {
    write_bytes(path, bytes);
    CHECK_THROWS_WITH_AS(read_pose_file(path, n, hash), doctest::Contains(expected.c_str()), InvalidInputError);
    CHECK_THROWS_WITH_AS(parse_pose(bytes, "p.pose", n, hash), doctest::Contains("p.pose"), InvalidInputError);
  };
  refused(good.substr(0, good.size() - 1), "bytes, expected");
  refused(good + "x", "bytes, expected");
  refused("OFF\n" + good.substr(4), "not an arapedit pose file");
  std::string other_count = good;
  other_count.replace(16, std::to_string(n).size(), std::string(std::to_string(n).size(), '9'));
  refused(other_count, "the pose is for");
  std::string leading_zero = good;  // the right count, written as the editor never writes it
  leading_zero.insert(16, "0");
  refused(leading_zero, "the vertex count '0" + std::to_string(n) + "' is not a decimal number as the editor writes it");
  std::string nan = good;
  const double q = std::numeric_limits<double>::quiet_NaN();
  const std::size_t first_value = good.find('\n') + 1;
  for (int b = 0; b < 8; ++b) nan[first_value + 8 + b] = reinterpret_cast<const char*>(&q)[b];
  CHECK_THROWS_WITH_AS(parse_pose(nan, "p.pose", n, hash), doctest::Contains("vertex 0 has a non-finite"),
                       InvalidInputError);
  std::string flipped = good;
  flipped[first_value + 5] ^= 0x01;
  CHECK_THROWS_WITH_AS(parse_pose(flipped, "p.pose", n, hash), doctest::Contains("from another save"),
                       InvalidInputError);
  CHECK_THROWS_AS(read_pose_file(f.dir / "missing.pose", n, hash), IOError);
  CHECK_THROWS_AS(parse_pose("", "p.pose", n, hash), InvalidInputError);
  CHECK_THROWS_AS(parse_pose("arapedit-pose 1 ", "p.pose", n, hash), InvalidInputError);
  Eigen::MatrixX3d inf = X;
  inf(3, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(write_pose_file(f.dir / "inf.pose", inf), InvalidInputError);
}

TEST_CASE("pose file: a failed write keeps the previous file") {
  SessionFixture f = make_session_fixture("pose_atomic");
  const auto path = f.dir / "bar.pose";
  write_pose_file(path, f.mesh.V);
  const std::string before = read_bytes(path);
  set_atomic_write_failure_after_bytes_for_testing(100);
  CHECK_THROWS_AS(write_pose_file(path, bent(f.mesh.V)), IOError);
  set_atomic_write_failure_after_bytes_for_testing(0);
  CHECK(read_bytes(path) == before);
}

TEST_CASE("session: a pose reference makes the file format 1.1 and round-trips byte for byte") {
  SessionFixture f = make_session_fixture("pose_reference");
  f.session.pose = SessionPose{f.dir / "bar.pose", 0x0123456789abcdefULL};
  const std::string text = session_to_json(f.session, f.dir);
  CHECK(text.find("\"version\": \"1.1\"") != std::string::npos);
  CHECK(text.find("\"pose\": {\n    \"path\": \"bar.pose\",\n    \"hash\": \"0123456789abcdef\"\n  }") !=
        std::string::npos);
  CHECK(text.find("\"pose\"") < text.find("\"camera\""));
  std::vector<std::string> warnings;
  const Session back = parse_session(text, "s.json", f.dir, &warnings);
  CHECK(warnings.empty());
  REQUIRE(back.pose);
  CHECK(back.pose->path == f.dir / "bar.pose");
  CHECK(back.pose->hash == 0x0123456789abcdefULL);
  CHECK(session_to_json(back, f.dir) == text);

  std::string bad = text;
  bad.replace(bad.find("0123456789abcdef"), 16, "0123456789ABCDEF");
  CHECK_THROWS_WITH_AS(parse_session(bad, "s.json", f.dir), doctest::Contains("pose.hash"), InvalidInputError);
  std::string empty = text;
  empty.replace(empty.find("\"bar.pose\""), 10, "\"\"");
  CHECK_THROWS_WITH_AS(parse_session(empty, "s.json", f.dir), doctest::Contains("pose.path: is empty"),
                       InvalidInputError);
}

TEST_CASE("session: a converged pose is format 1.3 and holds only for the session it answered") {
  SessionFixture f = make_session_fixture("pose_converged");
  f.session.pose = SessionPose{f.dir / "bar.pose", 0x0123456789abcdefULL, true, 0.015625};
  const std::string text = session_to_json(f.session, f.dir);
  CHECK(text.find("\"version\": \"1.3\"") != std::string::npos);
  const std::string claim = "\"converged\": {\"session_hash\": \"" + hex64(answered_session_hash(f.session)) +
                            "\", \"energy\": 0.015625}";
  CHECK(text.find(claim) != std::string::npos);
  std::vector<std::string> warnings;
  const Session back = parse_session(text, "s.json", f.dir, &warnings);
  CHECK(warnings.empty());
  REQUIRE(back.pose);
  CHECK(back.pose->converged);
  CHECK(back.pose->energy == 0.015625);
  CHECK(session_to_json(back, f.dir) == text);  // byte-identical round trip

  SUBCASE("the camera is not part of the question: a moved view keeps the claim") {
    Session moved = f.session;
    moved.camera->yaw_degrees += 10.0;
    const Session again = parse_session(session_to_json(moved, f.dir), "s.json", f.dir);
    CHECK(again.pose->converged);
  }
  SUBCASE("a group's transform, a setting or a group's vertices edited since: the pose is only a start") {
    for (int edit = 0; edit < 3; ++edit) {
      std::string edited = text;
      const std::string from = edit == 0 ? "\"max_iterations\": " : edit == 1 ? "\"translation\": [" : "\"vertices\": [";
      const std::size_t at = edit == 2 ? edited.find(from) : edited.rfind(from);  // the root's vertices, the last translation
      REQUIRE(at != std::string::npos);
      edited.insert(at + from.size(), edit == 0 ? "1" : edit == 1 ? "0.5, 0, 0], \"was\": [" : "");
      if (edit == 2) edited.erase(at + from.size(), edited.find(']', at) - at - from.size());  // no vertices
      std::vector<std::string> edited_warnings;
      const Session read = parse_session(edited, "s.json", f.dir, &edited_warnings);
      REQUIRE(read.pose);
      CAPTURE(edit);
      CHECK_FALSE(read.pose->converged);
      CHECK(std::isnan(read.pose->energy));
      CHECK(session_to_json(read, f.dir).find("\"converged\"") == std::string::npos);
    }
  }
  SUBCASE("the claim is about the mesh, not the path's spelling, and about this pose") {
    // Saved from another folder (a link to the same one, say): another relative path, same claim.
    std::string respelled = text;
    const std::string name = f.mesh_path.filename().string();
    respelled.replace(respelled.find("\"" + name + "\""), name.size() + 2,
                      "\"../" + f.dir.filename().string() + "/" + name + "\"");
    CHECK(parse_session(respelled, "s.json", f.dir).pose->converged);
    std::string repointed = text;
    repointed.replace(repointed.find("0123456789abcdef"), 16, "0123456789abcdee");
    CHECK_FALSE(parse_session(repointed, "s.json", f.dir).pose->converged);
    std::string other_energy = text;
    other_energy.replace(other_energy.find("\"spokes-rims\""), 13, "\"sr-arap\"");
    CHECK_FALSE(parse_session(other_energy, "s.json", f.dir).pose->converged);
  }
  SUBCASE("format 1.2's claims, hashed without their energy, still hold") {
    std::string older = text;
    older.replace(older.find("\"version\": \"1.3\""), 16, "\"version\": \"1.2\"");
    const std::string old_hash = hex64(answered_session_hash(f.session, /*with_energy=*/false));
    older.replace(older.find(hex64(answered_session_hash(f.session))), 16, old_hash);
    std::vector<std::string> older_warnings;
    const Session read = parse_session(older, "s.json", f.dir, &older_warnings);
    CHECK(older_warnings.empty());
    CHECK(read.pose->converged);
    CHECK(read.pose->energy == 0.015625);
    // A 1.3 file with a 1.2 hash is another session's claim.
    std::string mixed = text;
    mixed.replace(mixed.find(hex64(answered_session_hash(f.session))), 16, old_hash);
    CHECK_FALSE(parse_session(mixed, "s.json", f.dir).pose->converged);
  }
  SUBCASE("an energy edited since: the claim does not hold, and the number is not shown") {
    std::string edited = text;
    edited.replace(edited.find("\"energy\": 0.015625"), 18, "\"energy\": 0.015624");
    std::vector<std::string> edited_warnings;
    const Session read = parse_session(edited, "s.json", f.dir, &edited_warnings);
    REQUIRE(edited_warnings.size() == 1);
    CHECK(edited_warnings[0] ==
          "s.json: pose.converged: the session was edited since its pose was saved converged (its settings, groups, "
          "mesh or the energy stated); the claim is ignored (the pose is only where the solve starts)");
    CHECK_FALSE(read.pose->converged);
    CHECK(std::isnan(read.pose->energy));
    std::string dropped = text;  // the energy left out where one was stated
    dropped.replace(dropped.find(", \"energy\": 0.015625"), 20, "");
    CHECK_FALSE(parse_session(dropped, "s.json", f.dir).pose->converged);
  }
  SUBCASE("a damaged claim is dropped with a warning, the session kept") {
    std::string damaged = text;
    damaged.replace(damaged.find("\"energy\": 0.015625"), 18, "\"energy\": -2");
    std::vector<std::string> damaged_warnings;
    const Session read = parse_session(damaged, "s.json", f.dir, &damaged_warnings);
    REQUIRE(read.pose);
    CHECK_FALSE(read.pose->converged);
    REQUIRE(damaged_warnings.size() == 1);
    CHECK(damaged_warnings[0] ==
          "s.json: pose.converged.energy: must be >= 0, got -2; the claim is ignored (the pose is only where the solve starts)");
  }
  SUBCASE("not converged: no claim, format 1.1") {
    Session open = f.session;
    open.pose->converged = false;
    const std::string plain = session_to_json(open, f.dir);
    CHECK(plain.find("\"converged\"") == std::string::npos);
    CHECK(plain.find("\"version\": \"1.1\"") != std::string::npos);
  }
  SUBCASE("an unknown energy is left out") {
    Session unknown = f.session;
    unknown.pose->energy = std::numeric_limits<double>::quiet_NaN();
    const Session read = parse_session(session_to_json(unknown, f.dir), "s.json", f.dir);
    CHECK(read.pose->converged);
    CHECK(std::isnan(read.pose->energy));
  }
}

TEST_CASE("open_session_with_mesh: takes this save's pose, warns about another and solves from rest") {
  SessionFixture f = make_session_fixture("pose_open");
  const Eigen::MatrixX3d X = bent(f.mesh.V);
  const auto pose = f.dir / "bar.pose";
  write_pose_file(pose, X);
  f.session.pose = SessionPose{pose, pose_hash(X)};
  const auto session_path = f.dir / "bar.session.json";
  save_session(session_path, f.session);
  LoadedSession loaded = open_session_with_mesh(session_path);
  REQUIRE(loaded.pose);
  CHECK(*loaded.pose == X);

  write_pose_file(pose, f.mesh.V);  // another save's pose under the same name
  loaded = open_session_with_mesh(session_path);
  CHECK_FALSE(loaded.pose);
  REQUIRE_FALSE(loaded.warnings.empty());
  CHECK(loaded.warnings.back().find("from another save") != std::string::npos);
  CHECK(loaded.warnings.back().ends_with("; the pose is solved from rest"));

  std::filesystem::remove(pose);
  loaded = open_session_with_mesh(session_path);
  CHECK_FALSE(loaded.pose);
  CHECK(loaded.warnings.back().find("bar.pose") != std::string::npos);
}
