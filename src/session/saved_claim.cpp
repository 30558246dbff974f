#include "session/saved_claim.h"

#include <cmath>
#include <cstdio>

#include "solver/claimed_answer.h"

namespace arapedit {

namespace {

std::string unmet_target_problem(const Eigen::MatrixX3d& rest, const Constraints& constraints,
                                 const Eigen::MatrixX3d& pose) {
  const double scale = bounding_box(rest).diagonal();
  const int k = first_unmet_target(pose, constraints.indices, constraints.targets, scale);
  if (k < 0) return {};
  const auto at = static_cast<std::size_t>(k);
  const double off = (pose.row(constraints.indices[at]) - constraints.targets.row(k)).norm();
  char text[160];
  std::snprintf(text, sizeof text, "pose.converged: vertex %d of the saved pose is %.6g from its target",
                constraints.indices[at], off);
  return text;
}

// Without an energy a pose that meets its targets but was never solved (a vertex thrown
// anywhere) could pass: such a claim is not believed.
constexpr const char* kNoEnergy = "pose.converged: states no energy to check the pose by";

std::string energy_problem(const ArapSolver& solver, const Eigen::MatrixX3d& pose, double energy) {
  const std::string problem = claimed_energy_problem(solver, pose, energy);
  return problem.empty() ? problem : "pose.converged.energy: " + problem;
}

}  // namespace

std::string saved_claim_problem(const ArapSolver& solver, const Constraints& constraints,
                                const Eigen::MatrixX3d& pose, double energy) {
  if (std::string problem = unmet_target_problem(solver.rest_positions(), constraints, pose); !problem.empty())
    return problem;
  if (!std::isfinite(energy)) return kNoEnergy;
  return energy_problem(solver, pose, energy);
}

// Checks what needs no solver first: a stale claim on a big mesh costs no precompute.
std::string saved_claim_problem(const Mesh& mesh, const SolverSettings& settings, const Constraints& constraints,
                                const Eigen::MatrixX3d& pose, double energy) {
  if (std::string problem = unmet_target_problem(mesh.V, constraints, pose); !problem.empty()) return problem;
  if (!std::isfinite(energy)) return kNoEnergy;
  return energy_problem(ArapSolver(mesh, settings), pose, energy);
}

}  // namespace arapedit
