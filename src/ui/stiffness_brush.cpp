#include "ui/stiffness_brush.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace arapedit::ui {
namespace {

void check(const StiffnessBrush& b) {
  if (!(b.radius > 0.0) || !std::isfinite(b.radius))
    throw InvalidInputError("stiffness brush: radius must be > 0 pixels");
  if (!(b.falloff >= 0.0 && b.falloff <= 1.0)) throw InvalidInputError("stiffness brush: falloff must be in [0, 1]");
  if (!(b.strength >= 0.0 && b.strength <= 1.0))
    throw InvalidInputError("stiffness brush: strength must be in [0, 1]");
  if (!(b.low > 0.0 && b.low < 1.0 && b.high > 1.0 && std::isfinite(b.high)))
    throw InvalidInputError("stiffness brush: limits must satisfy 0 < low < 1 < high");
}

}  // namespace

double stiffness_brush_weight(const StiffnessBrush& brush, double d) {
  if (!(d >= 0.0) || d > brush.radius) return 0.0;
  const double inner = (1.0 - brush.falloff) * brush.radius;
  if (d <= inner) return brush.strength;
  const double t = (d - inner) / (brush.radius - inner);  // 0 at the inner circle, 1 at the rim
  return brush.strength * (1.0 - t * t * (3.0 - 2.0 * t));
}

int apply_stiffness_dab(std::vector<double>& stiffness, const Eigen::MatrixX3d& V, const ScreenView& view,
                        const Eigen::Vector2d& center, const StiffnessBrush& brush, bool lower,
                        const VertexVisibility* visibility) {
  check(brush);
  const auto n = static_cast<std::size_t>(V.rows());
  if (stiffness.empty()) stiffness.assign(n, 1.0);
  if (stiffness.size() != n)
    throw InvalidInputError("stiffness brush: " + std::to_string(stiffness.size()) + " stiffness values for " +
                            std::to_string(n) + " vertices");
  const double goal = std::log(lower ? brush.low : brush.high);
  const double lo = std::log(brush.low), hi = std::log(brush.high);
  int changed = 0;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const ProjectedPoint p = view.project(V.row(v).transpose());
    if (!p.in_front) continue;
    const double w = stiffness_brush_weight(brush, (p.pixel - center).norm());
    if (w <= 0.0) continue;
    if (visibility && !visibility->visible(static_cast<int>(v), view)) continue;
    double& k = stiffness[static_cast<std::size_t>(v)];
    const double log_k = std::clamp(std::log(k), lo, hi);
    const double next = std::exp(log_k + w * (goal - log_k));
    if (next != k) {
      k = next;
      ++changed;
    }
  }
  return changed;
}

Eigen::VectorXd stiffness_display_values(const std::vector<double>& stiffness, int num_vertices,
                                         const StiffnessBrush& brush) {
  const double lo = std::log(brush.low), hi = std::log(brush.high);
  Eigen::VectorXd t = Eigen::VectorXd::Constant(num_vertices, (0.0 - lo) / (hi - lo));
  for (int v = 0; v < num_vertices && v < static_cast<int>(stiffness.size()); ++v) {
    const double k = stiffness[static_cast<std::size_t>(v)];
    t[v] = k > 0.0 ? std::clamp((std::log(k) - lo) / (hi - lo), 0.0, 1.0) : 0.0;
  }
  return t;
}

bool stiffness_is_uniform(const std::vector<double>& stiffness) {
  return std::all_of(stiffness.begin(), stiffness.end(), [](double k) { return k == 1.0; });
}

}  // namespace arapedit::ui
