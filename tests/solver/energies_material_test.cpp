// The material-based energy: cells take linear maps T with penalty λ‖TᵀT − I‖² (relative to the
// cell's rest energy). The per-cell Newton minimiser finds known optima; rigid poses cost
// nothing; the energy is monotone; λ = 1e8 reproduces ARAP; a small λ lets the bar stretch.
#include <doctest/doctest.h>

#include <random>

#include "solver_test_helpers.h"
#include "geometry/errors.h"
#include "solver/benchmark_scenario.h"
#include "solver/energies/material_local_step.h"
#include "solver/rotation_fit.h"
#include "test_support.h"

using namespace arapedit;
using namespace arapedit::test;

namespace {

SolverSettings material(double lambda) {
  SolverSettings s = settings_for(EnergyVariant::material);
  s.material_lambda = lambda;
  return s;
}

// A random cell: rest edges e_k (nearly planar, like a one-ring) and deformed edges F e_k + noise.
struct RandomCell {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), S = Eigen::Matrix3d::Zero();
  double deformed_sq = 0.0;
};
RandomCell random_cell(std::mt19937& rng, const Eigen::Matrix3d& F, double noise) {
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomCell c;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d e(normal(rng), normal(rng), 0.2 * normal(rng));
    const Eigen::Vector3d d = F * e + noise * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    c.A += e * e.transpose();
    c.S += e * d.transpose();
    c.deformed_sq += d.squaredNorm();
  }
  return c;
}

}  // namespace

TEST_CASE("material cell: Newton reaches a stationary point below its start, and known optima") {
  std::mt19937 rng(7);
  for (double mu_relative : {1e-3, 1e-1, 1.0, 10.0, 1e4, 1e8}) {
    for (int trial = 0; trial < 4; ++trial) {
      CAPTURE(mu_relative);
      const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3 + trial, Eigen::Vector3d(1, trial, 2).normalized()).toRotationMatrix();
      const Eigen::Matrix3d F = R * (Eigen::Matrix3d::Identity() + 0.15 * Eigen::Matrix3d::Random());
      const RandomCell c = random_cell(rng, F, 0.02);
      const double mu = mu_relative * c.A.trace();
      Eigen::Matrix3d T = fit_rotation(c.S);
      const double start = material_objective(c.A, c.S, c.deformed_sq, mu, T);
      const double f = minimise_material_cell(c.A, c.S, c.deformed_sq, mu, T);
      CHECK(f <= start);
      CHECK(f == doctest::Approx(material_objective(c.A, c.S, c.deformed_sq, mu, T)).epsilon(1e-12));
      // Gradient 2TA − 2Sᵀ + 4μT(TᵀT − I) vanishes, relative to its parts.
      const Eigen::Matrix3d strain = T.transpose() * T - Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d G = 2.0 * T * c.A - 2.0 * c.S.transpose() + 4.0 * mu * T * strain;
      const double parts = (2.0 * T * c.A).norm() + (2.0 * c.S).norm() + (4.0 * mu * T * strain).norm();
      CHECK(G.norm() <= 1e-6 * parts);  // stiff directions: f is converged to rounding first
      // Nothing nearby is lower.
      for (int k = 0; k < 9; ++k) {
        Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
        D(k % 3, k / 3) = 1e-4;
        CHECK(material_objective(c.A, c.S, c.deformed_sq, mu, T + D) >= f - 1e-12 * std::abs(f));
        CHECK(material_objective(c.A, c.S, c.deformed_sq, mu, T - D) >= f - 1e-12 * std::abs(f));
      }
    }
  }
  // Exact data, tiny penalty: T is the affine map itself. Exact rotation: T = R, f = 0.
  const Eigen::Matrix3d stretch = Eigen::Vector3d(1.4, 0.8, 1.1).asDiagonal();
  RandomCell c = random_cell(rng, stretch, 0.0);
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  minimise_material_cell(c.A, c.S, c.deformed_sq, 1e-12 * c.A.trace(), T);
  CHECK((T - stretch).norm() <= 1e-6);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  c = random_cell(rng, R, 0.0);
  T = fit_rotation(c.S);
  CHECK(minimise_material_cell(c.A, c.S, c.deformed_sq, 10.0 * c.A.trace(), T) <= 1e-12 * c.deformed_sq);
  CHECK((T - R).norm() <= 1e-9);
}

TEST_CASE("material: a rigid motion of the constraints gives the rigid pose with zero energy") {
  const Mesh bar = make_bar({20, 3, 3, 10.0, 1.0, 1.0});
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const Constraints c = rigid_scene(bar, R, t);
  const Eigen::MatrixX3d expected = (bar.V * R.transpose()).rowwise() + t.transpose();
  const double diagonal = bounding_box(bar.V).diagonal();
  for (double lambda : {0.1, 10.0}) {
    CAPTURE(lambda);
    SolveOptions options;
    options.max_iterations = 1500;
    options.relative_tolerance = 0.0;
    options.anderson_history = 5;
    const SolveResult result = deform(bar, c, material(lambda), options);
    MESSAGE("material λ = " << lambda << " rigid: " << result.iterations << " iterations, energy " << result.energy);
    CHECK((result.positions - expected).rowwise().norm().maxCoeff() <= 1e-6 * diagonal);
    CHECK(result.energy <= 1e-12 * diagonal * diagonal);
    CHECK(ArapSolver(bar, material(lambda)).energy(expected) <= 1e-12 * diagonal * diagonal);
  }
}

TEST_CASE("material: the energy, penalty included, never increases (bar, cactus; λ from 0.01 to 1e8; Anderson)") {
  const Mesh bar = make_bar({});
  const Mesh cactus = make_cactus();
  for (const Mesh* mesh : {&bar, &cactus})
    for (double lambda : {0.01, 1.0, 1e8})
      for (int anderson : {0, 5}) {
        CAPTURE(mesh->num_vertices());
        CAPTURE(lambda);
        CAPTURE(anderson);
        const Constraints c = mesh == &bar ? bend_bar(bar) : make_benchmark_scenario(cactus).constraints;
        SolveOptions options;
        options.max_iterations = 40;
        options.relative_tolerance = 0.0;
        options.anderson_history = anderson;
        ArapSolver solver(*mesh, material(lambda));
        solver.set_constrained_vertices(c.indices);
        const SolveResult result = solver.solve(c.targets, nullptr, options);
        REQUIRE(result.positions.allFinite());
        for (std::size_t k = 0; k < c.indices.size(); ++k)
          CHECK(result.positions.row(c.indices[k]) == c.targets.row(static_cast<Eigen::Index>(k)));
        CHECK(result.energy < 0.5 * result.initial_energy);
        check_monotone(result);
        // energy() minimises each T afresh (from the rotation and from the least-squares map,
        // not from the solve's warm T). f is not convex in T; at λ ≥ 1 both land on the same
        // minimum. At λ = 0.01 the penalty barely holds a surface cell's normal direction and
        // cells have several minima: measured 0.187 (energy()) against 0.223 (the solve's T)
        // on the cactus, so there only the order of magnitude is checked.
        const double fresh = solver.energy(result.positions);
        if (lambda >= 1.0)
          CHECK(fresh == doctest::Approx(result.energy).epsilon(1e-6));
        else
          CHECK(fresh == doctest::Approx(result.energy).epsilon(0.5));
      }
}

TEST_CASE("material at λ = 1e8 and at its largest λ reproduces ARAP; a larger λ is refused") {
  const Mesh bar = make_bar({});
  const Constraints c = bend_bar(bar);
  SolveOptions options;
  options.max_iterations = 3000;
  options.relative_tolerance = 1e-10;
  options.anderson_history = 5;
  const SolveResult arap = deform(bar, c, settings_for(EnergyVariant::spokes), options);
  const double diagonal = bounding_box(bar.V).diagonal();
  for (const double lambda : {1e8, kMaxMaterialLambda}) {
    CAPTURE(lambda);
    const SolveResult stiff = deform(bar, c, material(lambda), options);
    const double deviation = (arap.positions - stiff.positions).rowwise().norm().maxCoeff();
    MESSAGE("λ = " << lambda << ": max deviation from ARAP " << deviation << " (diagonal " << diagonal
                   << "), energies " << stiff.energy << " vs " << arap.energy);
    CHECK(deviation <= 1e-5 * diagonal);
    CHECK(stiff.energy == doctest::Approx(arap.energy).epsilon(1e-6));
  }
  // From ~1e24 the penalty swamped the cells' energies in double precision: the solve ended,
  // "converged", at poses with edges stretched by 100% (λ = 1e40 on the bar).
  CHECK_THROWS_WITH_AS(ArapSolver(bar, material(1e40)),
                       doctest::Contains("material_lambda must be in (0, 1e+12], got 1e+40"), InvalidInputError);
}

TEST_CASE("material at small λ lets the bar stretch toward a point handle") {
  // Left end fixed; the centre vertex of the right end cap pulled 3 along the bar. ARAP keeps
  // its cells rigid, so the pull stays partly local (a spike at the handle); a small λ lets
  // every cell stretch, so the whole cap follows and the middle of the bar lengthens.
  const Mesh bar = make_bar({});
  const auto left = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() < 1e-9; });
  const auto cap = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() > 10.0 - 1e-9; });
  int tip = -1;
  for (int v : cap)
    if (std::abs(bar.V(v, 1) - 0.5) < 1e-9 && std::abs(bar.V(v, 2) - 0.5) < 1e-9) tip = v;
  REQUIRE(tip >= 0);
  const Constraints c = concat(rigid_constraints(bar, left, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                               rigid_constraints(bar, {tip}, Eigen::Matrix3d::Identity(), Eigen::Vector3d(3, 0, 0)));
  SolveOptions options;
  options.max_iterations = 3000;
  options.relative_tolerance = 1e-9;
  options.anderson_history = 5;
  auto measure = [&](const SolveResult& r, double& cap_shift, double& middle_spacing) {
    cap_shift = 0.0;
    for (int v : cap)
      if (v != tip) cap_shift += (r.positions(v, 0) - 10.0) / static_cast<double>(cap.size() - 1);
    const auto line = bar_centerline(bar, r.positions);
    middle_spacing = (line[line.size() / 2 + 1] - line[line.size() / 2]).norm();  // 0.25 at rest
  };
  double arap_shift, arap_spacing, soft_shift, soft_spacing;
  const SolveResult arap = deform(bar, c, settings_for(EnergyVariant::spokes), options);
  const SolveResult soft = deform(bar, c, material(0.01), options);
  measure(arap, arap_shift, arap_spacing);
  measure(soft, soft_shift, soft_spacing);
  MESSAGE("cap follows the handle by " << arap_shift << " (ARAP) vs " << soft_shift << " (λ = 0.01) of 3; middle spacing "
                                       << arap_spacing << " vs " << soft_spacing << " (rest 0.25); energy "
                                       << arap.energy << " vs " << soft.energy);
  CHECK(soft_shift > arap_shift + 0.3);     // measured 2.45 vs 2.86
  CHECK(soft_spacing > arap_spacing + 0.01);  // measured 0.310 vs 0.322
  CHECK(soft.energy < 0.2 * arap.energy);
}

TEST_CASE("material rejects λ ≤ 0 or non-finite") {
  const Mesh bar = make_bar({4, 2, 2, 4.0, 1.0, 1.0});
  CHECK_THROWS_WITH_AS(ArapSolver(bar, material(0.0)), doctest::Contains("material_lambda"), InvalidInputError);
  CHECK_THROWS_WITH_AS(ArapSolver(bar, material(-2.0)), doctest::Contains("material_lambda"), InvalidInputError);
  CHECK_THROWS_WITH_AS(ArapSolver(bar, material(std::numeric_limits<double>::infinity())),
                       doctest::Contains("material_lambda"), InvalidInputError);
}
