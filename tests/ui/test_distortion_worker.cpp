// The distortion view's worker thread: same values as the solver's own vertex_distortion,
// zero at rest, rebuilt cells on a new structure key, errors reported instead of thrown.
#include <doctest/doctest.h>

#include <chrono>
#include <memory>
#include <optional>

#include "solver/arap_solver.h"
#include "test_support.h"
#include "ui/distortion_worker.h"

using namespace arapedit;
using namespace std::chrono_literals;

namespace {

/// The bar with its far half sheared sideways: distortion where the shear happens.
Eigen::MatrixX3d sheared(const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d X = V;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if (X(i, 0) > 2.0) X(i, 1) += 0.5 * (X(i, 0) - 2.0);
  return X;
}

}  // namespace

TEST_CASE("the worker's distortion equals ArapSolver::vertex_distortion and is zero at rest") {
  auto bar = std::make_shared<const Mesh>(test::make_box(8, 2, 2, 4.0, 0.5, 0.5));
  SolverSettings settings;
  ui::DistortionWorker worker;
  CHECK_FALSE(worker.take());

  worker.post(bar, settings, 1, bar->V, 11);
  REQUIRE(worker.wait_idle(30s));
  std::optional<ui::DistortionResult> result = worker.take();
  REQUIRE(result);
  CHECK(result->error.empty());
  CHECK(result->tag == 11);
  REQUIRE(result->values.size() == bar->V.rows());
  CHECK(result->values.cwiseAbs().maxCoeff() < 1e-12);

  const Eigen::MatrixX3d X = sheared(bar->V);
  worker.post(bar, settings, 1, X, 12);
  REQUIRE(worker.wait_idle(30s));
  result = worker.take();
  REQUIRE(result);
  CHECK(result->tag == 12);
  const ArapSolver direct(*bar, settings);
  const Eigen::VectorXd expected = direct.vertex_distortion(X);
  CHECK((result->values - expected).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(result->values.maxCoeff() > 1e-3);
  CHECK_FALSE(worker.take());  // taken once

  SUBCASE("a new structure key uses the new settings") {
    SolverSettings rims = settings;
    rims.energy = EnergyVariant::spokes_rims;
    worker.post(bar, rims, 2, X, 13);
    REQUIRE(worker.wait_idle(30s));
    result = worker.take();
    REQUIRE(result);
    const Eigen::VectorXd rims_expected = ArapSolver(*bar, rims).vertex_distortion(X);
    CHECK((result->values - rims_expected).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((rims_expected - expected).cwiseAbs().maxCoeff() > 1e-6);  // the variant matters
  }
  SUBCASE("a wrong row count is an error message, and the worker keeps working") {
    worker.post(bar, settings, 1, Eigen::MatrixX3d::Zero(3, 3), 14);
    REQUIRE(worker.wait_idle(30s));
    result = worker.take();
    REQUIRE(result);
    CHECK(result->tag == 14);
    CHECK(result->values.size() == 0);
    CHECK(result->error.starts_with("distortion view: "));
    worker.post(bar, settings, 1, X, 15);
    REQUIRE(worker.wait_idle(30s));
    result = worker.take();
    REQUIRE(result);
    CHECK(result->error.empty());
    CHECK(result->tag == 15);
  }
}
