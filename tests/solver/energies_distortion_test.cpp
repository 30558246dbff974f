// The distortion view's numbers: per-vertex cell energies add up to the energy under every
// variant, vanish under rigid motion, equal (s−1)² (relative) under a uniform scaling and peak
// where the pose hurts.
#include <doctest/doctest.h>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

TEST_CASE("cell energies add up to the energy and vanish under rigid motion, for every variant") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.0, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d rigid = (bar.V * R.transpose()).rowwise() + Eigen::RowVector3d(4, 5, 6);
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    ArapSolver solver(bar, settings_for(variant));
    solver.set_constrained_vertices(c.indices);
    SolveOptions options;
    options.max_iterations = 20;
    const SolveResult result = solver.solve(c.targets, nullptr, options);
    const Eigen::VectorXd cells = solver.cell_energies(result.positions);
    REQUIRE(cells.size() == bar.num_vertices());
    CHECK(cells.minCoeff() >= 0.0);
    CHECK(cells.sum() == doctest::Approx(solver.energy(result.positions)).epsilon(1e-9));
    CHECK(solver.cell_energies(rigid).cwiseAbs().maxCoeff() <= 1e-12);  // rounding of Σ w‖e‖² ~ 1
    CHECK(solver.vertex_distortion(rigid).cwiseAbs().maxCoeff() <= 1e-12);
    CHECK(solver.vertex_distortion(bar.V).cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("vertex distortion is the relative squared stretch: (s−1)² under a uniform scaling") {
  const Mesh bar = make_bar({10, 2, 2, 5.0, 1.0, 1.0});
  const double s = 1.2;
  for (EnergyVariant variant :
       {EnergyVariant::spokes, EnergyVariant::spokes_rims, EnergyVariant::sr_arap, EnergyVariant::r_ring}) {
    CAPTURE(to_string(variant));
    const Eigen::VectorXd d = ArapSolver(bar, settings_for(variant)).vertex_distortion(s * bar.V);
    CHECK(d.minCoeff() == doctest::Approx((s - 1) * (s - 1)).epsilon(1e-9));
    CHECK(d.maxCoeff() == doctest::Approx((s - 1) * (s - 1)).epsilon(1e-9));
  }
  // The material energy takes the stretch into its maps and pays only the penalty:
  // T = s·I costs λ·‖(s²−1) I‖² = 3λ(s²−1)² per unit rest energy, minimised further by Newton.
  SolverSettings soft = settings_for(EnergyVariant::material);
  soft.material_lambda = 0.01;
  const Eigen::VectorXd d = ArapSolver(bar, soft).vertex_distortion(s * bar.V);
  CHECK(d.maxCoeff() <= 3 * 0.01 * (s * s - 1) * (s * s - 1) * (1 + 1e-9));
  CHECK(d.maxCoeff() < 0.2 * (s - 1) * (s - 1));  // measured 0.005 against 0.04
}

TEST_CASE("vertex distortion is zero where the pose is rigid and positive where it bends") {
  // The left half of the bar is held at rest, the right end turned: cells entirely inside the
  // held half (x < 4.9: their spokes reach 0.25 further) cost nothing; the free half pays.
  const Mesh bar = make_bar({});
  const auto held = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() < 5.0 + 1e-9; });
  const auto right = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() > 10.0 - 1e-9; });
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Constraints c = concat(rigid_constraints(bar, held, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                               rigid_constraints(bar, right, R, Eigen::Vector3d(-1.0, 2.0, 0.0)));
  for (EnergyVariant variant : all_variants()) {
    CAPTURE(to_string(variant));
    SolveOptions options;
    options.max_iterations = 300;
    ArapSolver solver(bar, settings_for(variant));
    solver.set_constrained_vertices(c.indices);
    const SolveResult result = solver.solve(c.targets, nullptr, options);
    const Eigen::VectorXd d = solver.vertex_distortion(result.positions);
    // r-ring cells (r = 2) reach two rings: 0.5 along the bar.
    const double reach = variant == EnergyVariant::r_ring ? 0.5 : 0.25;
    double inside = 0.0, free_part = 0.0, far = 0.0;
    for (int v = 0; v < bar.num_vertices(); ++v) {
      if (bar.V(v, 0) < 5.0 - reach - 1e-9) inside = std::max(inside, d[v]);
      if (bar.V(v, 0) < 2.5) far = std::max(far, d[v]);
      if (bar.V(v, 0) > 5.5 && bar.V(v, 0) < 9.5) free_part = std::max(free_part, d[v]);
    }
    CHECK(free_part > 1e-4);
    if (variant == EnergyVariant::sr_arap) {
      // SR-ARAP's coupling drags the held cells' rotations toward their turned neighbours, so
      // the held half is not free of distortion; it fades with the distance from the free half.
      MESSAGE("sr-arap held-half distortion: " << inside << " next to the free half, " << far << " 2.5 away; free half "
                                               << free_part);
      CHECK(far < 0.1 * inside);
    } else {
      CHECK(inside <= 1e-12);
    }
  }
  ArapSolver solver(bar);
  CHECK_THROWS_WITH_AS((void)solver.vertex_distortion(Eigen::MatrixX3d::Zero(3, 3)), doctest::Contains("positions"),
                       InvalidInputError);
  Eigen::MatrixX3d bad = bar.V;
  bad(0, 0) = std::nan("");
  CHECK_THROWS_AS((void)solver.energy(bad), InvalidInputError);
}
