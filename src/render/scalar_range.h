#pragma once
// The colour range of a per-vertex scalar field (distortion, stiffness): a robust upper end so
// one extreme vertex (a pinned handle's neighbour) does not wash out the rest of the mesh.
// Thread-safety: pure functions.
#include <Eigen/Core>

namespace arapedit {

/// The `quantile` (in [0, 1]) of the finite values, ≥ `floor` (so an all-zero field still gives
/// a usable range). NaN and ±Inf are skipped; an empty or all-non-finite field gives `floor`.
/// O(n) (nth_element on a copy).
double robust_upper(const Eigen::VectorXd& values, double quantile = 0.98, double floor = 1e-6);

}  // namespace arapedit
