#include "ui/selection.h"

#include <algorithm>
#include <string>

#include "geometry/errors.h"

namespace arapedit::ui {

void Selection::check(int vertex) const {
  if (vertex < 0 || vertex >= size()) {
    throw InvalidInputError("selection: vertex " + std::to_string(vertex) +
                            " is outside [0, " + std::to_string(size()) + ")");
  }
}

bool Selection::contains(int vertex) const {
  check(vertex);
  return flags_[static_cast<std::size_t>(vertex)] != 0;
}

std::vector<int> Selection::indices() const {
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(count_));
  for (int v = 0; v < size(); ++v) {
    if (flags_[static_cast<std::size_t>(v)] != 0) out.push_back(v);
  }
  return out;
}

void Selection::apply(SelectionOp op, const std::vector<int>& vertices) {
  for (int v : vertices) check(v);  // all-or-nothing: validate before changing anything
  if (op == SelectionOp::replace) clear();
  const std::uint8_t value = op == SelectionOp::remove ? 0 : 1;
  for (int v : vertices) {
    std::uint8_t& flag = flags_[static_cast<std::size_t>(v)];
    if (flag != value) {
      count_ += value != 0 ? 1 : -1;
      flag = value;
    }
  }
}

void Selection::select_all() {
  std::fill(flags_.begin(), flags_.end(), std::uint8_t{1});
  count_ = size();
}

void Selection::clear() {
  std::fill(flags_.begin(), flags_.end(), std::uint8_t{0});
  count_ = 0;
}

void Selection::invert() {
  for (auto& flag : flags_) flag = flag != 0 ? 0 : 1;
  count_ = size() - count_;
}

namespace {

template <class Inside>
std::vector<int> vertices_in_region(const Eigen::MatrixX3d& V, const ScreenView& view,
                                    const VertexVisibility* visibility, Inside&& inside) {
  std::vector<int> out;
  for (int v = 0; v < V.rows(); ++v) {
    const ProjectedPoint p = view.project(V.row(v).transpose());
    if (!p.in_front || p.depth < -1.0 || p.depth > 1.0) continue;  // clipped away
    if (!inside(p.pixel)) continue;
    if (visibility != nullptr && !visibility->visible(v, view)) continue;
    out.push_back(v);
  }
  return out;
}

}  // namespace

std::vector<int> vertices_in_circle(const Eigen::MatrixX3d& V, const ScreenView& view,
                                    const Eigen::Vector2d& center, double radius,
                                    const VertexVisibility* visibility) {
  const double r2 = radius * radius;
  return vertices_in_region(V, view, visibility, [&](const Eigen::Vector2d& px) {
    return (px - center).squaredNorm() <= r2;
  });
}

std::vector<int> vertices_in_stroke(const Eigen::MatrixX3d& V, const ScreenView& view, const Eigen::Vector2d& from,
                                    const Eigen::Vector2d& to, double radius, const VertexVisibility* visibility) {
  const double r2 = radius * radius;
  const Eigen::Vector2d along = to - from;
  const double length2 = along.squaredNorm();
  return vertices_in_region(V, view, visibility, [&](const Eigen::Vector2d& px) {
    const double t = length2 > 0.0 ? std::clamp((px - from).dot(along) / length2, 0.0, 1.0) : 0.0;
    return (px - (from + t * along)).squaredNorm() <= r2;
  });
}

std::vector<int> vertices_in_box(const Eigen::MatrixX3d& V, const ScreenView& view,
                                 const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 const VertexVisibility* visibility) {
  const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  return vertices_in_region(V, view, visibility, [&](const Eigen::Vector2d& px) {
    return px.x() >= lo.x() && px.y() >= lo.y() && px.x() <= hi.x() && px.y() <= hi.y();
  });
}

}  // namespace arapedit::ui
