// validate_session, session_constraints and the load-time checks, each by its message.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "geometry/errors.h"
#include "session/session.h"
#include "session_test_helpers.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

Session small_session() {
  Session s;
  s.mesh_path = "mesh.obj";
  s.fingerprint = {10, 16, 0x1234};
  HandleGroup a;
  a.name = "fixed";
  a.role = HandleRole::anchor;
  a.vertices = {0, 1, 2};
  HandleGroup b;
  b.name = "handle";
  b.vertices = {7, 8};
  s.groups = {a, b};
  return s;
}

void check_refused(const Session& s, const std::string& message) {
  CHECK_THROWS_WITH_AS(validate_session(s), message.c_str(), InvalidInputError);
}

}  // namespace

TEST_CASE("validate_session: names the field and the problem") {
  CHECK_NOTHROW(validate_session(small_session()));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  Session s = small_session();
  s.groups[1].vertices.push_back(10);
  check_refused(s, "groups[1].vertices[2]: vertex index 10 is outside [0, 10) (the mesh has 10 vertices)");

  s = small_session();
  s.groups[0].vertices.push_back(-1);
  check_refused(s, "groups[0].vertices[3]: vertex index -1 is outside [0, 10) (the mesh has 10 vertices)");

  s = small_session();
  s.groups[1].vertices = {7, 8, 7};
  check_refused(s, "groups[1].vertices[2]: vertex 7 is listed twice in this group (also at vertices[0])");

  s = small_session();
  s.groups[1].vertices = {7, 2};
  check_refused(s, "groups[1].vertices[1]: vertex 2 is already in groups[0] ('fixed'); a vertex can be in one group only");

  s = small_session();
  s.groups[1].rotation = Eigen::Quaterniond(0, 0, 0, 0);
  check_refused(s, "groups[1].rotation: quaternion has zero length");

  s = small_session();
  s.groups[1].rotation = Eigen::Quaterniond(nan, 0, 0, 0);
  check_refused(s, "groups[1].rotation: is not finite (NaN or Inf)");

  s = small_session();
  s.groups[0].pivot.z() = inf;
  check_refused(s, "groups[0].pivot[2]: is not finite (NaN or Inf)");

  s = small_session();
  s.groups[0].color.x() = -0.5;
  check_refused(s, "groups[0].color[0]: must be in [0, 1], got -0.5");

  s = small_session();
  s.mesh_path.clear();
  check_refused(s, "mesh.path: is empty");

  s = small_session();
  s.max_iterations = 0;
  check_refused(s, "solver.max_iterations: must be >= 1, got 0");

  s = small_session();
  s.tolerance = nan;
  check_refused(s, "solver.tolerance: must be a finite number >= 0");

  s = small_session();
  s.solver.vertex_stiffness.assign(9, 1.0);
  check_refused(s, "solver.vertex_stiffness: has 9 entries but the mesh has 10 vertices");

  s = small_session();
  s.solver.vertex_stiffness.assign(10, 1.0);
  s.solver.vertex_stiffness[4] = nan;
  check_refused(s, "solver.vertex_stiffness[4]: must be in [1e-06, 1e+06], got nan");
  s.solver.vertex_stiffness[4] = 1.5e6;
  check_refused(s, "solver.vertex_stiffness[4]: must be in [1e-06, 1e+06], got 1500000");
  s.solver.vertex_stiffness[4] = 1e6;
  s.solver.vertex_stiffness[5] = 1e-6;
  CHECK_NOTHROW(validate_session(s));

  s = small_session();
  s.solver.vertex_ring_radius.assign(10, 0);
  check_refused(s, "solver.vertex_ring_radius[0]: must be in [1, 32], got 0");
  s.solver.vertex_ring_radius.assign(10, 2);
  s.solver.vertex_ring_radius[3] = 33;  // a cell would be most of a mesh: refused by name
  check_refused(s, "solver.vertex_ring_radius[3]: must be in [1, 32], got 33");

  s = small_session();
  s.camera = SessionCamera{};
  CHECK_NOTHROW(validate_session(s));
  s.camera->distance = 0.0;
  check_refused(s, "camera.distance: must be a finite number > 0");
  s.camera->distance = 1.0;
  s.camera->target.y() = nan;
  check_refused(s, "camera.target[1]: is not finite (NaN or Inf)");
}

TEST_CASE("validate_session: a hostile vertex count costs nothing (no per-vertex allocation)") {
  Session s = small_session();
  s.fingerprint.vertex_count = std::numeric_limits<int>::max();
  CHECK_NOTHROW(validate_session(s));  // would need 8 GiB if it allocated per vertex
}

TEST_CASE("session_constraints: anchors at rest, movable groups by their transform") {
  Eigen::MatrixX3d rest(10, 3);
  for (int v = 0; v < 10; ++v) rest.row(v) << v, 2.0 * v, -1.0;
  Session s = small_session();
  HandleGroup& h = s.groups[1];
  h.pivot = Eigen::Vector3d(7.5, 15.0, -1.0);
  h.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()));
  h.translation = Eigen::Vector3d(0.0, 0.0, 3.0);
  s.groups[0].translation = Eigen::Vector3d(100, 100, 100);  // ignored: anchors stay at rest

  const Constraints c = session_constraints(s, rest);
  REQUIRE(c.indices == std::vector<int>{0, 1, 2, 7, 8});
  for (int k = 0; k < 3; ++k) CHECK(c.targets.row(k) == rest.row(k));
  // Vertex 7 = pivot + (−0.5, −1, 0); rotated 90° about z: (1, −0.5, 0); then +3 in z.
  CHECK((c.targets.row(3) - Eigen::RowVector3d(8.5, 14.5, 2.0)).norm() < 1e-12);
  CHECK((c.targets.row(4) - Eigen::RowVector3d(6.5, 15.5, 2.0)).norm() < 1e-12);

  // A drifted (non-unit) quaternion rotates, it never scales.
  h.rotation.coeffs() *= 1.5;
  const Constraints drifted = session_constraints(s, rest);
  CHECK((drifted.targets - c.targets).norm() < 1e-12);

  CHECK_THROWS_WITH_AS(session_constraints(s, rest.topRows(9)),
                       doctest::Contains("the rest pose has 9 vertices but the session's mesh has 10"), InvalidInputError);
  // A transform that puts a target over a million mesh sizes away is a mistake, named by group
  // (and by the file, given one), not a solve that overflows.
  h.translation = Eigen::Vector3d(1e9, 0.0, 0.0);
  const std::string expected = "arm.session.json: groups[1] ('" + h.name + "'): its transform puts vertex 7";
  CHECK_THROWS_WITH_AS(session_constraints(s, rest, "arm.session.json"), doctest::Contains(expected.c_str()),
                       InvalidInputError);
  // The same rule for one group, as the editor asks before it takes a typed value.
  CHECK(far_target_of_group(h, rest, bounding_box(rest)).starts_with("vertex 7 1e+09 from the mesh's centre"));
  CHECK(far_target_of_group(s.groups[0], rest, bounding_box(rest)).empty());  // an anchor stays at rest
  h.translation = Eigen::Vector3d(1e6, 0.0, 0.0);  // about 5e4 mesh sizes: a pose
  CHECK_NOTHROW(session_constraints(s, rest));
  CHECK(far_target_of_group(h, rest, bounding_box(rest)).empty());
  h.translation = Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0);
  CHECK(far_target_of_group(h, rest, bounding_box(rest)) == "vertex 7 at a target that is not finite");
  h.translation = Eigen::Vector3d(1e6, 0.0, 0.0);
  h.translation = Eigen::Vector3d(0.0, 0.0, 3.0);
  s.groups[1].vertices.push_back(1);
  CHECK_THROWS_WITH_AS(session_constraints(s, rest), doctest::Contains("groups[1].vertices[2]: vertex 1 is in two groups"),
                       InvalidInputError);
}

TEST_CASE("session: solve options come from the session") {
  Session s = small_session();
  s.max_iterations = 12;
  s.tolerance = 1e-9;
  s.anderson_history = 4;
  const SolveOptions o = session_solve_options(s);
  CHECK(o.max_iterations == 12);
  CHECK(o.relative_tolerance == 1e-9);
  CHECK(o.anderson_history == 4);
}

TEST_CASE("handle roles spell as in the file") {
  CHECK(std::string(to_string(HandleRole::anchor)) == "anchor");
  CHECK(handle_role_from_string("movable") == HandleRole::movable);
  CHECK_THROWS_WITH_AS(handle_role_from_string("pinned"), "unknown handle role 'pinned' (expected 'anchor' or 'movable')",
                       InvalidInputError);
}

TEST_CASE("session: a non-unit quaternion in a file is normalised with a warning, exactly-unit ones are kept") {
  SessionFixture f = make_session_fixture("session_quaternion");
  std::string text = session_to_json(f.session, f.dir);
  std::vector<std::string> warnings;
  const Session same = parse_session(text, "s.json", f.dir, &warnings);
  CHECK(warnings.empty());
  CHECK(same.groups[1].rotation.coeffs() == f.session.groups[1].rotation.normalized().coeffs());

  const std::string unit = "\"rotation\": {\"w\": 1.0";
  const auto pos = text.find(unit);
  REQUIRE(pos != std::string::npos);  // the anchor's identity rotation
  text.replace(pos, unit.size(), "\"rotation\": {\"w\": 0.5");
  warnings.clear();
  const Session s = parse_session(text, "s.json", f.dir, &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == "s.json: groups[0].rotation: quaternion has length 0.5; normalised");
  CHECK(s.groups[0].rotation.norm() == doctest::Approx(1.0).epsilon(1e-15));
}
