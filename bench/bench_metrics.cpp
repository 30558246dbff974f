#include "bench/bench_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arapedit::bench {

int iterations_to_relative_change(const std::vector<double>& energies, double tolerance) {
  for (std::size_t k = 1; k < energies.size(); ++k) {
    if (std::abs(energies[k - 1] - energies[k]) <= tolerance * energies[k - 1]) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

int iterations_to_within(const std::vector<double>& energies, double reference, double fraction) {
  for (std::size_t k = 0; k < energies.size(); ++k) {
    if (energies[k] <= (1.0 + fraction) * reference) return static_cast<int>(k);
  }
  return -1;
}

double time_of_first(const std::vector<double>& seconds, int k) {
  double t = 0.0;
  for (int i = 0; i < k && i < static_cast<int>(seconds.size()); ++i) t += seconds[static_cast<std::size_t>(i)];
  return t;
}

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  return values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
}

double warm_median(const std::vector<double>& seconds) {
  if (seconds.size() <= 1) return median_of(seconds);
  return median_of(std::vector<double>(seconds.begin() + 1, seconds.end()));
}

std::vector<double> sum_of(std::initializer_list<std::vector<double>> parts) {
  if (parts.size() == 0) return {};
  const std::size_t n = parts.begin()->size();
  std::vector<double> s(n, 0.0);
  for (const std::vector<double>& part : parts) {
    if (part.size() != n) return {};
    for (std::size_t i = 0; i < n; ++i) s[i] += part[i];
  }
  return s;
}

double max_edge_strain(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& deformed,
                       const Eigen::MatrixX3i& F) {
  if (rest.rows() != deformed.rows()) return std::numeric_limits<double>::quiet_NaN();
  double worst = -1.0;  // each edge is seen from both faces; max makes that harmless
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      const double l0 = (rest.row(a) - rest.row(b)).norm();
      if (!(l0 > 0.0)) continue;
      worst = std::max(worst, (deformed.row(a) - deformed.row(b)).norm() / l0 - 1.0);
    }
  }
  return worst;
}

}  // namespace arapedit::bench
