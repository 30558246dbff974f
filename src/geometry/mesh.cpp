#include "geometry/mesh.h"

namespace arapedit {

std::vector<char> vertices_in_triangles(int num_vertices, const Eigen::MatrixX3i& F) {
  std::vector<char> used(static_cast<std::size_t>(num_vertices), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) used[static_cast<std::size_t>(F(f, c))] = 1;
  return used;
}

BoundingBox bounding_box(const Eigen::MatrixX3d& V) {
  BoundingBox box;
  if (V.rows() == 0) return box;
  box.min = V.colwise().minCoeff().transpose();
  box.max = V.colwise().maxCoeff().transpose();
  return box;
}

BoundingBox bounding_box_of_faces(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (F.rows() == 0) return bounding_box(V);
  BoundingBox box;
  box.min = box.max = V.row(F(0, 0)).transpose();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      box.min = box.min.cwiseMin(V.row(F(f, c)).transpose());
      box.max = box.max.cwiseMax(V.row(F(f, c)).transpose());
    }
  return box;
}

}  // namespace arapedit
