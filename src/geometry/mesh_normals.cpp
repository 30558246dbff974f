#include "geometry/mesh_normals.h"

#include <cmath>

namespace arapedit {

void recompute_normals(Mesh& mesh) {
  if (mesh.N.rows() == 0 || mesh.F_normal.rows() != mesh.F.rows()) return;
  Eigen::MatrixX3d sum = Eigen::MatrixX3d::Zero(mesh.N.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::RowVector3d area_normal = (b - a).cross(c - a);  // twice the area, along the normal
    for (int k = 0; k < 3; ++k) sum.row(mesh.F_normal(f, k)) += area_normal;
  }
  for (Eigen::Index n = 0; n < mesh.N.rows(); ++n) {
    const double length = sum.row(n).norm();
    if (length > 0.0 && std::isfinite(length)) mesh.N.row(n) = sum.row(n) / length;
  }
}

}  // namespace arapedit
