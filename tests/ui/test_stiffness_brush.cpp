// The painted-rigidity brush: weights (radius, falloff, strength), raising and lowering in log k,
// only visible front vertices, and input checks.
#include <doctest/doctest.h>

#include <cmath>

#include "geometry/errors.h"
#include "test_support.h"
#include "ui/stiffness_brush.h"
#include "ui_test_views.h"

using namespace arapedit;

TEST_CASE("brush weight: full strength inside, smooth falloff to zero at the rim") {
  ui::StiffnessBrush b;
  b.radius = 100;
  b.falloff = 0.5;
  b.strength = 0.8;
  CHECK(ui::stiffness_brush_weight(b, 0) == doctest::Approx(0.8));
  CHECK(ui::stiffness_brush_weight(b, 50) == doctest::Approx(0.8));
  CHECK(ui::stiffness_brush_weight(b, 75) == doctest::Approx(0.4));  // smoothstep's midpoint
  CHECK(ui::stiffness_brush_weight(b, 99.9) < 0.01);
  CHECK(ui::stiffness_brush_weight(b, 100.1) == 0.0);
  b.falloff = 0.0;  // hard edge
  CHECK(ui::stiffness_brush_weight(b, 99.9) == doctest::Approx(0.8));
  b.falloff = 1.0;
  CHECK(ui::stiffness_brush_weight(b, 50) == doctest::Approx(0.4));
}

TEST_CASE("a dab raises k under the brush toward the high limit; Shift lowers it; outside is untouched") {
  const Mesh grid = test::make_grid(21, 21, 2.0, 2.0);  // [0,2]², seen from above
  Eigen::MatrixX3d V = grid.V;
  V.col(0).array() -= 1.0;
  V.col(1).array() -= 1.0;
  const ui::ScreenView view = test::top_ortho_view();  // 400×400 px for [-1,1]²: 200 px per unit
  ui::StiffnessBrush b;
  b.radius = 50;
  b.falloff = 0.0;
  b.strength = 0.5;
  std::vector<double> k;  // empty: unpainted
  const int changed = ui::apply_stiffness_dab(k, V, view, {200, 200}, b, false, nullptr);
  REQUIRE(k.size() == static_cast<std::size_t>(V.rows()));
  // Vertices within 0.25 units of the centre (radius 50 px): a 0.1 spacing gives 21 of them.
  CHECK(changed == 21);
  const int centre = 10 * 21 + 10;
  CHECK(std::abs(V(centre, 0)) < 1e-12);
  CHECK(k[centre] == doctest::Approx(std::sqrt(10.0)));  // half way from log 1 to log 10
  CHECK(k[0] == 1.0);
  ui::apply_stiffness_dab(k, V, view, {200, 200}, b, false, nullptr);
  CHECK(k[centre] == doctest::Approx(std::pow(10.0, 0.75)));
  for (int i = 0; i < 60; ++i) ui::apply_stiffness_dab(k, V, view, {200, 200}, b, false, nullptr);
  CHECK(k[centre] == doctest::Approx(10.0));  // never beyond the limit
  for (int i = 0; i < 60; ++i) ui::apply_stiffness_dab(k, V, view, {200, 200}, b, true, nullptr);
  CHECK(k[centre] == doctest::Approx(0.1));  // Shift paints toward the low limit
  for (double x : k) CHECK(x > 0.0);
  CHECK_FALSE(ui::stiffness_is_uniform(k));

  const Eigen::VectorXd t = ui::stiffness_display_values(k, static_cast<int>(V.rows()), b);
  CHECK(t[centre] == doctest::Approx(0.0));
  CHECK(t[0] == doctest::Approx(0.5));  // k = 1 in the middle of the map
}

TEST_CASE("vertices behind the camera are not painted; bad input throws") {
  Eigen::MatrixX3d V(2, 3);
  V << 0, 0, 0, 0, 0, 10;  // the second is behind the eye at z = 5
  const ui::ScreenView view = test::perspective_view({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  std::vector<double> k;
  ui::StiffnessBrush b;
  b.radius = 1000;
  ui::apply_stiffness_dab(k, V, view, {400, 300}, b, false, nullptr);
  CHECK(k[0] > 1.0);
  CHECK(k[1] == 1.0);
  std::vector<double> wrong(5, 1.0);
  CHECK_THROWS_AS(ui::apply_stiffness_dab(wrong, V, view, {0, 0}, b, false, nullptr), InvalidInputError);
  b.low = 2.0;
  CHECK_THROWS_AS(ui::apply_stiffness_dab(k, V, view, {0, 0}, b, false, nullptr), InvalidInputError);
  CHECK(ui::stiffness_is_uniform({}));
  CHECK(ui::stiffness_is_uniform({1.0, 1.0}));
}
