// r-ring cells (after Chen et al. 2017): r = 1 is the spokes energy exactly; the cells hold
// the edges of the (r−1)-ring's spokes; rigid poses cost nothing; the energy is monotone; and a
// larger r spreads the bar's bend (lower peak curvature): a stiffer material.
#include <doctest/doctest.h>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "solver/benchmark_scenario.h"
#include "solver/cotan_weights.h"
#include "solver/energies/r_ring_cells.h"
#include "solver/energies/spokes_cells.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

SolverSettings ring(int r) {
  SolverSettings s = settings_for(EnergyVariant::r_ring);
  s.ring_radius = r;
  return s;
}

int cell_size(const ArapCells& cells, int c) {
  return cells.cell_begin[static_cast<std::size_t>(c) + 1] - cells.cell_begin[static_cast<std::size_t>(c)];
}

}  // namespace

TEST_CASE("r-ring with r = 1 is the spokes energy, cell for cell and iterate for iterate") {
  const Mesh bar = make_bar({});
  const EdgeWeights w = cotan_edge_weights(bar.V, bar.F, WeightPolicy::clamped);
  const ArapCells spokes = build_spokes_cells(bar, w, {});
  const ArapCells r1 = build_r_ring_cells(bar, w, 1, {}, {});
  REQUIRE(r1.edges.size() == spokes.edges.size());
  CHECK(r1.cell_begin == spokes.cell_begin);
  int differing = 0;
  for (std::size_t k = 0; k < spokes.edges.size(); ++k)
    differing += r1.edges[k].a != spokes.edges[k].a || r1.edges[k].b != spokes.edges[k].b || r1.edges[k].w != spokes.edges[k].w;
  CHECK(differing == 0);

  const Constraints c = bend_bar(bar);
  SolveOptions options;
  options.max_iterations = 30;
  options.relative_tolerance = 0.0;
  const SolveResult a = deform(bar, c, ring(1), options), b = deform(bar, c, settings_for(EnergyVariant::spokes), options);
  CHECK(a.positions == b.positions);
  CHECK(a.energy == b.energy);
}

TEST_CASE("r-ring cells hold every edge with an endpoint within r − 1 rings") {
  // A regular grid (valence 6 inside): r = 2 at an interior vertex = the 7 vertices' 42 edge
  // ends, minus the 12 edges (6 spokes, 6 rims) counted from both ends = 30 edges.
  const Mesh grid = make_plane_grid(9, 9, 1.0, 1.0);
  const int centre = 4 * 9 + 4;
  const EdgeWeights w = cotan_edge_weights(grid.V, grid.F, WeightPolicy::raw);
  std::vector<int> valence(static_cast<std::size_t>(grid.num_vertices()), 0);
  for (std::size_t e = 0; e < w.i.size(); ++e) {
    ++valence[static_cast<std::size_t>(w.i[e])];
    ++valence[static_cast<std::size_t>(w.j[e])];
  }
  REQUIRE(valence[static_cast<std::size_t>(centre)] == 6);
  // The grid's diagonals have zero cotan weight (right angles) and zero-weight edges are
  // dropped from cells: count with unit weights to see the topology.
  EdgeWeights positive = w;
  for (double& x : positive.w) x = 1.0;
  const ArapCells r2 = build_r_ring_cells(grid, positive, 2, {}, {});
  CHECK(cell_size(r2, centre) == 30);
  const ArapCells r1 = build_r_ring_cells(grid, positive, 1, {}, {});
  CHECK(cell_size(r1, centre) == 6);
  const ArapCells r3 = build_r_ring_cells(grid, positive, 3, {}, {});
  CHECK(cell_size(r3, centre) > cell_size(r2, centre));
  // Per-vertex radii: each vertex's cell is the one its own r gives.
  std::vector<int> radius(static_cast<std::size_t>(grid.num_vertices()), 1);
  radius[static_cast<std::size_t>(centre)] = 3;
  const ArapCells mixed = build_r_ring_cells(grid, positive, 2, radius, {});
  CHECK(cell_size(mixed, centre) == cell_size(r3, centre));
  CHECK(cell_size(mixed, centre + 1) == cell_size(r1, centre + 1));
  // Every edge of a cell keeps its own weight (here 1) times the cell's stiffness.
  std::vector<double> stiffness(static_cast<std::size_t>(grid.num_vertices()), 1.0);
  stiffness[static_cast<std::size_t>(centre)] = 2.5;
  const ArapCells k = build_r_ring_cells(grid, positive, 2, {}, stiffness);
  for (int e = k.cell_begin[static_cast<std::size_t>(centre)]; e < k.cell_begin[static_cast<std::size_t>(centre) + 1]; ++e)
    CHECK(k.edges[static_cast<std::size_t>(e)].w == 2.5);
}

TEST_CASE("r-ring: rigid motions are free and the energy never increases, for r = 2, 3 and painted r") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const Constraints rigid = rigid_scene(bar, R, t);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  std::vector<int> painted_radius(static_cast<std::size_t>(bar.num_vertices()), 1);
  for (int v = 0; v < bar.num_vertices(); ++v)
    if (bar.V(v, 0) > 4.0) painted_radius[static_cast<std::size_t>(v)] = 3;
  for (int variant = 0; variant < 3; ++variant) {
    SolverSettings settings = ring(variant == 1 ? 3 : 2);
    if (variant == 2) settings.vertex_ring_radius = painted_radius;
    CAPTURE(variant);
    SolveOptions options;
    options.max_iterations = 1500;
    options.relative_tolerance = 0.0;
    const SolveResult result = deform(bar, rigid, settings, options);
    CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
    CHECK(result.energy <= 1e-12 * diagonal * diagonal);

    const Mesh cactus = make_cactus();
    SolveOptions bend;
    bend.max_iterations = 40;
    bend.relative_tolerance = 0.0;
    SolverSettings cactus_settings = settings;
    cactus_settings.vertex_ring_radius.clear();
    const SolveResult c = deform(cactus, make_benchmark_scenario(cactus).constraints, cactus_settings, bend);
    CHECK(c.energy < 0.5 * c.initial_energy);
    check_monotone(c);
    check_monotone(deform(bar, bend_bar(bar), settings, bend));
  }
}

TEST_CASE("r-ring: a larger r bends the bar more evenly (lower peak curvature), r = 1…4") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  SolveOptions options;
  options.max_iterations = 3000;
  options.relative_tolerance = 1e-9;
  options.anderson_history = 5;
  std::vector<double> peak, middle;
  for (int r = 1; r <= 4; ++r) {
    const SolveResult result = deform(bar, c, ring(r), options);
    REQUIRE(result.status == SolveStatus::converged);
    const auto line = bar_centerline(bar, result.positions);
    double worst = 0.0;
    for (std::size_t k = 1; k + 1 < line.size(); ++k) worst = std::max(worst, centerline_curvature(line, k));
    peak.push_back(worst);
    middle.push_back(centerline_curvature(line, line.size() / 2));
    MESSAGE("r = " << r << ": peak centreline curvature " << worst << ", at the middle " << middle.back());
  }
  // This scene clamps both ends, so ARAP's bend concentrates next to them (peak 0.76 at r = 1
  // against ~0 in the middle). A stiffer material spreads it along the bar: the peak falls
  // steadily (measured 0.76, 0.57, 0.37, 0.21) while the nearly straight middle takes a
  // little more of it, so "smaller curvature in the middle" does not hold here.
  for (std::size_t k = 1; k < peak.size(); ++k) CHECK(peak[k] < 0.85 * peak[k - 1]);
  CHECK(peak.back() < 0.4 * peak.front());
}

TEST_CASE("r-ring rejects bad radii by field") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  SolverSettings settings = ring(0);
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("ring_radius must be in [1, 32], got 0"), InvalidInputError);
  settings = ring(2);
  settings.vertex_ring_radius.assign(3, 2);
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_ring_radius has 3 values"), InvalidInputError);
  settings.vertex_ring_radius.assign(static_cast<std::size_t>(bar.num_vertices()), 2);
  settings.vertex_ring_radius[7] = -1;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_ring_radius[7]"), InvalidInputError);
  settings.vertex_ring_radius[7] = kMaxRingRadius + 1;
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("vertex_ring_radius[7] must be in [1, 32], got 33"),
                       InvalidInputError);
  settings.vertex_ring_radius.clear();
  settings.ring_radius = 1000000;  // a mistyped radius: refused before any cell is built
  CHECK_THROWS_WITH_AS(ArapSolver(bar, settings), doctest::Contains("ring_radius must be in [1, 32], got 1000000"),
                       InvalidInputError);
  // A radius covering the whole mesh is fine on a small mesh: each cell = every edge of
  // non-zero weight (the bar's diagonals have none: right angles).
  settings.ring_radius = kMaxRingRadius;
  const ArapSolver big(bar, settings);
  const EdgeWeights w = cotan_edge_weights(bar.V, bar.F, WeightPolicy::clamped);
  const auto weighted = std::count_if(w.w.begin(), w.w.end(), [](double x) { return x != 0.0; });
  CHECK(big.report().cell_edges == static_cast<long long>(bar.num_vertices()) * weighted);
}
