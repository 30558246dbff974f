#include "ui/stiffness_brush.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "geometry/errors.h"

namespace arapedit::ui {
namespace {

void check(const BrushFootprint& b, const char* kind) {
  const std::string name(kind);
  if (!(b.radius > 0.0) || !std::isfinite(b.radius)) throw InvalidInputError(name + " brush: radius must be > 0 pixels");
  if (!(b.falloff >= 0.0 && b.falloff <= 1.0)) throw InvalidInputError(name + " brush: falloff must be in [0, 1]");
  if (!(b.strength >= 0.0 && b.strength <= 1.0)) throw InvalidInputError(name + " brush: strength must be in [0, 1]");
}

void check(const StiffnessBrush& b) {
  check(static_cast<const BrushFootprint&>(b), "stiffness");
  if (!(b.low > 0.0 && b.low < 1.0 && b.high > 1.0 && std::isfinite(b.high)))
    throw InvalidInputError("stiffness brush: limits must satisfy 0 < low < 1 < high");
}

void check(const RingRadiusBrush& b) {
  check(static_cast<const BrushFootprint&>(b), "ring radius");
  if (b.max_radius < 1) throw InvalidInputError("ring radius brush: max_radius must be >= 1");
  if (b.value < 1 || b.value > b.max_radius)
    throw InvalidInputError("ring radius brush: value must be in [1, max_radius = " + std::to_string(b.max_radius) +
                            "], got " + std::to_string(b.value));
}

void check_size(std::size_t values, std::size_t vertices, const char* what) {
  if (values != vertices)
    throw InvalidInputError(std::string(what) + ": " + std::to_string(values) + " values for " +
                            std::to_string(vertices) + " vertices");
}

int rounded(double r) { return std::max(1, static_cast<int>(std::lround(r))); }

}  // namespace

double brush_weight(const BrushFootprint& brush, double d) {
  if (!(d >= 0.0) || d > brush.radius) return 0.0;
  const double inner = (1.0 - brush.falloff) * brush.radius;
  if (d <= inner) return brush.strength;
  const double t = (d - inner) / (brush.radius - inner);  // 0 at the inner circle, 1 at the rim
  return brush.strength * (1.0 - t * t * (3.0 - 2.0 * t));
}

std::vector<BrushHit> vertices_under_brush(const Eigen::MatrixX3d& V, const ScreenView& view,
                                           const Eigen::Vector2d& center, const BrushFootprint& brush,
                                           const VertexVisibility* visibility) {
  check(brush, "paint");
  std::vector<BrushHit> hits;
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const ProjectedPoint p = view.project(V.row(v).transpose());
    if (!p.in_front) continue;
    const double w = brush_weight(brush, (p.pixel - center).norm());
    if (w <= 0.0) continue;
    // The visibility ray cast is the costly test: only for vertices the circle covers.
    if (visibility && !visibility->visible(static_cast<int>(v), view)) continue;
    hits.push_back({static_cast<int>(v), w});
  }
  return hits;
}

int apply_stiffness_dab(std::vector<double>& stiffness, const Eigen::MatrixX3d& V, const ScreenView& view,
                        const Eigen::Vector2d& center, const StiffnessBrush& brush, bool lower,
                        const VertexVisibility* visibility) {
  check(brush);
  const auto n = static_cast<std::size_t>(V.rows());
  if (stiffness.empty()) stiffness.assign(n, 1.0);
  check_size(stiffness.size(), n, "stiffness brush");
  const double goal = std::log(lower ? brush.low : brush.high);
  const double lo = std::log(brush.low), hi = std::log(brush.high);
  int changed = 0;
  for (const BrushHit& h : vertices_under_brush(V, view, center, brush, visibility)) {
    double& k = stiffness[static_cast<std::size_t>(h.vertex)];
    const double log_k = std::clamp(std::log(k), lo, hi);
    const double next = std::exp(log_k + h.weight * (goal - log_k));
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

std::vector<double> ring_radius_working(const std::vector<int>& vertex_r, int default_r, int num_vertices) {
  if (vertex_r.empty()) return std::vector<double>(static_cast<std::size_t>(std::max(num_vertices, 0)), std::max(default_r, 1));
  check_size(vertex_r.size(), static_cast<std::size_t>(std::max(num_vertices, 0)), "vertex_ring_radius");
  return {vertex_r.begin(), vertex_r.end()};
}

int apply_ring_radius_dab(std::vector<double>& working, const Eigen::MatrixX3d& V, const ScreenView& view,
                          const Eigen::Vector2d& center, const RingRadiusBrush& brush, bool lower,
                          const VertexVisibility* visibility) {
  check(brush);
  check_size(working.size(), static_cast<std::size_t>(V.rows()), "ring radius brush");
  const double goal = lower ? 1.0 : static_cast<double>(brush.value);
  int changed = 0;
  for (const BrushHit& h : vertices_under_brush(V, view, center, brush, visibility)) {
    double& r = working[static_cast<std::size_t>(h.vertex)];
    // A plain stroke only raises (a vertex above the brush value keeps its r); Shift only lowers.
    if (lower ? r <= goal : r >= goal) continue;
    const int before = rounded(r);
    r += h.weight * (goal - r);
    // Within half a step of the goal: land on it, so a held stroke reaches the value exactly.
    if (std::abs(goal - r) < 0.5) r = goal;
    if (rounded(r) != before) ++changed;
  }
  return changed;
}

std::vector<int> ring_radius_from_working(const std::vector<double>& working, int default_r) {
  std::vector<int> r(working.size());
  bool uniform = true;
  for (std::size_t v = 0; v < working.size(); ++v) {
    r[v] = std::isfinite(working[v]) ? rounded(working[v]) : std::max(default_r, 1);
    uniform = uniform && r[v] == default_r;
  }
  if (uniform) r.clear();
  return r;
}

Eigen::VectorXd ring_radius_display_values(const std::vector<int>& vertex_r, int default_r, int num_vertices) {
  Eigen::VectorXd t = Eigen::VectorXd::Constant(std::max(num_vertices, 0), static_cast<double>(default_r));
  for (int v = 0; v < num_vertices && v < static_cast<int>(vertex_r.size()); ++v)
    t[v] = static_cast<double>(vertex_r[static_cast<std::size_t>(v)]);
  return t;
}

int ring_radius_painted_count(const std::vector<int>& vertex_r, int default_r) {
  return static_cast<int>(std::count_if(vertex_r.begin(), vertex_r.end(), [&](int r) { return r != default_r; }));
}

}  // namespace arapedit::ui
