#pragma once
// What every local step computes first for a cell: its covariance S = Σ w (p_a − p_b)(p'_a − p'_b)ᵀ
// (rest edges times deformed edges) and Σ w ‖p'_a − p'_b‖². Shared by the SR-ARAP and material
// local steps (the spokes path in arap_solver.cpp keeps its own copy of this loop inline).
// Thread-safety: pure inline function.
#include <cstddef>

#include <Eigen/Core>

#include "solver/arap_cells.h"

namespace arapedit {

/// Fills S for cell c of `cells` at the row-major positions `x` (#V×3 data) and returns
/// Σ w ‖deformed edge‖².
inline double cell_covariance(const ArapCells& cells, std::size_t c, const double* x, Eigen::Matrix3d& S) {
  S.setZero();
  double deformed_sq = 0.0;
  for (int k = cells.cell_begin[c]; k < cells.cell_begin[c + 1]; ++k) {
    const CellEdge& e = cells.edges[static_cast<std::size_t>(k)];
    const double* pa = x + 3 * static_cast<std::ptrdiff_t>(e.a);
    const double* pb = x + 3 * static_cast<std::ptrdiff_t>(e.b);
    const double d0 = pa[0] - pb[0], d1 = pa[1] - pb[1], d2 = pa[2] - pb[2];
    const Eigen::Vector3d we = cells.weighted_rest_edge(e);
    deformed_sq += e.w * (d0 * d0 + d1 * d1 + d2 * d2);
    for (int r = 0; r < 3; ++r) {
      S(r, 0) += we[r] * d0;
      S(r, 1) += we[r] * d1;
      S(r, 2) += we[r] * d2;
    }
  }
  return deformed_sq;
}

}  // namespace arapedit
