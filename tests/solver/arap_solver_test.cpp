#include <doctest/doctest.h>

#include <cmath>
#include <thread>

#include <Eigen/Geometry>

#include "geometry/errors.h"
#include "geometry/procedural_shapes.h"
#include "geometry/mesh_io.h"
#include "solver/arap_solver.h"
#include "solver/benchmark_scenario.h"
#include "solver/parallel_for.h"
#include "solver_test_helpers.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;


TEST_CASE("a rigid motion of the constraints moves the whole mesh rigidly with zero energy") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1.5, -2.0, 0.25);
  // Both end caps and a few scattered vertices: ARAP's local/global iteration converges
  // linearly, so a handful of isolated handles on a long bar would need thousands of steps.
  std::vector<int> handles;
  for (int v = 0; v < bar.num_vertices(); ++v)
    if (bar.V(v, 0) < 1e-9 || bar.V(v, 0) > 10.0 - 1e-9 || v % 37 == 0) handles.push_back(v);
  Constraints c = rigid_constraints(bar, handles, R, t);
  SolveOptions options;
  options.max_iterations = 1500;
  options.relative_tolerance = 0.0;
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  // Exactly rigid targets: the motion itself, at once (the solver recognises them).
  SolveResult result = deform(bar, c, {}, options);
  CHECK(result.status == SolveStatus::converged);
  CHECK(result.iterations == 0);
  CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-12 * diagonal);
  CHECK(result.energy <= 1e-12 * diagonal * diagonal);
  // One handle off by 1e-9 of the diagonal, past the shortcut's tolerance: the local/global
  // iteration itself must come to the motion.
  c.targets(0, 0) += 1e-9 * diagonal;
  result = deform(bar, c, {}, options);
  MESSAGE("near-rigid motion: " << std::string(to_string(result.status)) << " after " << result.iterations
                                << " iterations, energy " << result.energy);
  CHECK(result.iterations > 0);
  CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
  CHECK(result.energy <= 1e-12 * diagonal * diagonal);
}

TEST_CASE("a rigid motion is taken at once beside a vertex in no triangle and an unconstrained piece") {
  // Each is a component of its own: they once switched the shortcut off (41 iterations to an
  // approximate pose on a tetrahedron, the cap on the bar). Held pieces stay where they are.
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Mesh mesh = bar;
  const int lone = mesh.num_vertices(), piece = lone + 1;
  mesh.V.conservativeResize(piece + 3, 3);
  mesh.V.row(lone) = Eigen::RowVector3d(50, 50, 50);
  mesh.V.middleRows(piece, 3) << 20, 0, 0, 21, 0, 0, 20, 1, 0;
  mesh.F.conservativeResize(mesh.F.rows() + 1, 3);
  mesh.F.row(mesh.F.rows() - 1) << piece, piece + 1, piece + 2;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.5, 1.0, -2.0);
  std::vector<int> handles;
  for (int v = 0; v < bar.num_vertices(); ++v)
    if (bar.V(v, 0) < 1e-9 || bar.V(v, 0) > 10.0 - 1e-9) handles.push_back(v);
  SolveOptions options;
  options.max_iterations = 200;
  const SolveResult result = deform(mesh, rigid_constraints(mesh, handles, R, t), {}, options);
  CHECK(result.status == SolveStatus::converged);
  CHECK(result.iterations == 0);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  CHECK((result.positions.topRows(lone) - expected).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(result.positions.bottomRows(4) == mesh.V.bottomRows(4));
  // The lone vertex constrained elsewhere: it goes to its target, and the bar's own constraints
  // alone decide the bar's motion.
  Constraints with_lone = rigid_constraints(mesh, handles, R, t);
  with_lone.indices.push_back(lone);
  with_lone.targets.conservativeResize(with_lone.targets.rows() + 1, 3);
  with_lone.targets.bottomRows(1) << 1, 2, 3;
  const SolveResult lone_moved = deform(mesh, with_lone, {}, options);
  CHECK(lone_moved.iterations == 0);
  CHECK((lone_moved.positions.topRows(lone) - expected).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(lone_moved.positions.row(lone) == Eigen::RowVector3d(1, 2, 3));

  // Two bars, each moved by a motion of its own: both motions at once (it had iterated to the
  // cap, 5e-3 off).
  Mesh two = bar;
  const int nb = bar.num_vertices();
  two.V.conservativeResize(2 * nb, 3);
  two.V.bottomRows(nb) = bar.V.rowwise() + Eigen::RowVector3d(0, 5, 0);
  two.F.conservativeResize(2 * bar.F.rows(), 3);
  two.F.bottomRows(bar.F.rows()) = bar.F.array() + nb;
  const Eigen::Matrix3d R2 = Eigen::AngleAxisd(-0.9, Eigen::Vector3d(1, 0, 0)).toRotationMatrix();
  const Eigen::Vector3d t2(-3.0, 0.5, 1.0);
  std::vector<int> second;
  for (int v : handles) second.push_back(v + nb);
  const Constraints both = concat(rigid_constraints(two, handles, R, t), rigid_constraints(two, second, R2, t2));
  const SolveResult both_moved = deform(two, both, {}, options);
  CHECK(both_moved.iterations == 0);
  CHECK((both_moved.positions.topRows(nb) - expected).cwiseAbs().maxCoeff() <= 1e-12);
  const Eigen::MatrixX3d expected2 = (two.V.bottomRows(nb) * R2.transpose()).rowwise() + t2.transpose();
  CHECK((both_moved.positions.bottomRows(nb) - expected2).cwiseAbs().maxCoeff() <= 1e-12);
}

TEST_CASE("anchors alone, from a posed start: the rest pose at once, not iterations to the cap") {
  // Every group turned into an anchor after a drag: the answer is the rest pose (E = 0), which
  // the iteration approaches only linearly, and a relative test never ends a solve whose
  // energy goes to zero (this ran to the cap at E ~ 1e-10).
  // Every variant, each solver first posed by a solve of its own (so the stateful ones carry
  // rotations from it into the next solve, as the live session's do).
  const Mesh cactus = make_cactus();
  const Constraints bent = make_benchmark_scenario(cactus).constraints;
  Constraints at_rest = bent;
  for (std::size_t k = 0; k < at_rest.indices.size(); ++k)
    at_rest.targets.row(static_cast<Eigen::Index>(k)) = cactus.V.row(at_rest.indices[k]);
  for (const EnergyVariant energy : {EnergyVariant::spokes, EnergyVariant::spokes_rims, EnergyVariant::sr_arap,
                                     EnergyVariant::r_ring, EnergyVariant::material}) {
    CAPTURE(to_string(energy));
    SolverSettings settings;
    settings.energy = energy;
    ArapSolver solver(cactus, settings);
    solver.set_constrained_vertices(at_rest.indices);
    SolveOptions options;
    options.max_iterations = 30;
    const SolveResult posed = solver.solve(bent.targets, nullptr, options);
    options.max_iterations = 500;
    options.anderson_history = 5;
    options.continue_rotations = true;
    const SolveResult result = solver.solve(at_rest.targets, &posed.positions, options);
    CHECK(result.status == SolveStatus::converged);
    CHECK(result.iterations == 0);
    CHECK((result.positions - cactus.V).cwiseAbs().maxCoeff() <= 1e-12 * bounding_box(cactus.V).diagonal());
  }
}

TEST_CASE("the iteration's split: Anderson's step is timed apart, and only when it runs") {
  // Attribution, not speed: without Anderson its column is exactly 0; with it, every iteration
  // after the first (which has no history yet) spends something there.
  const Mesh cactus = make_cactus();
  const Constraints c = make_benchmark_scenario(cactus).constraints;
  for (const int history : {0, 5}) {
    CAPTURE(history);
    SolveOptions options;
    options.max_iterations = 20;
    options.relative_tolerance = 0.0;
    options.anderson_history = history;
    const SolveResult result = deform(cactus, c, {}, options);
    REQUIRE(result.history.size() == 20);
    double summed = 0.0;
    for (const IterationReport& it : result.history) {
      CHECK(it.local_seconds > 0.0);
      if (history == 0) CHECK(it.anderson_seconds == 0.0);
      if (history > 0) CHECK(it.anderson_seconds > 0.0);
      summed += it.anderson_seconds;
    }
    CHECK(result.anderson_seconds == doctest::Approx(summed));
  }
}

TEST_CASE("a solve whose handles sit at rest converges at once, not on rounding noise") {
  // The rest pose's energy is rounding, ~1e-16 of the rest energies' sum; a relative test on it
  // never passes (the armadillo had run to the iteration cap at E = 5e-16).
  std::vector<Mesh> meshes{make_cactus()};
  if (const auto path = shared_mesh("armadillo.obj")) meshes.push_back(read_mesh(*path));
  for (const Mesh& mesh : meshes) {
    std::vector<int> handles;
    for (int v = 0; v < mesh.num_vertices(); v += 20) handles.push_back(v);
    Constraints c;
    c.indices = handles;
    c.targets.resize(static_cast<Eigen::Index>(handles.size()), 3);
    for (std::size_t k = 0; k < handles.size(); ++k) c.targets.row(static_cast<Eigen::Index>(k)) = mesh.V.row(handles[k]);
    for (int anderson : {0, 5}) {
      SolveOptions options;
      options.anderson_history = anderson;
      const SolveResult result = deform(mesh, c, {}, options);
      CAPTURE(mesh.num_vertices());
      CAPTURE(anderson);
      CHECK(result.status == SolveStatus::converged);
      CHECK(result.iterations <= 1);
      CHECK((result.positions - mesh.V).cwiseAbs().maxCoeff() <= 1e-12 * bounding_box(mesh.V).diagonal());
    }
  }
}

TEST_CASE("constraints are met exactly and the energy never increases (bar and cactus)") {
  const Mesh bar = make_bar({});
  const Mesh cactus = make_cactus();
  for (const Mesh* mesh : {&bar, &cactus}) {
    const Constraints c = mesh == &bar ? bend_bar(bar) : make_benchmark_scenario(cactus).constraints;
    SolveOptions options;
    options.max_iterations = 60;
    options.relative_tolerance = 0.0;
    const SolveResult result = deform(*mesh, c, {}, options);
    REQUIRE(result.positions.allFinite());
    for (std::size_t k = 0; k < c.indices.size(); ++k)
      CHECK(result.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
    CHECK(result.iterations == 60);
    CHECK(result.energy < 0.5 * result.initial_energy);
    check_monotone(result);
  }
}

TEST_CASE("the energy never increases on the shared meshes") {
  for (const char* name : {"bunny.off", "camelhead.off", "fertility.off", "cow.off", "elephant.obj"}) {
    auto path = test::shared_mesh(name);
    if (!path) continue;
    INFO(name);
    const Mesh mesh = read_mesh(*path);
    const BenchmarkScenario s = make_benchmark_scenario(mesh);
    SolveOptions options;
    options.max_iterations = 25;
    options.relative_tolerance = 0.0;
    const SolveResult result = deform(mesh, s.constraints, {}, options);
    REQUIRE(result.positions.allFinite());
    check_monotone(result);
  }
}

TEST_CASE("with the raw weights a rise of the energy is not taken for convergence") {
  // The paper's weights make the plain step non-monotone on obtuse triangles: the bunny's
  // scenario rises within its first iterations, which the stopping test once read as a
  // decrease below the tolerance ("converged after 2 iterations").
  auto path = test::shared_mesh("bunny.off");
  if (!path) return;
  const Mesh mesh = read_mesh(*path);
  const BenchmarkScenario s = make_benchmark_scenario(mesh);
  SolverSettings settings;
  settings.weights = WeightPolicy::raw;
  SolveOptions options;
  options.max_iterations = 300;
  const SolveResult result = deform(mesh, s.constraints, settings, options);
  REQUIRE(result.positions.allFinite());
  bool rose = false;
  double previous = result.initial_energy;
  for (const IterationReport& it : result.history) {
    rose = rose || it.energy > previous * (1.0 + options.relative_tolerance);
    previous = it.energy;
  }
  CHECK(rose);  // else this mesh no longer exercises the rule
  if (result.status == SolveStatus::converged && result.history.size() >= 2) {
    const double before = result.history[result.history.size() - 2].energy;
    CHECK(std::abs(before - result.energy) <= options.relative_tolerance * before);
  }
}

TEST_CASE("a mesh at a scale whose weights leave double's range is refused, one within it deforms as at 1") {
  Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  Mesh huge = bar, tiny = bar, large = bar;
  huge.V *= 1e78;   // all regions once lost their weights and stayed at rest, torn off the handles
  tiny.V *= 1e-85;
  large.V *= 1e50;
  CHECK_THROWS_WITH_AS(ArapSolver{huge}, doctest::Contains("outside [1e-60, 1e60]"), InvalidInputError);
  CHECK_THROWS_WITH_AS(ArapSolver{tiny}, doctest::Contains("rescale the mesh"), InvalidInputError);
  // Smaller still: the diagonal's square underflows, and it had read as 0, a mesh of coincident
  // vertices, accepted.
  Mesh tinier = bar;
  tinier.V *= 1e-200;
  CHECK_THROWS_WITH_AS(ArapSolver{tinier}, doctest::Contains("(4.24264e-200) is outside [1e-60, 1e60]"), InvalidInputError);
  CHECK(bounding_box(tinier.V).diagonal() > 0.0);
  Mesh stray = bar;  // an unreferenced vertex far away is no weight's business
  stray.V.conservativeResize(bar.V.rows() + 1, 3);
  stray.V.row(bar.V.rows()) << 1e61, 0, 0;
  CHECK_NOTHROW(ArapSolver{stray});
  Constraints c = bend_bar(bar);
  Constraints scaled = c;
  scaled.targets *= 1e50;
  SolveOptions options;
  options.max_iterations = 20;
  const SolveResult at_one = deform(bar, c, {}, options);
  const SolveResult at_scale = deform(large, scaled, {}, options);
  CHECK((at_scale.positions / 1e50 - at_one.positions).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("targets too far away to square their distances fail with a clear error, not NaN positions") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  ArapSolver solver(bar);
  solver.set_constrained_vertices({0, 1});
  Eigen::MatrixX3d targets = bar.V.topRows(2);
  targets(1, 0) = 1e200;
  CHECK_THROWS_WITH_AS(solver.solve(targets, nullptr), doctest::Contains("too far from the mesh"), SolverError);
  targets(1, 0) = 1e155;  // its square is finite, a sum of them is not
  CHECK_THROWS_WITH_AS(solver.solve(targets, nullptr), doctest::Contains("too far from the mesh"), SolverError);
}

TEST_CASE("with Anderson acceleration a solve ends on a plain step, not on a stalled extrapolation" *
          doctest::test_suite("long_single_solve")) {
  // On the armadillo's benchmark scenario a history of 3 once met the 1e-4 test after 25
  // iterations with an accelerated step that barely lowered E, 10% above the minimum.
  auto path = test::shared_mesh("armadillo.obj");
  if (!path) return;
  const Mesh mesh = read_mesh(*path);
  const BenchmarkScenario scenario = make_benchmark_scenario(mesh);
  ArapSolver solver(mesh);
  solver.set_constrained_vertices(scenario.constraints.indices);
  SolveOptions options;
  options.max_iterations = 2000;
  const SolveResult plain = solver.solve(scenario.constraints.targets, nullptr, options);
  REQUIRE(plain.status == SolveStatus::converged);
  options.anderson_history = 3;
  const SolveResult accelerated = solver.solve(scenario.constraints.targets, nullptr, options);
  MESSAGE("armadillo: plain " << plain.iterations << " iterations, E " << plain.energy << "; Anderson m = 3 "
                              << accelerated.iterations << " iterations, E " << accelerated.energy);
  REQUIRE(accelerated.status == SolveStatus::converged);
  CHECK_FALSE(accelerated.history.back().accelerated);
  CHECK(accelerated.energy <= 1.005 * plain.energy);
  CHECK(accelerated.iterations < plain.iterations);
}

TEST_CASE("the factorization is reused across solves with new targets") {
  const Mesh bar = make_bar({});
  Constraints c = bend_bar(bar);
  ArapSolver solver(bar);
  solver.set_constrained_vertices(c.indices);
  const double factor_time = solver.report().factor_seconds;
  // The benchmark's limit streams what the report says: the supernodal values (8 B each) and
  // their row indices, less than a simplicial factor's 12 B per non-zero.
  CHECK(solver.report().factor_bytes >= 8 * solver.report().factor_nonzeros);
  CHECK(solver.report().factor_bytes < 12 * solver.report().factor_nonzeros);
  SolveOptions options;
  options.max_iterations = 30;
  const SolveResult first = solver.solve(c.targets, nullptr, options);
  c.targets.col(2).array() += 0.5;
  const SolveResult warm = solver.solve(c.targets, &first.positions, options);
  CHECK(solver.report().factor_seconds == factor_time);  // no refactorization happened
  for (std::size_t k = 0; k < c.indices.size(); ++k)
    CHECK(warm.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
}

TEST_CASE("each iteration's callback sees that iteration's pose, and the result is the last one") {
  // The plain variants keep their iterates beside the local step's rest positions and bring
  // the pose up to date only where it is read: every read must see the newest iterate.
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  const Constraints c = bend_bar(bar);
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    for (int history : {0, 5}) {
      CAPTURE(history);
      ArapSolver solver(bar, settings_for(variant));
      solver.set_constrained_vertices(c.indices);
      SolveOptions options;
      options.anderson_history = history;
      options.max_iterations = 12;
      options.relative_tolerance = 0.0;
      std::vector<Eigen::MatrixX3d> seen;
      std::vector<double> reported;
      options.on_iteration = [&](const IterationReport& it, const IteratePositions& X) {
        seen.push_back(X.get());
        reported.push_back(it.energy);
        return true;
      };
      const SolveResult result = solver.solve(c.targets, nullptr, options);
      REQUIRE(seen.size() == 12);
      for (std::size_t k = 1; k < seen.size(); ++k) {
        CAPTURE(k);
        CHECK((seen[k] - seen[k - 1]).norm() > 0.0);  // a new pose every iteration
        if (variant == EnergyVariant::spokes || variant == EnergyVariant::spokes_rims || variant == EnergyVariant::r_ring)
          CHECK(solver.energy(seen[k]) == doctest::Approx(reported[k]).epsilon(1e-9));
      }
      CHECK(result.positions == seen.back());
    }
  }
}

TEST_CASE("continuing from the last solve's rotations skips one local step and reaches the same pose") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  const Constraints c = bend_bar(bar);
  Constraints moved = c;
  moved.targets.col(2).array() += 0.3;
  SolveOptions first_options;
  first_options.max_iterations = 30;
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    for (int history : {0, 5}) {
      CAPTURE(history);
      // Plain iterations converge linearly: the agreement of the two paths' end poses is
      // checked with Anderson acceleration, which gets there in far fewer.
      SolveOptions tight;
      tight.anderson_history = history;
      tight.max_iterations = history > 0 ? 20000 : 40;
      tight.relative_tolerance = history > 0 ? 1e-13 : 0.0;
      // Two solvers on the same path so far; one continues from its rotations, one refits them.
      ArapSolver continuing(bar, settings_for(variant)), refitting(bar, settings_for(variant));
      continuing.set_constrained_vertices(c.indices);
      refitting.set_constrained_vertices(c.indices);
      SolveOptions options = tight;
      options.continue_rotations = true;
      ArapSolver fresh(bar, settings_for(variant));
      fresh.set_constrained_vertices(c.indices);
      SolveOptions first_continuing = first_options;
      first_continuing.continue_rotations = true;  // nothing to continue from on a solver's first solve
      CHECK(std::isfinite(fresh.solve(c.targets, &bar.V, first_continuing).initial_energy));
      const SolveResult start = continuing.solve(c.targets, nullptr, first_options);
      refitting.solve(c.targets, nullptr, first_options);

      int first_steps = 0;
      Eigen::MatrixX3d first_step_pose, first_iterate;
      options.on_first_global_step = [&](const Eigen::MatrixX3d& X) {
        ++first_steps;
        first_step_pose = X;
      };
      options.on_iteration = [&](const IterationReport& it, const IteratePositions& X) {
        if (it.iteration == 1) first_iterate = X.get();
        return true;
      };
      const SolveResult continued = continuing.solve(moved.targets, &start.positions, options);
      const SolveResult refitted = refitting.solve(moved.targets, &start.positions, tight);
      CHECK(std::isnan(continued.initial_energy));
      CHECK(std::isfinite(refitted.initial_energy));
      check_monotone(continued);
      CHECK(first_steps == 1);
      CHECK(first_step_pose == first_iterate);  // the first iteration's pose is its global step's
      if (history == 0) continue;
      REQUIRE(continued.status == SolveStatus::converged);
      const double difference = (continued.positions - refitted.positions).norm() / refitted.positions.norm();
      CHECK(difference <= 1e-7);  // two paths to one minimum: the energy, flat there, resolves it to ~1e-8
      CHECK(continued.energy == doctest::Approx(refitted.energy).epsilon(1e-10));
    }
  }
}

TEST_CASE("the constrained response is the global step's answer to a move of the targets") {
  // Planar grid, boundary held: cotan weights reproduce affine functions on a plane (right
  // isosceles triangles: no weight clamped), so the response to an affine map of the boundary
  // is that map on every vertex.
  const Mesh grid = make_grid(12, 9, 3.0, 2.0);
  const std::vector<int> boundary = vertices_where(grid, [](const Eigen::Vector3d& p) {
    return p.x() < 1e-9 || p.y() < 1e-9 || p.x() > 3.0 - 1e-9 || p.y() > 2.0 - 1e-9;
  });
  ArapSolver solver(grid);
  solver.set_constrained_vertices(boundary);
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, -0.4, 0.9, 0.2, 0.5, 0.1, 1.1;
  const Eigen::RowVector3d t(0.2, -0.7, 1.5);
  const auto k = static_cast<Eigen::Index>(boundary.size());
  Eigen::MatrixXd W(k, 4);  // three columns of an affine map and a fourth: plain translation
  for (Eigen::Index r = 0; r < k; ++r) {
    W.row(r).head<3>() = grid.V.row(boundary[static_cast<std::size_t>(r)]) * A.transpose() + t;
    W(r, 3) = 1.0;
  }
  const Eigen::MatrixXd G = solver.constrained_response(W);
  REQUIRE(G.rows() == grid.num_vertices());
  REQUIRE(G.cols() == 4);
  const Eigen::MatrixX3d affine = (grid.V * A.transpose()).rowwise() + t;
  CHECK((G.leftCols<3>() - affine).cwiseAbs().maxCoeff() < 1e-10);
  CHECK((G.col(3).array() - 1.0).abs().maxCoeff() < 1e-10);  // constants are harmonic
  CHECK_THROWS_AS((void)solver.constrained_response(Eigen::MatrixXd(k + 1, 3)), InvalidInputError);

  // On a curved mesh, for every energy: a solve that continues from the same rotations puts its
  // first global step for targets t + W·D exactly at the one for t plus G·D.
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  const Constraints c = bend_bar(bar);
  const auto kb = static_cast<Eigen::Index>(c.indices.size());
  Eigen::MatrixXd E(kb, 4);
  for (Eigen::Index r = 0; r < kb; ++r) E.row(r) << c.targets.row(r), 1.0;
  Eigen::Matrix<double, 4, 3> D;
  D << 0.02, 0.01, -0.03, -0.01, 0.03, 0.0, 0.01, 0.0, 0.02, 0.1, -0.2, 0.3;
  const Eigen::MatrixX3d moved = c.targets + E * D;
  SolveOptions warm_up;
  warm_up.max_iterations = 10;
  SolveOptions one_step;
  one_step.max_iterations = 1;
  one_step.continue_rotations = true;
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    ArapSolver a(bar, settings_for(variant)), b(bar, settings_for(variant));
    a.set_constrained_vertices(c.indices);
    b.set_constrained_vertices(c.indices);
    const SolveResult start = a.solve(c.targets, nullptr, warm_up);
    b.solve(c.targets, nullptr, warm_up);
    Eigen::MatrixX3d step_a, step_b;
    SolveOptions capture_a = one_step, capture_b = one_step;
    capture_a.on_first_global_step = [&](const Eigen::MatrixX3d& X) { step_a = X; };
    capture_b.on_first_global_step = [&](const Eigen::MatrixX3d& X) { step_b = X; };
    a.solve(c.targets, &start.positions, capture_a);
    b.solve(moved, &start.positions, capture_b);
    const Eigen::MatrixXd response = b.constrained_response(E);
    const Eigen::MatrixX3d predicted = step_a + response * D;
    CHECK((predicted - step_b).cwiseAbs().maxCoeff() < 1e-9 * bar.V.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("a solver on a shared precompute solves as one built afresh, beside it on another thread") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  // A second handle set on the same mesh: the moved end loses half its vertices.
  Constraints fewer = c;
  fewer.indices.resize(c.indices.size() - 4);
  fewer.targets = c.targets.topRows(static_cast<Eigen::Index>(fewer.indices.size()));
  SolveOptions options;
  options.max_iterations = 25;
  options.relative_tolerance = 0.0;
  auto relative_difference = [](const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
    return (a - b).norm() / b.norm();
  };
  for (EnergyVariant variant : {EnergyVariant::spokes, EnergyVariant::spokes_rims, EnergyVariant::sr_arap,
                                EnergyVariant::r_ring, EnergyVariant::material}) {
    CAPTURE(to_string(variant));
    SolverSettings settings;
    settings.energy = variant;
    ArapSolver original(bar, settings);
    ArapSolver shared(original.shared_precompute());
    CHECK(shared.shared_precompute() == original.shared_precompute());
    CHECK(shared.report().weights_seconds == 0.0);  // nothing was recomputed
    CHECK(shared.settings() == settings);
    original.set_constrained_vertices(c.indices);
    shared.set_constrained_vertices(fewer.indices);
    // Both solve at once: they share only read-only data (ThreadSanitizer watches this).
    SolveResult from_shared;
    std::thread beside([&] { from_shared = shared.solve(fewer.targets, nullptr, options); });
    const SolveResult from_original = original.solve(c.targets, nullptr, options);
    beside.join();

    ArapSolver fresh(bar, settings);
    fresh.set_constrained_vertices(fewer.indices);
    const SolveResult expected = fresh.solve(fewer.targets, nullptr, options);
    CHECK(relative_difference(from_shared.positions, expected.positions) <= 1e-12);
    CHECK(from_shared.energy == doctest::Approx(expected.energy).epsilon(1e-12));
    // The original's own constrained set is untouched by the other's.
    ArapSolver fresh_all(bar, settings);
    fresh_all.set_constrained_vertices(c.indices);
    CHECK(relative_difference(from_original.positions, fresh_all.solve(c.targets, nullptr, options).positions) <=
          1e-12);
  }
  CHECK_THROWS_WITH_AS(ArapSolver(std::shared_ptr<const ArapSolver::SharedPrecompute>{}), "no precompute given",
                       InvalidInputError);
}

TEST_CASE("unreferenced vertices and components without constraints stay where they are") {
  Mesh a = make_bar({10, 2, 2, 5.0, 1.0, 1.0});
  Mesh b = make_bar({4, 2, 2, 2.0, 1.0, 1.0});
  Mesh both;
  const auto na = a.V.rows(), nb = b.V.rows();
  both.V.resize(na + nb + 1, 3);
  both.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(0, 5, 0)), Eigen::RowVector3d(9, 9, 9);
  both.F.resize(a.F.rows() + b.F.rows(), 3);
  both.F << a.F, (b.F.array() + static_cast<int>(na)).matrix();
  std::vector<int> left, right;
  for (int v = 0; v < na; ++v) {
    if (a.V(v, 0) < 1e-9) left.push_back(v);
    if (a.V(v, 0) > 5.0 - 1e-9) right.push_back(v);
  }
  Constraints c;
  c.indices = left;
  c.indices.insert(c.indices.end(), right.begin(), right.end());
  c.targets.resize(static_cast<Eigen::Index>(c.indices.size()), 3);
  for (std::size_t k = 0; k < c.indices.size(); ++k)
    c.targets.row(static_cast<Eigen::Index>(k)) =
        both.V.row(c.indices[k]) + (k >= left.size() ? Eigen::RowVector3d(0, 1, 0) : Eigen::RowVector3d::Zero());
  PrecomputeReport report;
  const SolveResult result = deform(both, c, {}, {}, &report);
  REQUIRE(result.positions.allFinite());
  CHECK(report.unreferenced_vertices == 1);
  CHECK(report.unconstrained_components == 2);  // the second bar and the lone vertex
  CHECK(report.held_vertices == nb + 1);
  CHECK(result.positions.bottomRows(nb + 1) == both.V.bottomRows(nb + 1));
}

TEST_CASE("degenerate triangles deform without NaN") {
  Mesh grid = make_plane_grid(8, 8, 1.0, 1.0);
  // Collapse one vertex onto its neighbour (zero-area triangles) and squash another (needles).
  grid.V.row(20) = grid.V.row(21);
  grid.V(30, 1) = grid.V(38, 1) - 1e-10;
  Constraints c;
  c.indices = {0, 7, 56, 63};
  c.targets = Eigen::MatrixX3d(4, 3);
  c.targets << grid.V.row(0), grid.V.row(7), grid.V.row(56) + Eigen::RowVector3d(0, 0, 0.3),
      grid.V.row(63) + Eigen::RowVector3d(0, 0, 0.3);
  PrecomputeReport report;
  const SolveResult result = deform(grid, c, {}, {}, &report);
  CHECK(result.positions.allFinite());
  CHECK(report.degenerate_triangles > 0);
}

TEST_CASE("every vertex constrained: the result is the targets") {
  const Mesh bar = make_bar({2, 1, 1, 2.0, 1.0, 1.0});
  Constraints c;
  for (int v = 0; v < bar.num_vertices(); ++v) c.indices.push_back(v);
  c.targets = bar.V.array() + 1.0;
  const SolveResult result = deform(bar, c);
  CHECK(result.status == SolveStatus::no_free_vertices);
  CHECK(result.positions == c.targets);
}

TEST_CASE("no vertex constrained: the mesh stays at rest with a clear status") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  PrecomputeReport report;
  const SolveResult result = deform(bar, Constraints{{}, Eigen::MatrixX3d(0, 3)}, {}, {}, &report);
  CHECK(result.status == SolveStatus::no_free_vertices);
  CHECK(report.unconstrained_components == 1);
  CHECK(result.positions == bar.V);
}

TEST_CASE("bad arguments are rejected with clear messages") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  ArapSolver solver(bar);
  CHECK_THROWS_WITH_AS(solver.set_constrained_vertices({0, 0}), doctest::Contains("constrained twice"), InvalidInputError);
  CHECK_THROWS_WITH_AS(solver.set_constrained_vertices({-1}), doctest::Contains("outside"), InvalidInputError);
  CHECK_THROWS_WITH_AS(solver.solve(Eigen::MatrixX3d(0, 3), nullptr), doctest::Contains("before set_constrained"),
                       InvalidInputError);
  solver.set_constrained_vertices({0, 1});
  CHECK_THROWS_WITH_AS(solver.solve(Eigen::MatrixX3d::Zero(3, 3), nullptr), doctest::Contains("expected 2 target rows"),
                       InvalidInputError);
  Eigen::MatrixX3d nan_targets = Eigen::MatrixX3d::Zero(2, 3);
  nan_targets(1, 1) = std::nan("");
  CHECK_THROWS_WITH_AS(solver.solve(nan_targets, nullptr), doctest::Contains("not finite"), InvalidInputError);
  Mesh broken = bar;
  broken.F(3, 1) = 10000;
  CHECK_THROWS_WITH_AS(ArapSolver{broken}, doctest::Contains("mesh.F(3, 1)"), InvalidInputError);
}

TEST_CASE("a solve big enough for the row passes on two threads matches the one-thread solve") {
  // Above ParallelFor::kParallelRows free vertices the scatter into X, the local step's
  // padding, the solve's permutations and Anderson's passes split between the threads.
  const Mesh bar = make_bar({200, 50, 50, 8.0, 2.0, 2.0});
  const Constraints c = make_benchmark_scenario(bar).constraints;
  REQUIRE(bar.num_vertices() - static_cast<int>(c.indices.size()) >= static_cast<int>(ParallelFor::kParallelRows));
  SolveOptions options;
  options.max_iterations = 4;
  options.relative_tolerance = 0.0;
  options.anderson_history = 3;
  SolverSettings one, two;
  one.threads = 1;
  two.threads = 2;
  const SolveResult serial = deform(bar, c, one, options);
  const SolveResult parallel = deform(bar, c, two, options);
  REQUIRE(parallel.positions.allFinite());
  const double diagonal = bounding_box(bar.V).diagonal();
  CHECK((parallel.positions - serial.positions).rowwise().norm().maxCoeff() <= 1e-9 * diagonal);
  CHECK(parallel.energy == doctest::Approx(serial.energy).epsilon(1e-9));
  CHECK(parallel.energy < 0.5 * parallel.initial_energy);
}
