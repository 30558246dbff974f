#include "solver/claimed_answer.h"

#include <cstdio>

#include "solver/arap_solver.h"

namespace arapedit {

int first_unmet_target(const Eigen::MatrixX3d& pose, const std::vector<int>& indices,
                       const Eigen::MatrixX3d& targets, double mesh_scale) {
  const double tolerance = 1e-9 * mesh_scale;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Index row = indices[k];
    if (row < 0 || row >= pose.rows() || static_cast<Eigen::Index>(k) >= targets.rows() ||
        !((pose.row(row) - targets.row(static_cast<Eigen::Index>(k))).lpNorm<Eigen::Infinity>() <= tolerance))
      return static_cast<int>(k);
  }
  return -1;
}

std::string claimed_energy_problem(const ArapSolver& solver, const Eigen::MatrixX3d& pose, double claimed) {
  const double actual = solver.energy(pose);
  double below = 1e-6, above = 1e-6;  // how far the pose's energy may lie below / above the claim, relative
  switch (solver.settings().energy) {
    case EnergyVariant::sr_arap:
      below = 5e-2;
      break;
    case EnergyVariant::material:
      below = above = 1e-3;
      break;
    default:
      break;
  }
  // Energies of a pose a rigid motion away from rest are rounding noise: an absolute floor.
  const double floor = solver.zero_energy();
  if (claimed >= 0.0 && actual >= claimed * (1.0 - below) - floor && actual <= claimed * (1.0 + above) + floor) return {};
  char text[128];
  std::snprintf(text, sizeof text, "the pose's energy is %.9g, not the %.9g stated", actual, claimed);
  return text;
}

}  // namespace arapedit
