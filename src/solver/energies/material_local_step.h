#pragma once
// The local step of the material-based energy: each cell takes any linear map T_c, penalised
// for leaving the orthogonal group,
//   E = Σ_c [ Σ_{(a,b)∈c} w ‖(p'_a − p'_b) − T_c (p_a − p_b)‖²  +  μ_c ‖T_cᵀ T_c − I‖²_F ],
//   μ_c = λ · Σ_{(a,b)∈c} |w| ‖p_a − p_b‖²,
// so λ is dimensionless (the penalty is measured against the cell's own rest energy, the same
// at every mesh scale and resolution). λ → ∞ forces T_c onto rotations and recovers ARAP; a
// small λ lets cells stretch and shear. The cells are the spokes cells; the global step is
// ARAP's with T_c in place of R_c in the right-hand side.
//
// T ranges over orientation-preserving maps (det T > 0, kept by the line search): the
// penalty alone would let a nearly planar cell reflect through its tangent plane, which costs
// it almost nothing and folds the surface.
//
// Per cell the step minimises f(T) = tr(T A Tᵀ) − 2 tr(T S) + μ‖TᵀT − I‖² + const (A = rest
// covariance Σ w e eᵀ, S = Σ w e e'ᵀ) by Newton's method on the 9 entries of T with a
// Levenberg shift when the Hessian is indefinite and a backtracking line search, starting from
// the better of the previous iteration's T and ARAP's best rotation (at a solve's start: the
// rotation). f is not convex in T: energy queries also descend from the least-squares linear
// map and keep the lower minimum. (Starting solves from it too was tried: from a rough first
// guess it can lead a cell into a folded local minimum that the iteration never leaves.)
// Neither start is worse than the previous T and every accepted step lowers f, so a local
// step never raises E and the local/global iteration stays monotone.
//
// Thread-safety: run() writes only the T and basis entries of the cells it handles; one
// instance per solver.
#include <vector>

#include <Eigen/Core>

#include "solver/arap_cells.h"
#include "solver/energies/cell_covariance.h"
#include "solver/parallel_for.h"

namespace arapedit {

/// f(T) = deformed_sq + tr(T A Tᵀ) − 2 tr(T S) + mu ‖TᵀT − I‖²_F.
double material_objective(const Eigen::Matrix3d& A, const Eigen::Matrix3d& S, double deformed_sq, double mu,
                          const Eigen::Matrix3d& T);

/// Minimises material_objective from T (updated in place) and returns f at the final T (clamped
/// at 0 against rounding). A: 3×3 symmetric; mu ≥ 0. A T with det > 0 keeps det > 0. Never
/// returns NaN: a non-finite step leaves T as it was. `steps` (optional) receives the number of
/// Newton steps taken.
double minimise_material_cell(const Eigen::Matrix3d& A, const Eigen::Matrix3d& S, double deformed_sq, double mu,
                              Eigen::Matrix3d& T, int* steps = nullptr);

class MaterialLocalStep {
 public:
  /// \throw InvalidInputError when λ is not a finite value > 0.
  MaterialLocalStep(const ArapCells& cells, double lambda);

  enum class Start {
    fresh,  ///< descend from each cell's best rotation (the ARAP fit): a solve's first step
    warm,   ///< from the better of the maps in T (the previous iteration's) and the rotation
    best,   ///< descend from the rotation and from the least-squares map, keep the lower (energy queries)
  };


  /// Updates the maps T for positions X (#V×3, row-major) and returns E. T and basis are
  /// resized when needed (then warm acts as fresh). per_cell (optional, #cells) gets each
  /// cell's term.
  double run(const ArapCells& cells, const RowPositions& X, std::vector<Eigen::Matrix3d>& T,
             std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool, std::vector<double>* per_cell, Start start) const;

  [[nodiscard]] double lambda() const { return lambda_; }

 private:
  double lambda_;
  std::vector<Eigen::Matrix3d> rest_covariance_;  // A_c
  std::vector<double> mu_;                        // μ_c
};

}  // namespace arapedit
