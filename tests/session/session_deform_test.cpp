// Deformations driven by sessions equal those driven by the equivalent constraints files.
#include <doctest/doctest.h>

#include <sys/stat.h>

#include <string>
#include <vector>

#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "session/constraints_file.h"
#include "session/sel_def_import.h"
#include "session/session.h"
#include "solver/arap_solver.h"
#include "session_test_helpers.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

TEST_CASE("deform: an imported cactus session equals its exported constraints file, and the .def applied directly") {
  auto off = shared_mesh("cactus.off"), sel = shared_mesh("cactus.sel"), def = shared_mesh("cactus.def");
  if (!off || !sel || !def) return;
  const Mesh mesh = read_mesh(*off);
  const auto dir = scratch_dir("session_deform_cactus");
  save_session(dir / "cactus.session.json", import_sel_def(mesh, *off, *sel, *def));
  const LoadedSession loaded = open_session_with_mesh(dir / "cactus.session.json");
  const Session& s = loaded.session;

  const Constraints from_session = session_constraints(s, loaded.mesh.V);
  write_constraints_file(dir / "cactus.constraints.txt", from_session);
  const Constraints from_file = read_constraints_file(dir / "cactus.constraints.txt", mesh.num_vertices());
  REQUIRE(from_file.indices == from_session.indices);
  CHECK(from_file.targets == from_session.targets);  // 17 digits: exact

  const SolveResult a = deform(loaded.mesh, from_session, s.solver, session_solve_options(s));
  const SolveResult b = deform(mesh, from_file, s.solver, session_solve_options(s));
  REQUIRE(a.positions.allFinite());
  CHECK(a.positions == b.positions);
  CHECK(a.iterations > 1);

  // The constraints a benchmark would build by hand: fixed at rest, handle at M p with the
  // file's 6-digit matrix. They differ from the session's nearest-rotation targets by ~1e-6,
  // and so do the results.
  const std::vector<int> status = read_sel_file(*sel, mesh.num_vertices());
  const Eigen::Matrix4d m = read_def_file(*def);
  Constraints by_hand;
  std::vector<Eigen::RowVector3d> targets;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    if (status[static_cast<std::size_t>(v)] == 1) continue;
    const Eigen::Vector3d p = mesh.V.row(v).transpose();
    by_hand.indices.push_back(v);
    const Eigen::Vector3d q = status[static_cast<std::size_t>(v)] == 0 ? p : Eigen::Vector3d((m * p.homogeneous()).head<3>());
    targets.push_back(q.transpose());
  }
  by_hand.targets.resize(static_cast<Eigen::Index>(targets.size()), 3);
  for (std::size_t i = 0; i < targets.size(); ++i) by_hand.targets.row(static_cast<Eigen::Index>(i)) = targets[i];
  const SolveResult c = deform(mesh, by_hand, s.solver, session_solve_options(s));
  const double scale = bounding_box(mesh.V).diagonal();
  const double difference = (a.positions - c.positions).rowwise().norm().maxCoeff();
  MESSAGE("cactus: session vs. raw .def deformation differ by " << difference << " (bbox diagonal " << scale << ")");
  CHECK(difference < 1e-4 * scale);
  // And the pose really moved: the handle went up by a visible fraction of the size.
  CHECK((a.positions - mesh.V).rowwise().norm().maxCoeff() > 0.1 * scale);
}

TEST_CASE("deform: session settings reach the solver") {
  SessionFixture f = make_session_fixture("session_deform_settings");
  f.session.solver.vertex_stiffness.clear();
  f.session.solver.energy = EnergyVariant::spokes;
  f.session.solver.weights = WeightPolicy::clamped;
  f.session.groups.pop_back();
  f.session.max_iterations = 3;
  f.session.tolerance = 0.0;
  f.session.anderson_history = 0;
  save_session(f.dir / "s.json", f.session);
  const LoadedSession loaded = open_session_with_mesh(f.dir / "s.json");
  const SolveResult r = deform(loaded.mesh, session_constraints(loaded.session, loaded.mesh.V), loaded.session.solver,
                               session_solve_options(loaded.session));
  CHECK(r.iterations == 3);
  CHECK(r.status == SolveStatus::iteration_cap);
}

TEST_CASE("demo sessions in assets/ open on their meshes and pose them") {
  for (const char* name : {"bar", "cactus"}) {
    CAPTURE(name);
    const auto path = std::filesystem::path(ARAPEDIT_SOURCE_DIR) / "assets" / (std::string(name) + ".session.json");
    if (!std::filesystem::exists(path)) {
      MESSAGE("skipped: " << path.string() << " is absent");
      continue;
    }
    // Fails when the demo mesh was regenerated without rerunning arapedit_make_demo_sessions.
    const LoadedSession loaded = open_session_with_mesh(path);
    CHECK(loaded.warnings.empty());
    REQUIRE(loaded.session.groups.size() == 2);
    CHECK(loaded.session.groups[0].role == HandleRole::anchor);
    CHECK(loaded.session.groups[1].role == HandleRole::movable);
    const Constraints c = session_constraints(loaded.session, loaded.mesh.V);
    const SolveResult r = deform(loaded.mesh, c, loaded.session.solver, session_solve_options(loaded.session));
    REQUIRE(r.positions.allFinite());
    CHECK(r.status == SolveStatus::converged);
    // Hard constraints: every handle vertex sits on its target.
    for (std::size_t k = 0; k < c.indices.size(); ++k)
      CHECK((r.positions.row(c.indices[k]) - c.targets.row(static_cast<Eigen::Index>(k))).norm() < 1e-9);
    const double size = bounding_box(loaded.mesh.V).diagonal();
    CHECK((r.positions - loaded.mesh.V).rowwise().norm().maxCoeff() > 0.1 * size);  // clearly visible
  }
}

TEST_CASE("constraints files: a byte-order mark is skipped, a directory is named as one") {
  const auto dir = scratch_dir("constraints_bom");
  write_bytes(dir / "c.txt", "\xEF\xBB\xBF" "2\n0 1 2 3\n5 0.5 0 0\n");
  const Constraints c = read_constraints_file(dir / "c.txt", 8);
  CHECK(c.indices == std::vector<int>{0, 5});
  CHECK(c.targets(1, 0) == 0.5);
  std::filesystem::create_directories(dir / "folder.txt");
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "folder.txt", 8), doctest::Contains("folder.txt: is a directory"),
                       IOError);
  // A FIFO would block the open until some writer came.
  std::filesystem::remove(dir / "fifo.txt");
  REQUIRE(::mkfifo((dir / "fifo.txt").c_str(), 0600) == 0);
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "fifo.txt", 8), doctest::Contains("fifo.txt: a FIFO, not a file"),
                       IOError);
}

TEST_CASE("constraints files read numbers as the mesh readers do: decimal, whole token, finite") {
  const auto dir = scratch_dir("constraints_numbers");
  write_bytes(dir / "c.txt", "1\n0 +1 4.9e-324 0.1\n");
  const Constraints c = read_constraints_file(dir / "c.txt", 8);
  CHECK(c.targets(0, 0) == 1.0);
  CHECK(c.targets(0, 1) > 0.0);  // the smallest subnormal, not refused as out of range
  CHECK(c.targets(0, 2) == 0.1);  // correctly rounded
  write_bytes(dir / "c.txt", "1\n0 0x1p3 0 0\n");  // strtod would have read 8
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains(":2: coordinate '0x1p3' is not a number"),
                       InvalidInputError);
  write_bytes(dir / "c.txt", "1\n0 1e999 0 0\n");
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains(":2: coordinate '1e999' is not finite"),
                       InvalidInputError);
}

TEST_CASE("constraints files: blanks, comments, carriage returns and binary data, each named by line") {
  const auto dir = scratch_dir("constraints_lines");
  write_bytes(dir / "c.txt", "# targets\r\n\n  2  # two\r\n0\t1 2 3\r\n\n5 0.5 0 0 # last\n\n");
  const Constraints c = read_constraints_file(dir / "c.txt", 8);
  CHECK(c.indices == std::vector<int>{0, 5});
  CHECK(c.targets(0, 2) == 3.0);
  write_bytes(dir / "c.txt", std::string("1\n0 1 2 3\n\0\0\0", 14));
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains("c.txt:3: NUL byte"),
                       InvalidInputError);
  write_bytes(dir / "c.txt", "1\n0 1 2 3 4 5 6 7 8 9\n");
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains("c.txt:2: expected 'vertex_index x y z'"),
                       InvalidInputError);
  write_bytes(dir / "c.txt", "1 2\n");
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains("c.txt:1: expected the constraint count"),
                       InvalidInputError);
  write_bytes(dir / "c.txt", "2\n0 1 2 3");  // no newline at the end, one line short
  CHECK_THROWS_WITH_AS(read_constraints_file(dir / "c.txt", 8), doctest::Contains("c.txt:2: truncated: declared 2"),
                       InvalidInputError);
}
