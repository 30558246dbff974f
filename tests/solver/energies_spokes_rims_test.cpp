// Spokes-and-rims (Chao et al. 2010): the cells hold every edge of every incident triangle with
// half that triangle's cotangent; rigid poses cost nothing; the energy never increases; its
// value under a uniform scaling is the closed form 6 (s−1)² · area.
#include <doctest/doctest.h>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "solver/benchmark_scenario.h"
#include "solver/cotan_weights.h"
#include "solver/energies/spokes_rims_cells.h"
#include "solver/energies/sr_arap_local_step.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

// The weight of edge (a, b) in `cell` (0 when absent), whichever way it is stored.
double cell_weight(const ArapCells& cells, int cell, int a, int b) {
  double w = 0.0;
  for (int k = cells.cell_begin[static_cast<std::size_t>(cell)]; k < cells.cell_begin[static_cast<std::size_t>(cell) + 1]; ++k) {
    const CellEdge& e = cells.edges[static_cast<std::size_t>(k)];
    if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) w += e.w;
  }
  return w;
}

}  // namespace

TEST_CASE("spokes-rims cells: each triangle's three edges, weighted ½cot of the opposite angle, in each corner's cell") {
  // Two triangles sharing edge 0–2: a right isosceles one and an obtuse one.
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0,  1, 0, 0,  1, 1, 0,  -1, 0.2, 0;  // (0,1,2) right-angled at 1; (0,2,3) obtuse at 0
  m.F.resize(2, 3);
  m.F << 0, 1, 2,  0, 2, 3;
  const TriangleCotangents tc = triangle_cotangents(m.V, m.F);
  const double c012 = tc.cot(0, 1);  // angle at 1, opposite edge 0–2: 90° → 0
  const double c023 = tc.cot(1, 2);  // angle at 3, opposite edge 0–2
  const double c_at0_t1 = tc.cot(1, 0);  // angle at 0 in triangle 1, opposite 2–3 (obtuse: < 0)
  REQUIRE(c_at0_t1 < 0.0);

  const ArapCells raw = build_spokes_rims_cells(m, WeightPolicy::raw, {});
  // Vertex 0 is in both triangles: the shared spoke 0–2 carries both halves.
  CHECK(cell_weight(raw, 0, 0, 2) == doctest::Approx(0.5 * (c012 + c023)));
  CHECK(cell_weight(raw, 0, 0, 1) == doctest::Approx(0.5 * tc.cot(0, 2)));  // angle at 2 in triangle 0
  CHECK(cell_weight(raw, 0, 1, 2) == doctest::Approx(0.5 * tc.cot(0, 0)));  // rim, angle at 0
  CHECK(cell_weight(raw, 0, 2, 3) == doctest::Approx(0.5 * c_at0_t1));      // rim, negative, kept raw
  // Vertex 1 is only in triangle 0: its cell has exactly that triangle's three edges.
  CHECK(raw.cell_begin[2] - raw.cell_begin[1] == (c012 == 0.0 ? 2 : 3));  // zero weights are dropped
  CHECK(cell_weight(raw, 1, 2, 3) == 0.0);
  // Clamped: the obtuse corner's cotangent becomes 0, nothing else changes.
  int clamped = 0;
  const ArapCells cl = build_spokes_rims_cells(m, WeightPolicy::clamped, {}, &clamped);
  CHECK(clamped == 1);
  CHECK(cell_weight(cl, 0, 2, 3) == 0.0);
  CHECK(cell_weight(cl, 0, 0, 2) == doctest::Approx(0.5 * (c012 + c023)));
  // Stiffness scales a vertex's whole cell.
  const ArapCells k = build_spokes_rims_cells(m, WeightPolicy::raw, {3.0, 1.0, 1.0, 1.0});
  CHECK(cell_weight(k, 0, 0, 2) == doctest::Approx(3.0 * 0.5 * (c012 + c023)));
  CHECK(cell_weight(k, 2, 0, 2) == doctest::Approx(0.5 * (c012 + c023)));
}

TEST_CASE("spokes-rims energy of a uniform scaling is 6 (s−1)² × area (spokes: 4 (s−1)² × area)") {
  // Per triangle Σ_k ½cot_k ‖e_k‖² = 2·area, counted in its three corners' cells; the bar's
  // triangles are right isosceles, so no weight is clamped and the identities are exact.
  const Mesh bar = make_bar({10, 2, 2, 5.0, 1.0, 1.0});
  const double area = total_surface_area(bar);
  const double s = 1.3;
  const Eigen::MatrixX3d scaled = s * bar.V;
  for (WeightPolicy policy : {WeightPolicy::clamped, WeightPolicy::raw}) {
    SolverSettings settings = settings_for(EnergyVariant::spokes_rims);
    settings.weights = policy;
    const ArapSolver rims(bar, settings);
    CHECK(rims.report().clamped_weights == 0);
    CHECK(rims.energy(scaled) == doctest::Approx(6.0 * (s - 1) * (s - 1) * area).epsilon(1e-12));
    settings.energy = EnergyVariant::spokes;
    const ArapSolver spokes(bar, settings);
    CHECK(spokes.energy(scaled) == doctest::Approx(4.0 * (s - 1) * (s - 1) * area).epsilon(1e-12));
  }
}

TEST_CASE("spokes-rims: a rigid motion of the constraints gives the rigid pose with zero energy") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const Constraints c = rigid_scene(bar, R, t);
  SolveOptions options;
  options.max_iterations = 1500;
  options.relative_tolerance = 0.0;
  const SolveResult result = deform(bar, c, settings_for(EnergyVariant::spokes_rims), options);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  MESSAGE("spokes-rims rigid: " << result.iterations << " iterations, energy " << result.energy);
  CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
  CHECK(result.energy <= 1e-12 * diagonal * diagonal);
  CHECK(ArapSolver(bar, settings_for(EnergyVariant::spokes_rims)).energy(expected) <= 1e-12 * diagonal * diagonal);
}

TEST_CASE("spokes-rims: the energy never increases (bar, cactus; clamped and raw; with Anderson)") {
  const Mesh bar = make_bar({});
  const Mesh cactus = make_cactus();
  for (const Mesh* mesh : {&bar, &cactus})
    for (WeightPolicy policy : {WeightPolicy::clamped, WeightPolicy::raw})
      for (int anderson : {0, 5}) {
        CAPTURE(mesh->num_vertices());
        CAPTURE(to_string(policy));
        CAPTURE(anderson);
        const Constraints c = mesh == &bar ? bend_bar(bar) : make_benchmark_scenario(cactus).constraints;
        SolverSettings settings = settings_for(EnergyVariant::spokes_rims);
        settings.weights = policy;
        SolveOptions options;
        options.max_iterations = 60;
        options.relative_tolerance = 0.0;
        options.anderson_history = anderson;
        // Raw weights: the cactus has obtuse angles, yet every triangle's term is ≥ 0, so the
        // matrix stays positive definite and the factorization succeeds.
        const SolveResult result = deform(*mesh, c, settings, options);
        REQUIRE(result.positions.allFinite());
        for (std::size_t k = 0; k < c.indices.size(); ++k)
          CHECK(result.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
        CHECK(result.energy < 0.5 * result.initial_energy);
        check_monotone(result);
      }
}

TEST_CASE("spokes-rims: the degenerate-triangle guard keeps raw weights positive semi-definite") {
  Mesh grid = make_plane_grid(8, 8, 1.0, 1.0);
  grid.V.row(20) = grid.V.row(21);               // zero-area triangles
  grid.V(30, 1) = grid.V(38, 1) - 1e-10;         // needles with bounded cotangents
  SolverSettings settings = settings_for(EnergyVariant::spokes_rims);
  settings.weights = WeightPolicy::raw;
  Constraints c;
  c.indices = {0, 7, 56, 63};
  c.targets = Eigen::MatrixX3d(4, 3);
  c.targets << grid.V.row(0), grid.V.row(7), grid.V.row(56) + Eigen::RowVector3d(0, 0, 0.3),
      grid.V.row(63) + Eigen::RowVector3d(0, 0, 0.3);
  const SolveResult result = deform(grid, c, settings);
  CHECK(result.positions.allFinite());
  CHECK(result.energy >= 0.0);
  check_monotone(result);
}
