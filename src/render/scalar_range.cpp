#include "render/scalar_range.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace arapedit {

double robust_upper(const Eigen::VectorXd& values, double quantile, double floor) {
  std::vector<double> finite;
  finite.reserve(static_cast<std::size_t>(values.size()));
  for (Eigen::Index i = 0; i < values.size(); ++i)
    if (std::isfinite(values[i])) finite.push_back(values[i]);
  if (finite.empty()) return floor;
  const double q = std::clamp(std::isfinite(quantile) ? quantile : 1.0, 0.0, 1.0);
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(finite.size() - 1)));
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(k), finite.end());
  return std::max(finite[k], floor);
}

}  // namespace arapedit
