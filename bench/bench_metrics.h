#pragma once
// The numbers the benchmark derives from a peer's run, identically for both peers: convergence
// by the relative energy change, convergence to within a fraction of the best energy, warm
// per-iteration time, edge strain.
// Thread-safety: pure functions, reentrant.
#include <initializer_list>
#include <vector>

#include <Eigen/Core>

namespace arapedit::bench {

/// First k ≥ 1 with |E[k-1] − E[k]| ≤ tolerance · E[k-1] (energies[0] is the initial guess),
/// or -1 when no iteration met it.
int iterations_to_relative_change(const std::vector<double>& energies, double tolerance);

/// First k ≥ 0 with E[k] ≤ (1 + fraction) · reference, or -1.
int iterations_to_within(const std::vector<double>& energies, double reference, double fraction);

/// Σ seconds[0..k-1]: the time of the first k iterations (0 for k ≤ 0).
double time_of_first(const std::vector<double>& seconds, int k);

/// The median (the mean of the middle two for an even count); 0 when empty.
double median_of(std::vector<double> values);

/// Median of seconds[1..] (iteration 1 is cold); seconds[0] when there is one; 0 when empty.
double warm_median(const std::vector<double>& seconds);

/// Element-wise sum of the parts of the per-iteration split. Sizes must match (else empty).
std::vector<double> sum_of(std::initializer_list<std::vector<double>> parts);

/// max over the mesh's edges of |e'| / |e| − 1 (edges of zero rest length are skipped).
/// rest, deformed: #V×3; F: #F×3.
double max_edge_strain(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed,
                       const Eigen::MatrixX3i& F);

}  // namespace arapedit::bench
