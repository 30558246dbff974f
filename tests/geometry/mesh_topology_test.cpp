#include <doctest/doctest.h>

#include "geometry/disjoint_sets.h"
#include "geometry/mesh.h"
#include "geometry/mesh_topology.h"
#include "geometry/procedural_shapes.h"

using arapedit::is_closed_oriented;
using arapedit::is_closed_outward;
using arapedit::bounding_box_of_faces;
using arapedit::BoundingBox;

namespace {

Eigen::MatrixX3i without_row(const Eigen::MatrixX3i& F, Eigen::Index row) {
  Eigen::MatrixX3i out(F.rows() - 1, 3);
  out << F.topRows(row), F.bottomRows(F.rows() - row - 1);
  return out;
}

}  // namespace

TEST_CASE("is_closed_oriented: closed generated meshes are, open or broken ones are not") {
  const auto bar = arapedit::make_bar({});
  const auto cactus = arapedit::make_cactus(1);
  CHECK(is_closed_oriented(bar.F));
  CHECK(is_closed_oriented(cactus.F));
  CHECK_FALSE(is_closed_oriented(arapedit::make_plane_grid(5, 4, 1.0, 1.0).F));  // boundary
  CHECK_FALSE(is_closed_oriented(Eigen::MatrixX3i(0, 3)));

  SUBCASE("a removed face leaves a hole") { CHECK_FALSE(is_closed_oriented(without_row(bar.F, 17))); }
  SUBCASE("a flipped face breaks the orientation") {
    Eigen::MatrixX3i F = bar.F;
    std::swap(F(5, 0), F(5, 1));
    CHECK_FALSE(is_closed_oriented(F));
  }
  SUBCASE("a degenerate face (repeated index)") {
    Eigen::MatrixX3i F = bar.F;
    F(3, 2) = F(3, 0);
    CHECK_FALSE(is_closed_oriented(F));
  }
  SUBCASE("a non-manifold edge: a duplicate face") {
    Eigen::MatrixX3i F(bar.F.rows() + 1, 3);
    F << bar.F, bar.F.row(0);
    CHECK_FALSE(is_closed_oriented(F));
  }
  SUBCASE("two closed components are still closed") {
    Eigen::MatrixX3i F(2 * bar.F.rows(), 3);
    F << bar.F, (bar.F.array() + static_cast<int>(bar.V.rows())).matrix();
    CHECK(is_closed_oriented(F));
  }
}

TEST_CASE("is_closed_outward: orientation per component") {
  const auto bar = arapedit::make_bar({});
  CHECK(is_closed_outward(bar.V, bar.F));
  Eigen::MatrixX3i inward = bar.F;
  inward.col(0).swap(inward.col(1));  // every face flipped: still closed and oriented, but inward
  CHECK(is_closed_oriented(inward));
  CHECK_FALSE(is_closed_outward(bar.V, inward));

  // Two components far apart, one inward: refused even though the total volume is positive.
  Eigen::MatrixX3d V(2 * bar.V.rows(), 3);
  V << bar.V, (bar.V * 0.5).rowwise() + Eigen::RowVector3d(1000.0, 0.0, 0.0);
  const int n = static_cast<int>(bar.V.rows());
  Eigen::MatrixX3i F(2 * bar.F.rows(), 3);
  F << bar.F, (inward.array() + n).matrix();
  CHECK_FALSE(is_closed_outward(V, F));
  F << bar.F, (bar.F.array() + n).matrix();
  CHECK(is_closed_outward(V, F));
  CHECK_FALSE(is_closed_outward(arapedit::make_plane_grid(4, 4, 1.0, 1.0).V, arapedit::make_plane_grid(4, 4, 1.0, 1.0).F));
}

TEST_CASE("is_closed_oriented: a fan of 200,000 triangles around one vertex is answered (open) without quadratic work") {
  const int n = 200000;
  Eigen::MatrixX3i F(n, 3);
  for (int i = 0; i < n; ++i) F.row(i) << 0, 1 + i, 2 + i;  // every triangle shares vertex 0
  CHECK_FALSE(is_closed_oriented(F));
  // Closed up as a double cone (two fans over one ring): closed and oriented.
  const int ring = 1000;
  Eigen::MatrixX3i cone(2 * ring, 3);
  for (int i = 0; i < ring; ++i) {
    const int a = 2 + i, b = 2 + (i + 1) % ring;
    cone.row(i) << 0, a, b;
    cone.row(ring + i) << 1, b, a;
  }
  CHECK(is_closed_oriented(cone));
}

TEST_CASE("DisjointSets: unions, smallest-element roots, labels in first-element order") {
  arapedit::DisjointSets sets(7);
  sets.unite(5, 2);
  sets.unite(2, 6);
  sets.unite(4, 3);
  CHECK(sets.find(6) == 2);
  CHECK(sets.find(4) == 3);
  CHECK(sets.find(0) == 0);
  int count = 0;
  CHECK(sets.labels(count) == std::vector<int>{0, 1, 2, 3, 3, 2, 2});
  CHECK(count == 4);
  arapedit::DisjointSets none(0);
  CHECK(none.labels(count).empty());
  CHECK(count == 0);
}

TEST_CASE("bounding_box_of_faces: the drawn vertices only, all of them without faces") {
  Eigen::MatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 2, 0, 1000, 1000, 1000;  // the last one in no triangle
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  const BoundingBox drawn = bounding_box_of_faces(V, F);
  CHECK(drawn.min == Eigen::Vector3d(0, 0, 0));
  CHECK(drawn.max == Eigen::Vector3d(1, 2, 0));
  const BoundingBox all = bounding_box_of_faces(V, Eigen::MatrixX3i(0, 3));
  CHECK(all.max == Eigen::Vector3d(1000, 1000, 1000));
}
