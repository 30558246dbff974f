// The painting brush: weights (radius, falloff, strength); rigidity raised and lowered in log k;
// the r-ring radius raised toward the brush value and lowered toward 1, stored rounded; only
// visible front vertices; input checks.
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

TEST_CASE("the ring-radius value kind: a plain stroke raises r toward the brush value, Shift lowers toward 1") {
  const Mesh grid = test::make_grid(21, 21, 2.0, 2.0);
  Eigen::MatrixX3d V = grid.V;
  V.col(0).array() -= 1.0;
  V.col(1).array() -= 1.0;
  const ui::ScreenView view = test::top_ortho_view();
  ui::RingRadiusBrush b;
  b.radius = 50;
  b.falloff = 0.0;
  b.strength = 0.5;
  b.value = 5;
  b.max_radius = 8;
  const int n = static_cast<int>(V.rows()), centre = 10 * 21 + 10;
  // An unpainted session (empty vertex_ring_radius, default r = 2) starts the stroke at 2.
  std::vector<double> r = ui::ring_radius_working({}, 2, n);
  REQUIRE(r.size() == static_cast<std::size_t>(n));
  CHECK(r[0] == 2.0);
  CHECK(ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, false, nullptr) == 21);  // 2 → 3.5 → rounds to 4
  CHECK(r[centre] == doctest::Approx(3.5));
  ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, false, nullptr);
  CHECK(r[centre] == doctest::Approx(4.25));
  ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, false, nullptr);  // 4.625: within half a step → 5
  CHECK(r[centre] == 5.0);
  for (int i = 0; i < 10; ++i) ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, false, nullptr);
  CHECK(r[centre] == 5.0);  // never beyond the brush value
  CHECK(r[0] == 2.0);       // outside the circle

  std::vector<int> stored = ui::ring_radius_from_working(r, 2);
  REQUIRE(stored.size() == static_cast<std::size_t>(n));
  CHECK(stored[centre] == 5);
  CHECK(stored[0] == 2);
  CHECK(ui::ring_radius_painted_count(stored, 2) == 21);
  const Eigen::VectorXd shown = ui::ring_radius_display_values(stored, 2, n);
  CHECK(shown[centre] == 5.0);
  CHECK(shown[0] == 2.0);
  CHECK(ui::ring_radius_display_values({}, 3, n)[centre] == 3.0);

  // A plain stroke with a lower value does not lower r; Shift lowers toward 1 and stops there.
  b.value = 3;
  CHECK(ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, false, nullptr) == 0);
  CHECK(r[centre] == 5.0);
  for (int i = 0; i < 20; ++i) ui::apply_ring_radius_dab(r, V, view, {200, 200}, b, true, nullptr);
  CHECK(r[centre] == 1.0);
  stored = ui::ring_radius_from_working(r, 2);
  CHECK(stored[centre] == 1);
  // Back to the default everywhere: the session stores no per-vertex r.
  CHECK(ui::ring_radius_from_working(ui::ring_radius_working({}, 2, n), 2).empty());
}

TEST_CASE("the ring-radius brush checks its value, the vector sizes and the footprint") {
  Eigen::MatrixX3d V = Eigen::MatrixX3d::Zero(3, 3);
  const ui::ScreenView view = test::perspective_view({0, 0, 5}, {0, 0, 0}, {0, 1, 0});
  ui::RingRadiusBrush b;
  std::vector<double> r(3, 1.0);
  b.value = 9;  // above max_radius = 8
  CHECK_THROWS_WITH_AS(ui::apply_ring_radius_dab(r, V, view, {0, 0}, b, false, nullptr),
                       doctest::Contains("value"), InvalidInputError);
  b.value = 0;
  CHECK_THROWS_AS(ui::apply_ring_radius_dab(r, V, view, {0, 0}, b, false, nullptr), InvalidInputError);
  b.value = 4;
  b.strength = 1.5;
  CHECK_THROWS_WITH_AS(ui::apply_ring_radius_dab(r, V, view, {0, 0}, b, false, nullptr),
                       doctest::Contains("strength"), InvalidInputError);
  b.strength = 0.3;
  std::vector<double> wrong(5, 1.0);
  CHECK_THROWS_AS(ui::apply_ring_radius_dab(wrong, V, view, {0, 0}, b, false, nullptr), InvalidInputError);
  CHECK_THROWS_WITH_AS(ui::ring_radius_working({1, 2}, 2, 3), doctest::Contains("vertex_ring_radius"),
                       InvalidInputError);
  CHECK(ui::ring_radius_working({1, 2, 3}, 2, 3) == std::vector<double>{1.0, 2.0, 3.0});
}
