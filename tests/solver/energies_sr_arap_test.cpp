// SR-ARAP (Levi & Gotsman 2014; CGAL's SRE_ARAP): rigid poses cost nothing, the coloured
// Gauss-Seidel local step keeps the energy monotone, α = 0 is the spokes energy, and near a
// point handle the smoothed rotations bend the surface less sharply than plain ARAP.
#include <doctest/doctest.h>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "solver/benchmark_scenario.h"
#include "solver/cotan_weights.h"
#include "solver/energies/sr_arap_local_step.h"
#include "solver/energies/vertex_coloring.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

// make_bar({}) with the left end fixed and the centre vertex of the right end cap pulled
// sideways by 2: a point handle, where plain ARAP creases the surface around the handle.
Constraints point_handle_scene(const Mesh& bar, int& tip) {
  tip = -1;
  for (int v = 0; v < bar.num_vertices(); ++v)
    if (std::abs(bar.V(v, 0) - 10.0) < 1e-9 && std::abs(bar.V(v, 1) - 0.5) < 1e-9 && std::abs(bar.V(v, 2) - 0.5) < 1e-9)
      tip = v;
  REQUIRE(tip >= 0);
  const auto left = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() < 1e-9; });
  return concat(rigid_constraints(bar, left, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                rigid_constraints(bar, {tip}, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 2.0, 0.0)));
}

}  // namespace

TEST_CASE("vertex colouring: adjacent vertices never share a colour, every vertex has one") {
  const Mesh cactus = make_cactus();
  const EdgeWeights w = cotan_edge_weights(cactus.V, cactus.F, WeightPolicy::clamped);
  const VertexAdjacency adj = vertex_adjacency(cactus.num_vertices(), w);
  const VertexColoring coloring = greedy_vertex_coloring(adj);
  std::vector<int> color(static_cast<std::size_t>(cactus.num_vertices()), -1);
  for (int c = 0; c < coloring.num_colors(); ++c)
    for (int k = coloring.class_begin[static_cast<std::size_t>(c)]; k < coloring.class_begin[static_cast<std::size_t>(c) + 1]; ++k) {
      const int v = coloring.vertices[static_cast<std::size_t>(k)];
      CHECK(color[static_cast<std::size_t>(v)] == -1);
      color[static_cast<std::size_t>(v)] = c;
    }
  int max_valence = 0, clashes = 0;
  for (int v = 0; v < cactus.num_vertices(); ++v) {
    CHECK(color[static_cast<std::size_t>(v)] >= 0);
    max_valence = std::max(max_valence, adj.valence(v));
    for (int s = adj.begin[static_cast<std::size_t>(v)]; s < adj.begin[static_cast<std::size_t>(v) + 1]; ++s) {
      const int u = adj.neighbor[static_cast<std::size_t>(s)];
      CHECK(adj.edge[static_cast<std::size_t>(s)] >= 0);
      if (color[static_cast<std::size_t>(u)] == color[static_cast<std::size_t>(v)]) ++clashes;
      if (s > adj.begin[static_cast<std::size_t>(v)]) CHECK(adj.neighbor[static_cast<std::size_t>(s) - 1] < u);
    }
  }
  CHECK(clashes == 0);
  CHECK(coloring.num_colors() <= max_valence + 1);
  MESSAGE("cactus: " << coloring.num_colors() << " colours, max valence " << max_valence);
}

TEST_CASE("sr-arap: a rigid motion of the constraints gives the rigid pose with zero energy") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const Constraints c = rigid_scene(bar, R, t);
  SolveOptions options;
  options.max_iterations = 2000;
  options.relative_tolerance = 0.0;
  const SolveResult result = deform(bar, c, settings_for(EnergyVariant::sr_arap), options);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  MESSAGE("sr-arap rigid: " << result.iterations << " iterations, energy " << result.energy);
  CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
  CHECK(result.energy <= 1e-12 * diagonal * diagonal);
  // The smoothness term vanishes too: all rotations equal R.
  CHECK(ArapSolver(bar, settings_for(EnergyVariant::sr_arap)).energy(expected) <= 1e-12 * diagonal * diagonal);
}

TEST_CASE("sr-arap: the energy, smoothness term included, never increases (bar, cactus, point handle, Anderson)") {
  const Mesh bar = make_bar({});
  const Mesh cactus = make_cactus();
  int tip = 0;
  const std::vector<std::pair<const Mesh*, Constraints>> scenes = {
      {&bar, bend_bar(bar)}, {&cactus, make_benchmark_scenario(cactus).constraints}, {&bar, point_handle_scene(bar, tip)}};
  for (const auto& [mesh, c] : scenes)
    for (int anderson : {0, 5}) {
      CAPTURE(mesh->num_vertices());
      CAPTURE(anderson);
      SolveOptions options;
      options.max_iterations = 80;
      options.relative_tolerance = 0.0;
      options.anderson_history = anderson;
      ArapSolver solver(*mesh, settings_for(EnergyVariant::sr_arap));
      solver.set_constrained_vertices(c.indices);
      const SolveResult result = solver.solve(c.targets, nullptr, options);
      REQUIRE(result.positions.allFinite());
      for (std::size_t k = 0; k < c.indices.size(); ++k)
        CHECK(result.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
      CHECK(result.energy < 0.5 * result.initial_energy);
      check_monotone(result);
      // energy() relaxes the coupled rotations fully: never above the solver's own figure,
      // and the per-vertex shares add up to it.
      const double relaxed = solver.energy(result.positions);
      CHECK(relaxed <= result.energy * (1.0 + 1e-12));
      CHECK(solver.cell_energies(result.positions).sum() == doctest::Approx(relaxed).epsilon(1e-9));
      // A warm restart from the result continues from the solver's rotations: it cannot go up.
      const SolveResult again = solver.solve(c.targets, &result.positions, options);
      CHECK(again.initial_energy <= result.energy * (1.0 + 1e-12));
      check_monotone(again);
    }
}

TEST_CASE("sr-arap with α = 0 is the spokes energy") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  SolverSettings settings = settings_for(EnergyVariant::sr_arap);
  settings.sr_alpha = 0.0;
  SolveOptions options;
  options.max_iterations = 40;
  options.relative_tolerance = 0.0;
  const SolveResult sr = deform(bar, c, settings, options);
  const SolveResult spokes = deform(bar, c, settings_for(EnergyVariant::spokes), options);
  CHECK(sr.iterations == spokes.iterations);
  CHECK((sr.positions - spokes.positions).cwiseAbs().maxCoeff() <= 1e-9);
  CHECK(sr.energy == doctest::Approx(spokes.energy).epsilon(1e-9));
}

TEST_CASE("sr-arap bends less sharply than ARAP around a point handle") {
  const Mesh bar = make_bar({});
  int tip = 0;
  const Constraints c = point_handle_scene(bar, tip);
  SolveOptions options;
  options.max_iterations = 5000;
  options.relative_tolerance = 1e-6;
  const SolveResult arap = deform(bar, c, settings_for(EnergyVariant::spokes), options);
  const SolveResult sr = deform(bar, c, settings_for(EnergyVariant::sr_arap), options);
  REQUIRE(arap.status == SolveStatus::converged);
  REQUIRE(sr.status == SolveStatus::converged);
  // Dihedral angles of the edges within 0.6 of the handle (its end cap's neighbourhood).
  const Eigen::Vector3d handle = bar.V.row(tip).transpose();
  const double arap_change = max_dihedral_change(bar, arap.positions, handle, 0.6);
  const double sr_change = max_dihedral_change(bar, sr.positions, handle, 0.6);
  MESSAGE("max dihedral change near the point handle: ARAP " << arap_change << " rad, SR-ARAP " << sr_change
                                                              << " rad (" << arap.iterations << " / " << sr.iterations
                                                              << " iterations)");
  CHECK(sr_change < 0.75 * arap_change);
  // Measured: ARAP 0.175 rad, SR-ARAP (α = 0.02) 0.102 rad.
}

TEST_CASE("sr-arap solves without Anderson acceleration: the history changes nothing") {
  // Its extrapolated steps were rejected nearly always, each rejection a second local step.
  const Mesh cactus = make_cactus();
  const Constraints c = make_benchmark_scenario(cactus).constraints;
  SolveResult by_history[2];
  for (int k = 0; k < 2; ++k) {
    SolveOptions options;
    options.max_iterations = 40;
    options.anderson_history = k == 0 ? 0 : 5;
    ArapSolver solver(cactus, settings_for(EnergyVariant::sr_arap));
    solver.set_constrained_vertices(c.indices);
    by_history[k] = solver.solve(c.targets, nullptr, options);
  }
  CHECK(by_history[1].iterations == by_history[0].iterations);
  CHECK(by_history[1].positions == by_history[0].positions);
  for (const IterationReport& it : by_history[1].history) CHECK_FALSE(it.accelerated);
  CHECK_FALSE(anderson_applies_to(EnergyVariant::sr_arap));
  CHECK(anderson_applies_to(EnergyVariant::material));
}

TEST_CASE("sr-arap rejects a negative, non-finite or too large α") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  SolverSettings settings = settings_for(EnergyVariant::sr_arap);
  settings.sr_alpha = -1.0;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("sr_alpha"), InvalidInputError);
  settings.sr_alpha = std::nan("");
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("sr_alpha"), InvalidInputError);
  settings.sr_alpha = 1e7;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("sr_alpha must be in [0, 1e+06], got 1e+07"),
                       InvalidInputError);
  // Other variants ignore the field.
  settings.energy = EnergyVariant::spokes;
  CHECK_NOTHROW(ArapSolver(bar, settings));
}
