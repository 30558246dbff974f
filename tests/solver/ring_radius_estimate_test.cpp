// The r-ring radius estimate: one r on a uniform bar, twice the r on its subdivision, a larger
// r where a mesh is finer, the clamp to [1, max_radius], argument checks naming the argument,
// and what it is for: the bar and its subdivision bend alike with estimated r (not with one r).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "geometry/errors.h"
#include "geometry/procedural_shapes.h"
#include "solver/arap_solver.h"
#include "solver/cotan_weights.h"
#include "solver/energies/r_ring_cells.h"
#include "solver/energies/ring_radius_estimate.h"
#include "solver_test_helpers.h"

using namespace arapedit;

namespace {

// The default bar: 0.25 cells, so every triangle has legs 0.25 and hypotenuse 0.25·√2.
const double kBarEdge = (0.5 + 0.25 * std::sqrt(2.0)) / 3.0;
const double kBarDiagonal = std::sqrt(102.0);  // 10 × 1 × 1

std::set<int> distinct(const std::vector<int>& r) { return {r.begin(), r.end()}; }

/// The mean r over the vertices whose rest x lies in [lo, hi].
double mean_r_where(const Mesh& m, const std::vector<int>& r, double lo, double hi) {
  double sum = 0.0;
  int count = 0;
  for (int v = 0; v < m.num_vertices(); ++v)
    if (m.V(v, 0) >= lo && m.V(v, 0) <= hi) {
      sum += r[static_cast<std::size_t>(v)];
      ++count;
    }
  REQUIRE(count > 0);
  return sum / count;
}

/// Peak centreline curvature of the bent bar (bend_bar) under the r-ring energy.
double bent_bar_peak_curvature(const Mesh& bar, int ring_radius, const std::vector<int>& vertex_r) {
  SolverSettings s;
  s.energy = EnergyVariant::r_ring;
  s.ring_radius = ring_radius;
  s.vertex_ring_radius = vertex_r;
  SolveOptions options;
  options.max_iterations = 3000;
  options.relative_tolerance = 1e-9;
  options.anderson_history = 5;
  ArapSolver solver(bar, s);
  const Constraints c = test::bend_bar(bar);
  solver.set_constrained_vertices(c.indices);
  const SolveResult result = solver.solve(c.targets, nullptr, options);
  REQUIRE(result.status == SolveStatus::converged);
  const auto line = test::bar_centerline(bar, result.positions);
  double peak = 0.0;
  for (std::size_t k = 1; k + 1 < line.size(); ++k) peak = std::max(peak, test::centerline_curvature(line, k));
  return peak;
}

std::string message_of(const Mesh& m, double fraction, int max_radius) {
  try {
    estimate_ring_radius(m, fraction, max_radius);
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST_CASE("a uniform bar gets one r everywhere: the ring count nearest the target length") {
  const Mesh bar = make_bar({});
  // Target = 3.2 local edge lengths: r = 3 at every vertex, corners and caps included.
  const RingRadiusEstimate e = estimate_ring_radius(bar, 3.2 * kBarEdge / kBarDiagonal, 16);
  REQUIRE(e.radius.size() == static_cast<std::size_t>(bar.num_vertices()));
  CHECK(e.target_length == doctest::Approx(3.2 * kBarEdge));
  CHECK(distinct(e.radius) == std::set<int>{3});
  // 3.6 edge lengths is nearer 4 rings than 3.
  CHECK(distinct(estimate_ring_radius(bar, 3.6 * kBarEdge / kBarDiagonal, 16).radius) == std::set<int>{4});
  // The estimate feeds the r-ring cells as is.
  const EdgeWeights w = cotan_edge_weights(bar.V, bar.F, WeightPolicy::clamped);
  CHECK_NOTHROW(build_r_ring_cells(bar, w, 2, e.radius, {}));
}

TEST_CASE("a vertex in no triangle, far away, leaves the estimate as it was") {
  const Mesh bar = make_bar({});
  Mesh with_lone = bar;
  with_lone.V.conservativeResize(bar.num_vertices() + 1, 3);
  with_lone.V.row(bar.num_vertices()) = Eigen::RowVector3d(50, 50, 50);
  const double fraction = 3.2 * kBarEdge / kBarDiagonal;
  const RingRadiusEstimate e = estimate_ring_radius(with_lone, fraction, 16);
  CHECK(e.target_length == doctest::Approx(3.2 * kBarEdge));
  const std::vector<int> bar_r(e.radius.begin(), e.radius.end() - 1);
  CHECK(bar_r == estimate_ring_radius(bar, fraction, 16).radius);
}

TEST_CASE("the subdivided bar (half the edge length) gets twice the r for the same fraction") {
  const Mesh bar = make_bar({});
  const Mesh fine = subdivide_midpoint(bar);
  const double fraction = 3.2 * kBarEdge / kBarDiagonal;
  const std::vector<int> coarse_r = estimate_ring_radius(bar, fraction, 16).radius;
  const std::vector<int> fine_r = estimate_ring_radius(fine, fraction, 16).radius;
  CHECK(distinct(coarse_r) == std::set<int>{3});
  CHECK(distinct(fine_r) == std::set<int>{6});  // 6.4 edge lengths of the finer mesh
}

TEST_CASE("on a grid refined in one half the finer half gets proportionally larger r") {
  // 41 × 11 vertices; columns 0.1 apart for x ≤ 2, then 0.05 apart up to x = 3: the right
  // third's triangles are 0.05 × 0.1 (mean edge 0.0873) against 0.1 × 0.1 (mean edge 0.1138).
  Mesh grid = make_plane_grid(41, 11, 1.0, 1.0);
  for (int v = 0; v < grid.num_vertices(); ++v) {
    const double column = std::round(grid.V(v, 0) * 40.0);
    grid.V(v, 0) = column <= 20 ? 0.1 * column : 2.0 + 0.05 * (column - 20);
  }
  const double coarse_h = (0.2 + 0.1 * std::sqrt(2.0)) / 3.0, fine_h = (0.15 + 0.1 * std::sqrt(1.25)) / 3.0;
  const double diagonal = std::sqrt(3.0 * 3.0 + 1.0);
  const double target = 5.2 * coarse_h;  // 5 rings on the coarse side, 6.8 → 7 on the fine side
  const std::vector<int> r = estimate_ring_radius(grid, target / diagonal, 16).radius;
  const double coarse = mean_r_where(grid, r, 0.0, 1.2), fine = mean_r_where(grid, r, 2.6, 3.0);
  CHECK(coarse == doctest::Approx(5.0));
  CHECK(fine == doctest::Approx(std::round(target / fine_h)));
  CHECK(fine / coarse == doctest::Approx(coarse_h / fine_h).epsilon(0.1));
}

TEST_CASE("r is clamped to [1, max_radius]") {
  const Mesh bar = make_bar({});
  CHECK(distinct(estimate_ring_radius(bar, 1.0, 5).radius) == std::set<int>{5});
  CHECK(distinct(estimate_ring_radius(bar, 1e-6, 5).radius) == std::set<int>{1});
  CHECK(distinct(estimate_ring_radius(bar, 1.0, 1).radius) == std::set<int>{1});
  // A vertex in no triangle has no cell to size: r = 1.
  Mesh extra = bar;
  extra.V.conservativeResize(bar.num_vertices() + 1, 3);
  extra.V.row(bar.num_vertices()) = Eigen::RowVector3d(20.0, 0.0, 0.0);
  const std::vector<int> r = estimate_ring_radius(extra, 0.1, 8).radius;
  CHECK(r.back() == 1);
  CHECK(*std::max_element(r.begin(), r.end()) > 1);
}

TEST_CASE("bad arguments throw InvalidInputError naming the argument") {
  const Mesh bar = make_bar({});
  for (double f : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()})
    CHECK(message_of(bar, f, 8).find("fraction") != std::string::npos);
  for (int m : {0, -3, kMaxEstimatedRingRadius + 1}) CHECK(message_of(bar, 0.1, m).find("max_radius") != std::string::npos);
  CHECK(message_of(Mesh{}, 0.1, 8).find("no vertices") != std::string::npos);
  Mesh nan = bar;
  nan.V(7, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK(message_of(nan, 0.1, 8).find("vertex 7") != std::string::npos);
  Mesh bad_face = bar;
  bad_face.F(3, 2) = bar.num_vertices();
  CHECK(message_of(bad_face, 0.1, 8).find("face 3") != std::string::npos);
  Mesh point = bar;
  point.V.setZero();
  CHECK(message_of(point, 0.1, 8).find("no extent") != std::string::npos);
}

TEST_CASE("with estimated r the bar and its subdivision bend alike; with one r the finer bar is softer") {
  const Mesh bar = make_bar({});
  const Mesh fine = subdivide_midpoint(bar);
  const double fraction = 2.0 * kBarEdge / kBarDiagonal;  // r = 2 on the bar, 4 on its subdivision
  const std::vector<int> fine_r = estimate_ring_radius(fine, fraction, 16).radius;
  REQUIRE(distinct(fine_r) == std::set<int>{4});
  const double coarse = bent_bar_peak_curvature(bar, 2, {});
  const double fine_same_r = bent_bar_peak_curvature(fine, 2, {});
  const double fine_estimated = bent_bar_peak_curvature(fine, 2, fine_r);
  MESSAGE("peak centreline curvature: bar r = 2 " << coarse << "; subdivided bar r = 2 " << fine_same_r
          << ", estimated r = 4 " << fine_estimated);
  // Measured 0.598 / 1.204 / 0.578: one r doubles the peak on the finer mesh (its cells are
  // half the size), the estimate keeps it within a few percent.
  CHECK(fine_same_r > 1.5 * coarse);
  CHECK(fine_estimated == doctest::Approx(coarse).epsilon(0.1));
}
