#include "solver/rigid_motion_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace arapedit {

std::optional<RigidTransform3d> rigid_motion_of_targets(const Eigen::MatrixX3d& rest, const std::vector<int>& vertices,
                                                        const Eigen::MatrixX3d& targets, double relative_tolerance) {
  const auto n = static_cast<Eigen::Index>(vertices.size());
  if (n < 3 || targets.rows() != n) return std::nullopt;
  Eigen::Vector3d rest_mean = Eigen::Vector3d::Zero(), target_mean = Eigen::Vector3d::Zero();
  for (Eigen::Index k = 0; k < n; ++k) {
    rest_mean += rest.row(vertices[static_cast<std::size_t>(k)]).transpose();
    target_mean += targets.row(k).transpose();
  }
  rest_mean /= static_cast<double>(n);
  target_mean /= static_cast<double>(n);
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
  double scale = 0.0;  // the points' extent and distance from the origin: rounding's measure
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d p = rest.row(vertices[static_cast<std::size_t>(k)]).transpose() - rest_mean;
    const Eigen::Vector3d q = targets.row(k).transpose() - target_mean;
    spread += p * p.transpose();
    cross += p * q.transpose();
    scale = std::max({scale, p.norm(), q.norm()});
  }
  scale += std::max(rest_mean.norm(), target_mean.norm());
  // Collinear points leave the rotation about their line free: no single motion to take.
  const Eigen::Vector3d spread_values =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(spread_values[1] > 1e-12 * spread_values[2])) return std::nullopt;
  // Kabsch: the rotation best taking the centred rest points to the centred targets.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
  fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  RigidTransform3d motion;
  motion.rotation = svd.matrixV() * fix * svd.matrixU().transpose();
  motion.translation = target_mean - motion.rotation * rest_mean;
  const double tolerance = relative_tolerance * scale;
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d moved =
        motion.rotation * rest.row(vertices[static_cast<std::size_t>(k)]).transpose() + motion.translation;
    if (!((moved - targets.row(k).transpose()).norm() <= tolerance)) return std::nullopt;
  }
  return motion;
}

}  // namespace arapedit
