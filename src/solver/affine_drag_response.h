#pragma once
// A handle drag's next pose without a solve. While a handle group is dragged (translated,
// rotated, scaled by a gizmo), each target update moves the same constrained rows by an affine
// map of where they were, and the global step is linear in the targets
// (ArapSolver::constrained_response). Once the response to the four affine "directions" of
// those rows is known — [B − c, 1], B their positions, c its centroid: two back-substitutions —
// the global step for new targets with unchanged rotations is the last pose plus that response
// times the motion's 4×3 coefficients: #V×12 multiply-adds instead of a right-hand side and two
// triangular solves. The live session shows that pose while the solver catches up.
// Thread-safety: build() uses the solver (its owner's thread); predict() is const.
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "solver/arap_solver.h"

namespace arapedit {

class AffineDragResponse {
 public:
  /// Rows of `next` that differ from `previous` by more than `tolerance` in some coordinate,
  /// increasing. The matrices must have the same shape.
  static std::vector<int> changed_rows(const Eigen::MatrixX3d& previous, const Eigen::MatrixX3d& next,
                                       double tolerance);

  /// The response to affine motions of constrained rows `rows` (indices into the solver's
  /// constrained set) around their positions in `targets` (K×3). `scale` is the mesh's size
  /// (e.g. its bounding-box diagonal): motions are accepted up to 1e-9 × scale of residual.
  /// \throw InvalidInputError for rows out of range, as ArapSolver::constrained_response.
  void build(ArapSolver& solver, std::vector<int> rows, const Eigen::MatrixX3d& targets, double scale);

  /// Forgets the response (the constrained set or the mesh changed).
  void reset();

  [[nodiscard]] bool built() const { return response_.size() > 0; }
  [[nodiscard]] const std::vector<int>& rows() const { return rows_; }

  /// If `next` equals `previous` outside rows() and moves rows() as one affine body (any
  /// affine map of their positions since build()), writes `pose` (#V×3, the global step's
  /// pose for `previous`) plus the response to that move to `out`, with the constrained
  /// vertices exactly at `next`, and returns true. Returns false (out untouched) otherwise.
  bool predict(const Eigen::MatrixX3d& pose, const Eigen::MatrixX3d& previous, const Eigen::MatrixX3d& next,
               Eigen::MatrixX3d& out) const;

 private:
  std::vector<int> constrained_;  // the solver's constrained vertices (row k's vertex)
  std::vector<int> rows_;
  std::vector<char> in_rows_;   // per constrained row: one of rows_
  Eigen::MatrixXd basis_;       // |rows|×4: [B − c, 1] at the build's targets, c their centroid
                                // (well conditioned at any offset)
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> basis_qr_;  // of basis_ (rank-revealing: one or
                                                          // collinear vertices move in fewer ways)
  Eigen::MatrixXd response_;    // #V×4: constrained_response of the basis
  double tolerance_ = 0.0;      // residual accepted as affine, and "unchanged"
};

}  // namespace arapedit
