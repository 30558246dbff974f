// pack_frame_vertices: float positions ready for upload and outward unit normals; the same
// packing split into face and vertex ranges, as the live session runs it on two threads.
#include <doctest/doctest.h>

#include <cmath>

#include "geometry/errors.h"
#include "geometry/vertex_normals.h"
#include "live/live_frame.h"
#include "test_support.h"

TEST_CASE("frame packing: floats match the doubles, normals are unit and point outward") {
  const arapedit::Mesh box = arapedit::test::make_box(3, 2, 2, 2.0, 1.0, 1.0);
  arapedit::LiveFrame frame;
  arapedit::pack_frame_vertices(box.V, box.F, true, frame);
  REQUIRE(frame.vertices.size() == static_cast<std::size_t>(3 * box.V.rows()));
  REQUIRE(frame.normals.size() == frame.vertices.size());
  const Eigen::Vector3d center = arapedit::bounding_box(box.V).center();
  int outward = 0;
  for (Eigen::Index i = 0; i < box.V.rows(); ++i) {
    Eigen::Vector3d n;
    for (int c = 0; c < 3; ++c) {
      CHECK(frame.vertices[static_cast<std::size_t>(3 * i + c)] ==
            doctest::Approx(box.V(i, c)).epsilon(1e-6));
      n[c] = frame.normals[static_cast<std::size_t>(3 * i + c)];
    }
    CHECK(n.norm() == doctest::Approx(1.0).epsilon(1e-5));
    if (n.dot(box.V.row(i).transpose() - center) > 0) ++outward;
  }
  CHECK(outward == box.V.rows());

  // Without normals the array is emptied (storage recycled from an earlier frame).
  arapedit::pack_frame_vertices(box.V, box.F, false, frame);
  CHECK(frame.normals.empty());
}

TEST_CASE("frame packing: an out-of-range face index is an error, not a crash") {
  const arapedit::Mesh box = arapedit::test::make_box(1, 1, 1, 1.0, 1.0, 1.0);
  Eigen::MatrixX3i F = box.F;
  F(0, 1) = static_cast<int>(box.V.rows());
  arapedit::LiveFrame frame;
  CHECK_THROWS_AS(arapedit::pack_frame_vertices(box.V, F, true, frame), arapedit::InvalidInputError);
}

TEST_CASE("frame packing split into ranges (two threads' share) equals the whole packing") {
  const arapedit::Mesh box = arapedit::test::make_box(5, 3, 4, 2.0, 1.0, 1.5);
  arapedit::LiveFrame whole, split;
  arapedit::pack_frame_vertices(box.V, box.F, true, whole);
  const auto size = static_cast<std::size_t>(3 * box.V.rows());
  split.vertices.assign(size, -1.0f);
  split.normals.assign(size, 0.0f);
  std::vector<float> second_half(size, 0.0f);
  const Eigen::Index half = box.F.rows() / 2, middle = box.V.rows() / 3;
  arapedit::add_face_area_normals(box.V, box.F, 0, half, split.normals.data());
  arapedit::add_face_area_normals(box.V, box.F, half, box.F.rows(), second_half.data());
  arapedit::finish_frame_vertices(box.V, second_half.data(), middle, box.V.rows(), split);
  arapedit::finish_frame_vertices(box.V, second_half.data(), 0, middle, split);
  for (std::size_t k = 0; k < size; ++k) {
    CHECK(split.vertices[k] == whole.vertices[k]);
    CHECK(split.normals[k] == doctest::Approx(whole.normals[k]).epsilon(1e-6));
  }
}
