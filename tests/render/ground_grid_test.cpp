// The ground grid's spacing: a power of ten near a tenth of the mesh's extent on the ground,
// which the editor's Ctrl-snap step takes as its default.
#include <doctest/doctest.h>

#include "render/ground_grid.h"

using namespace arapedit;

TEST_CASE("ground grid spacing follows the mesh's size on the ground, under either up axis") {
  const auto box = [](double wide, double deep, double tall) {
    return BoundingBox{Eigen::Vector3d::Zero(), Eigen::Vector3d(wide, tall, deep)};  // y up
  };
  CHECK(ground_grid_spacing(box(1.0, 0.5, 2.0), UpAxis::y) == doctest::Approx(0.1));
  CHECK(ground_grid_spacing(box(0.18, 0.1, 0.15), UpAxis::y) == doctest::Approx(0.01));  // horse_quad
  CHECK(ground_grid_spacing(box(900.0, 400.0, 700.0), UpAxis::y) == doctest::Approx(100.0));
  // Z up: the ground spans x and y, so the box's height along y counts and its z does not.
  const BoundingBox tall_in_z{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.4, 50.0)};
  CHECK(ground_grid_spacing(tall_in_z, UpAxis::z) == doctest::Approx(0.1));
  CHECK(ground_grid_spacing(tall_in_z, UpAxis::y) == doctest::Approx(10.0));  // 50 deep on y-up ground
  // A mesh flat on the ground plane's axes (a vertical strip) still gets a spacing.
  const BoundingBox needle{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 10.0, 0.0)};
  CHECK(ground_grid_spacing(needle, UpAxis::y) > 0.0);
}
