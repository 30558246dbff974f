#pragma once
// Whether some targets are one rigid motion of their vertices' rest positions, and which:
// the solver's shortcut for constraints that move a mesh rigidly (or hold it at rest), where
// ARAP's answer is that motion of the piece they hold (each component with free vertices by
// its own constraints; held pieces and lone vertices stay) with zero energy and the local/global
// iteration would approach it only linearly (from a posed start, for ever: a relative energy
// test does not end a solve whose energy goes to zero).
// Thread-safety: pure function.
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace arapedit {

struct RigidTransform3d {
  Eigen::Matrix3d rotation;  ///< proper (det +1)
  Eigen::Vector3d translation;
};

/// The rotation and translation taking rest.row(vertices[k]) to targets.row(k) for every k, to
/// within `relative_tolerance` of the points' extent and distance from the origin; nullopt when
/// none does, or when the rest points do not determine one (fewer than three, or collinear).
/// \param rest #V×3; vertices indices into it; targets one row per vertex.
std::optional<RigidTransform3d> rigid_motion_of_targets(const Eigen::MatrixX3d& rest,
                                                    const std::vector<int>& vertices, const Eigen::MatrixX3d& targets,
                                                    double relative_tolerance = 1e-12);

}  // namespace arapedit
