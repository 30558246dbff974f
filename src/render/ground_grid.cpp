#include "render/ground_grid.h"

#include <algorithm>
#include <cmath>

namespace arapedit {

void ground_plane_axes(UpAxis up, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  u = Eigen::Vector3d::UnitX();
  v = up == UpAxis::y ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
}

double ground_grid_spacing(const BoundingBox& rest_bounds, UpAxis up) {
  Eigen::Vector3d u, v;
  ground_plane_axes(up, u, v);
  const Eigen::Vector3d extent = rest_bounds.max - rest_bounds.min;
  const double diagonal = std::max(rest_bounds.diagonal(), 1e-9);
  const double footprint = std::max({std::abs(extent.dot(u)), std::abs(extent.dot(v)), 1e-3 * diagonal});
  return std::pow(10.0, std::round(std::log10(footprint / 10.0)));
}

}  // namespace arapedit
