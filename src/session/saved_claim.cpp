#include "session/saved_claim.h"

#include <cmath>
#include <cstdio>

#include "solver/claimed_answer.h"

namespace arapedit {

std::string saved_claim_problem(const Mesh& mesh, const SolverSettings& settings, const Constraints& constraints,
                                const Eigen::MatrixX3d& pose, double energy) {
  const double scale = bounding_box(mesh.V).diagonal();
  if (const int k = first_unmet_target(pose, constraints.indices, constraints.targets, scale); k >= 0) {
    const auto at = static_cast<std::size_t>(k);
    const double off = (pose.row(constraints.indices[at]) - constraints.targets.row(k)).norm();
    char text[160];
    std::snprintf(text, sizeof text, "pose.converged: vertex %d of the saved pose is %.6g from its target",
                  constraints.indices[at], off);
    return text;
  }
  // Without an energy a pose that meets its targets but was never solved (a vertex thrown
  // anywhere) could pass: such a claim is not believed.
  if (!std::isfinite(energy)) return "pose.converged: states no energy to check the pose by";
  const ArapSolver solver(mesh, settings);
  const std::string problem = claimed_energy_problem(solver, pose, energy);
  return problem.empty() ? problem : "pose.converged.energy: " + problem;
}

}  // namespace arapedit
