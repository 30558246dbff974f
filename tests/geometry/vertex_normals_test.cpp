// Area-weighted vertex normals: area weighting, unit length, degenerate cases, bad indices,
// the GL layout, and the passes split into ranges as the live session runs them on two threads.
#include <doctest/doctest.h>

#include <vector>

#include "geometry/errors.h"
#include "geometry/vertex_normals.h"
#include "test_support.h"

using namespace arapedit;

namespace {
Eigen::Vector3d normal_of(const std::vector<float>& n, int v) {
  return {n[3 * v], n[3 * v + 1], n[3 * v + 2]};
}
}  // namespace

TEST_CASE("on a box, vertices inside a face get that face's outward normal, all normals are unit") {
  const Mesh box = test::make_box(4, 4, 4, 1.0, 1.0, 1.0);
  std::vector<float> n(3 * box.V.rows());
  compute_vertex_normals(box.V, box.F, n);
  int checked = 0;
  for (int v = 0; v < box.num_vertices(); ++v) {
    const Eigen::Vector3d p = box.V.row(v);
    const Eigen::Vector3d normal = normal_of(n, v);
    CHECK(normal.norm() == doctest::Approx(1.0).epsilon(1e-6));
    // Outward: points away from the box centre.
    CHECK(normal.dot(p - Eigen::Vector3d(0.5, 0.5, 0.5)) > 0.0);
    const bool interior_x = p.x() > 0.01 && p.x() < 0.99, interior_y = p.y() > 0.01 && p.y() < 0.99;
    if (interior_x && interior_y && p.z() > 0.99) {
      CHECK((normal - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
      ++checked;
    }
  }
  CHECK(checked == 9);  // a 4×4-cell face has 3×3 interior vertices
}

TEST_CASE("faces are weighted by area") {
  // Vertex 0 is shared by a large triangle in z = 0 (normal +z, area 2) and a small one in
  // x = 0 (normal +x, area 0.125): the normal is (A1·ẑ + A2·x̂) normalised.
  Eigen::MatrixX3d V(5, 3);
  V << 0, 0, 0,  //
      2, 0, 0,   //
      0, 2, 0,   //
      0, 0.5, 0, //
      0, 0, 0.5;
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2,  // normal +z, area 2
      0, 3, 4;   // normal +x, area 0.125
  std::vector<float> n(3 * 5);
  compute_vertex_normals(V, F, n);
  const Eigen::Vector3d expected = Eigen::Vector3d(0.125, 0, 2).normalized();
  CHECK((normal_of(n, 0) - expected).norm() < 1e-6);
  CHECK((normal_of(n, 1) - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
  CHECK((normal_of(n, 3) - Eigen::Vector3d::UnitX()).norm() < 1e-6);
}

TEST_CASE("isolated vertices, degenerate triangles and overflowing sums give zero normals, never NaN") {
  Eigen::MatrixX3d V(4, 3);
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  SUBCASE("a collinear triangle and a loose vertex") { V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5; }
  SUBCASE("a cross product (1e60) that overflows a float") { V << 0, 0, 0, 1e30, 0, 0, 0, 1e30, 0, 5, 5, 5; }
  std::vector<float> n(12, 7.0f);
  compute_vertex_normals(V, F, n);
  for (float x : n) CHECK(x == 0.0f);
}

TEST_CASE("normals follow the positions: recomputing after a rotation rotates them") {
  Mesh box = test::make_box(2, 3, 4, 1.0, 2.0, 3.0);
  std::vector<float> before(3 * box.V.rows()), after(3 * box.V.rows());
  compute_vertex_normals(box.V, box.F, before);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d rotated = (box.V * r.transpose()).eval();
  compute_vertex_normals(rotated, box.F, after);
  for (int v = 0; v < box.num_vertices(); ++v)
    CHECK((r * normal_of(before, v) - normal_of(after, v)).norm() < 1e-5);
}

TEST_CASE("pack_positions writes x y z per vertex, as GL reads them") {
  Eigen::MatrixX3d V(2, 3);
  V << 1, 2, 3, 4, 5, 6;
  std::vector<float> p(6);
  pack_positions(V, p);
  CHECK(p == std::vector<float>{1, 2, 3, 4, 5, 6});
}

TEST_CASE("the packed-float overload (the renderer's path) agrees with the double one") {
  const Mesh box = test::make_box(5, 3, 4, 2.0, 1.0, 1.5);
  std::vector<float> packed(3 * box.V.rows()), a(3 * box.V.rows()), b(3 * box.V.rows());
  pack_positions(box.V, packed);
  compute_vertex_normals(box.V, box.F, a);
  compute_vertex_normals(std::span<const float>(packed), box.F, b);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i] == doctest::Approx(b[i]).epsilon(1e-5));
}

TEST_CASE("an out-of-range or negative face index is an error naming the face, not a crash") {
  const Mesh box = test::make_box(1, 1, 1, 1.0, 1.0, 1.0);
  std::vector<float> n(3 * box.V.rows());
  for (const int bad : {static_cast<int>(box.V.rows()), -1}) {
    Eigen::MatrixX3i F = box.F;
    F(2, 1) = bad;
    CHECK_THROWS_WITH_AS(compute_vertex_normals(box.V, F, n), doctest::Contains("face 2"), InvalidInputError);
  }
}

TEST_CASE("the passes split into face and vertex ranges (two threads' shares) equal the whole") {
  const Mesh box = test::make_box(5, 3, 4, 2.0, 1.0, 1.5);
  const auto size = static_cast<std::size_t>(3 * box.V.rows());
  std::vector<float> whole(size), first_half(size, 0.0f), second_half(size, 0.0f);
  compute_vertex_normals(box.V, box.F, whole);
  const Eigen::Index half = box.F.rows() / 2, middle = box.V.rows() / 3;
  add_face_area_normals(box.V, box.F, 0, half, first_half.data());
  add_face_area_normals(box.V, box.F, half, box.F.rows(), second_half.data());
  normalize_vertex_normals(first_half.data(), second_half.data(), middle, box.V.rows());
  normalize_vertex_normals(first_half.data(), second_half.data(), 0, middle);
  for (std::size_t k = 0; k < size; ++k) CHECK(first_half[k] == doctest::Approx(whole[k]).epsilon(1e-6));
}

TEST_CASE("normals stay unit at extreme but finite scales (the length is taken in double)") {
  const Mesh box = test::make_box(2, 2, 2, 1.0, 1.0, 1.0);
  for (const double scale : {1e-12, 1e10}) {
    const Eigen::MatrixX3d V = box.V * scale;
    std::vector<float> n(3 * V.rows());
    compute_vertex_normals(V, box.F, n);
    for (int v = 0; v < box.num_vertices(); ++v) CHECK(normal_of(n, v).norm() == doctest::Approx(1.0).epsilon(1e-6));
  }
}
