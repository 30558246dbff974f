#include <doctest/doctest.h>

#include <cmath>

#include "geometry/mesh_normals.h"

using namespace arapedit;

namespace {
// Two triangles folding along the edge (0, 1): one in z = 0, one in x = 0 once posed.
Mesh folded_pair() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 0, 1, 0, 1, 0, 0, -1, 0, 0;
  m.F.resize(2, 3);
  m.F << 0, 2, 1, 0, 1, 3;
  return m;
}
}  // namespace

TEST_CASE("posed normals keep the file's structure: per-face normals stay per face, shared ones smooth") {
  Mesh flat = folded_pair();  // one normal per face (a flat-shaded OBJ), both +z at rest
  flat.N = Eigen::MatrixX3d(2, 3);
  flat.N << 0, 0, 1, 0, 0, 1;
  flat.F_normal.resize(2, 3);
  flat.F_normal << 0, 0, 0, 1, 1, 1;
  flat.V.row(3) << 0, 0, 1;  // the second triangle folded up into the plane x = 0
  recompute_normals(flat);
  CHECK((flat.N.row(0) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-15);
  CHECK((flat.N.row(1) - Eigen::RowVector3d(1, 0, 0)).norm() < 1e-15);

  Mesh smooth = folded_pair();  // one normal per vertex (PLY, smooth OBJ)
  smooth.N = Eigen::MatrixX3d::Zero(4, 3);
  smooth.N.col(2).setOnes();
  smooth.F_normal = smooth.F;
  smooth.V.row(3) << 0, 0, 1;
  recompute_normals(smooth);
  // On the fold both faces count (equal areas): the bisector; off it, each vertex's own face.
  CHECK((smooth.N.row(0) - Eigen::RowVector3d(1, 0, 1) / std::sqrt(2.0)).norm() < 1e-15);
  CHECK((smooth.N.row(2) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-15);
  CHECK((smooth.N.row(3) - Eigen::RowVector3d(1, 0, 0)).norm() < 1e-15);
}

TEST_CASE("a normal index shared by faces far apart (written once by the exporter) is not averaged across them") {
  // A strip of four triangles along x, all using one "vn 0 0 1"; its far end is lifted.
  Mesh strip;
  strip.V.resize(6, 3);
  strip.V << 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 2, 0, 1, 2, 1, 1;
  strip.F.resize(4, 3);
  strip.F << 0, 2, 1, 1, 2, 3, 2, 4, 3, 3, 4, 5;
  strip.N = Eigen::MatrixX3d(1, 3);
  strip.N << 0, 0, 1;
  strip.F_normal = Eigen::MatrixX3i::Zero(4, 3);
  recompute_normals(strip);
  REQUIRE(strip.F_normal.rows() == 4);
  // Each face keeps its own normal: the flat half up, the lifted half tilted by 45°.
  CHECK((strip.N.row(strip.F_normal(0, 0)) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-15);
  CHECK((strip.N.row(strip.F_normal(3, 0)) - Eigen::RowVector3d(-1, 0, 1) / std::sqrt(2.0)).norm() < 1e-15);
  CHECK(strip.F_normal(0, 0) != strip.F_normal(3, 0));
}

TEST_CASE("a mesh without normals is left as it was; normals no triangle uses are dropped") {
  Mesh none = folded_pair();
  recompute_normals(none);
  CHECK(none.N.rows() == 0);

  Mesh unused = folded_pair();
  unused.N = Eigen::MatrixX3d(3, 3);
  unused.N << 0, 0, 1, 0, 0, 1, 0.6, 0.8, 0;  // normal 2: no corner uses it
  unused.F_normal.resize(2, 3);
  unused.F_normal << 0, 0, 0, 1, 1, 1;
  recompute_normals(unused);
  CHECK(unused.N.rows() == 2);
  CHECK((unused.N.row(unused.F_normal(1, 0)) - Eigen::RowVector3d(0, 0, 1)).norm() < 1e-15);  // still flat at rest
}
