#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "geometry/errors.h"
#include "test_support.h"
#include "ui/selection.h"
#include "ui_test_views.h"

using namespace arapedit;

TEST_CASE("selection: replace, add, remove, all, none, invert") {
  ui::Selection s(10);
  CHECK(s.empty());
  s.apply(ui::SelectionOp::replace, {1, 3, 5});
  CHECK(s.count() == 3);
  CHECK(s.contains(3));
  s.apply(ui::SelectionOp::add, {5, 6});
  CHECK(s.indices() == std::vector<int>{1, 3, 5, 6});
  s.apply(ui::SelectionOp::remove, {1, 2});
  CHECK(s.indices() == std::vector<int>{3, 5, 6});
  s.apply(ui::SelectionOp::replace, {9});
  CHECK(s.indices() == std::vector<int>{9});
  s.invert();
  CHECK(s.count() == 9);
  CHECK_FALSE(s.contains(9));
  s.select_all();
  CHECK(s.count() == 10);
  s.clear();
  CHECK(s.empty());
  // An out-of-range index changes nothing and says which index is wrong.
  s.apply(ui::SelectionOp::add, {2});
  CHECK_THROWS_WITH_AS(s.apply(ui::SelectionOp::replace, {4, 10}), doctest::Contains("vertex 10"),
                       InvalidInputError);
  CHECK(s.indices() == std::vector<int>{2});
}

TEST_CASE("brush and box pick the vertices projecting into them") {
  const Mesh grid = test::make_grid(21, 21, 2.0, 2.0);
  Eigen::MatrixX3d V = grid.V;
  const BoundingBox bb = bounding_box(V);
  V.rowwise() -= bb.center().transpose();  // centre the grid on the origin: [-1,1]²
  const ui::ScreenView view = test::top_ortho_view();
  // Pixel (200, 200) is the origin; 1 world unit = 200 pixels; grid spacing 0.1 = 20 px.
  const auto circle = ui::vertices_in_circle(V, view, {200, 200}, 25.0, nullptr);
  // The centre and its 4 axis neighbours (20 px); the diagonals (28.3 px) are outside.
  CHECK(circle.size() == 5);
  for (int v : circle) {
    CHECK(std::hypot(V(v, 0), V(v, 1)) <= 0.101);
  }
  // A stroke from (200, 200) to (300, 200): the circle swept along y = 0, x in [0, 0.5], so
  // the grid points of rows y = -0.1, 0, 0.1 (20 px off the segment) from x = -0.1 to 0.6.
  const auto stroke = ui::vertices_in_stroke(V, view, {200, 200}, {300, 200}, 25.0, nullptr);
  CHECK(stroke.size() == 3 * 6 + 2);  // rows ±0.1 and 0 over x = 0 … 0.5, plus (-0.1, 0) and (0.6, 0)
  for (int v : stroke) CHECK(std::abs(V(v, 1)) <= 0.101);
  CHECK(ui::vertices_in_stroke(V, view, {200, 200}, {200, 200}, 25.0, nullptr) == circle);
  const auto box = ui::vertices_in_box(V, view, {395, 395}, {295, 295}, nullptr);
  CHECK(box.size() == 25);  // |x|, |y| in [0.475, 0.975]: 0.5 ... 0.9: 5 × 5 grid points
  CHECK(std::is_sorted(box.begin(), box.end()));
  for (int v : box) {
    CHECK(V(v, 0) > 0.45);
    CHECK(V(v, 1) < -0.45);  // pixel y grows downward
  }
}

TEST_CASE("visible-only selection skips the far side of a box") {
  const Mesh box = test::make_box(6, 6, 6, 1.0, 1.0, 1.0);
  const ui::TriangleBvh bvh(box.V, box.F);
  const ui::VertexVisibility visibility(bvh);
  const ui::ScreenView view = test::perspective_view({0.5, -4.0, 0.5}, {0.5, 0.5, 0.5});
  const auto through = ui::vertices_in_box(box.V, view, {0, 0}, {800, 600}, nullptr);
  const auto visible = ui::vertices_in_box(box.V, view, {0, 0}, {800, 600}, &visibility);
  CHECK(through.size() == static_cast<std::size_t>(box.num_vertices()));
  CHECK(visible.size() < through.size() / 2);
  for (int v : visible) CHECK(box.V(v, 1) < 1e-9);  // only the face at y = 0 faces the camera
}
