// The robust colour range of a scalar field: one outlier does not set the scale.
#include <doctest/doctest.h>

#include <cmath>

#include "render/scalar_range.h"

using arapedit::robust_upper;

TEST_CASE("robust_upper ignores a single outlier, non-finite values, and keeps a floor") {
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);  // 0, 0.01, …, 1
  v[50] = 1e6;                                                    // one extreme vertex
  const double hi = robust_upper(v, 0.98);
  CHECK(hi < 1.01);
  CHECK(hi > 0.95);
  CHECK(robust_upper(v, 1.0) == doctest::Approx(1e6));
  v[10] = NAN;
  v[11] = INFINITY;
  CHECK(std::isfinite(robust_upper(v, 1.0)));
  CHECK(robust_upper(Eigen::VectorXd::Zero(5), 0.98, 1e-3) == doctest::Approx(1e-3));
  CHECK(robust_upper(Eigen::VectorXd(), 0.98, 2.0) == doctest::Approx(2.0));
  CHECK(robust_upper(Eigen::VectorXd::Constant(3, NAN), 0.5, 0.25) == doctest::Approx(0.25));
}
