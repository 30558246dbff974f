#include <doctest/doctest.h>

#include "geometry/mesh_io.h"
#include "solver/arap_solver.h"
#include "solver/benchmark_scenario.h"
#include "test_support.h"

using namespace arapedit;

namespace {
double max_edge_strain(const Mesh& mesh, const Eigen::MatrixX3d& deformed) {
  double worst = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      const double rest = (mesh.V.row(a) - mesh.V.row(b)).norm();
      if (rest == 0.0) continue;
      worst = std::max(worst, std::abs((deformed.row(a) - deformed.row(b)).norm() / rest - 1.0));
    }
  return worst;
}
}  // namespace

TEST_CASE("clamped weights keep the armadillo's edges near their length where raw weights stretch them" *
          doctest::test_suite("long_single_solve")) {
  auto path = test::shared_mesh("armadillo.obj");
  if (!path) return;
  const Mesh mesh = read_mesh(*path);
  const BenchmarkScenario s = make_benchmark_scenario(mesh);
  SolveOptions options;
  options.max_iterations = 100;
  options.relative_tolerance = 1e-4;

  SolverSettings clamped;
  PrecomputeReport clamped_report;
  const SolveResult with_clamped = deform(mesh, s.constraints, clamped, options, &clamped_report);
  SolverSettings raw;
  raw.weights = WeightPolicy::raw;
  const SolveResult with_raw = deform(mesh, s.constraints, raw, options);

  const double strain_clamped = max_edge_strain(mesh, with_clamped.positions);
  const double strain_raw = max_edge_strain(mesh, with_raw.positions);
  MESSAGE("armadillo: " << clamped_report.clamped_weights << " of " << clamped_report.num_edges
                        << " edges clamped; max edge strain clamped " << strain_clamped << ", raw " << strain_raw);
  CHECK(clamped_report.clamped_weights == 6127);
  CHECK(clamped_report.num_edges == 129723);
  CHECK(strain_clamped < 1.0);
  CHECK(strain_raw > 1.0);
}
