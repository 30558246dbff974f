#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include "geometry/procedural_shapes.h"
#include "solver/rigid_motion_fit.h"

using namespace arapedit;

TEST_CASE("rigid_motion_of_targets: the motion when there is one, nothing otherwise") {
  const Mesh cactus = make_cactus();
  std::vector<int> vertices;
  for (int v = 0; v < cactus.num_vertices(); v += 37) vertices.push_back(v);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1e3, -2.0, 0.5);  // far from the origin: the tolerance scales with it
  Eigen::MatrixX3d targets(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    targets.row(static_cast<Eigen::Index>(k)) = (R * cactus.V.row(vertices[k]).transpose() + t).transpose();
  const auto motion = rigid_motion_of_targets(cactus.V, vertices, targets);
  REQUIRE(motion);
  CHECK((motion->rotation - R).norm() < 1e-12);
  CHECK((motion->translation - t).norm() < 1e-9);

  // One target a little off, a mirror image, collinear or too few points: no single motion.
  Eigen::MatrixX3d off = targets;
  off(3, 1) += 1e-6;
  CHECK_FALSE(rigid_motion_of_targets(cactus.V, vertices, off));
  Eigen::MatrixX3d mirrored(targets.rows(), 3);
  for (std::size_t k = 0; k < vertices.size(); ++k)
    mirrored.row(static_cast<Eigen::Index>(k)) = cactus.V.row(vertices[k]).cwiseProduct(Eigen::RowVector3d(-1, 1, 1));
  CHECK_FALSE(rigid_motion_of_targets(cactus.V, vertices, mirrored));
  Eigen::MatrixX3d line(3, 3);
  line << 0, 0, 0, 1, 0, 0, 2, 0, 0;
  CHECK_FALSE(rigid_motion_of_targets(line, {0, 1, 2}, line));
  CHECK_FALSE(rigid_motion_of_targets(cactus.V, {0, 1}, targets.topRows(2)));
  // At rest: the identity.
  Eigen::MatrixX3d rest(targets.rows(), 3);
  for (std::size_t k = 0; k < vertices.size(); ++k) rest.row(static_cast<Eigen::Index>(k)) = cactus.V.row(vertices[k]);
  const auto identity = rigid_motion_of_targets(cactus.V, vertices, rest);
  REQUIRE(identity);
  CHECK((identity->rotation - Eigen::Matrix3d::Identity()).norm() < 1e-14);
}
