#pragma once
// A pose claimed to be the converged answer to its targets (a session saved converged, a pose
// an undo puts back) is shown as it is, without solving on: for sr-arap and the material energy
// a solve from it would move it (their per-cell state is not in the pose). These checks decide
// whether such a claim is believed: its constrained rows must be the targets, and a stated
// energy must be the pose's.
// Thread-safety: reentrant (claimed_energy_problem uses the solver's const energy query).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace arapedit {

class ArapSolver;

/// The index into `indices` of the first constrained vertex whose row of `pose` is farther than
/// 1e-9 × `mesh_scale` (the rest mesh's bounding-box diagonal) from its target row, or −1 when
/// all meet theirs. `targets` has one row per index.
[[nodiscard]] int first_unmet_target(const Eigen::MatrixX3d& pose, const std::vector<int>& indices,
                                     const Eigen::MatrixX3d& targets, double mesh_scale);

/// Empty when `claimed` (≥ 0) is solver.energy(pose) to the precision a converged solve states
/// it with, else what differs ("the pose's energy is E, not the C stated"). The energy query
/// relaxes sr-arap's coupled rotations further than the solve's last iterate had them, so for
/// sr-arap it may lie below the claim by up to 5%; the material energy's per-cell maps may sit
/// in another local minimum (0.1% either way); the others agree to 1e-6. Energies within the
/// solver's zero_energy() of each other are rounding noise (a rigid motion's) and agree.
/// \throw as energy.
[[nodiscard]] std::string claimed_energy_problem(const ArapSolver& solver, const Eigen::MatrixX3d& pose,
                                                 double claimed);

}  // namespace arapedit
