#pragma once
// `deform --session` and `render --deformed` take a pose saved converged as the session's answer
// and write or show it as it is (`session info` says whether they will). A file can claim that
// wrongly (forged, or made by another tool that copied the hash's recipe): the claim is believed
// only when the pose meets the session's targets and its energy is the one stated
// (solver/claimed_answer.h).
#include <string>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "solver/arap_solver.h"

namespace arapedit {

/// Empty when the claim holds, else what is wrong, naming the session's field
/// ("pose.converged: vertex 12 of the saved pose is 0.25 from its target"). `energy` NaN: none
/// stated, and then the claim is not believed either (nothing to check the pose by). `solver`
/// is the session's (its mesh and settings; the constrained set does not matter): a command
/// that solves when the claim fails reuses it instead of paying the precompute twice.
std::string saved_claim_problem(const ArapSolver& solver, const Constraints& constraints,
                                const Eigen::MatrixX3d& pose, double energy);

/// The same with a solver built for the check (no factorization).
/// \throw as ArapSolver's constructor (an invalid mesh or settings).
std::string saved_claim_problem(const Mesh& mesh, const SolverSettings& settings, const Constraints& constraints,
                                const Eigen::MatrixX3d& pose, double energy);

/// The warning for a claim saved_claim_problem refused, as the commands print it:
/// "<session>: <problem>; the claim is ignored (solving on from the pose)".
inline std::string ignored_claim_warning(const std::string& session_path, const std::string& problem) {
  return session_path + ": " + problem + "; the claim is ignored (solving on from the pose)";
}

}  // namespace arapedit
