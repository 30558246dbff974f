#include "ui/triangle_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "geometry/errors.h"

namespace arapedit::ui {

namespace {

constexpr int kLeafSize = 4;

float round_down(double x) {
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}
float round_up(double x) {
  const auto f = static_cast<float>(x);
  return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity())
                                    : f;
}

}  // namespace

std::optional<TriangleHit> intersect_ray_triangle(const Ray& ray, const Eigen::Vector3d& a,
                                                  const Eigen::Vector3d& b,
                                                  const Eigen::Vector3d& c, double t_min,
                                                  double t_max) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = ray.direction.cross(e2);
  const double det = e1.dot(p);
  // Relative test: a parallel ray or a zero-area triangle gives det ≈ 0 against |e1||e2|.
  const double scale = e1.squaredNorm() * e2.squaredNorm();
  if (!(det * det > 1e-24 * scale) || scale == 0.0) return std::nullopt;
  const double inv_det = 1.0 / det;
  const Eigen::Vector3d s = ray.origin - a;
  const double u = s.dot(p) * inv_det;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = ray.direction.dot(q) * inv_det;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) * inv_det;
  if (!(t >= t_min && t <= t_max)) return std::nullopt;
  TriangleHit hit;
  hit.t = t;
  hit.u = u;
  hit.v = v;
  // det = (e1 × e2)·(−d)... sign: det = e1·(d × e2) = −d·(e1 × e2); front when the normal faces −d.
  hit.front_facing = det > 0.0;
  return hit;
}

TriangleBvh::TriangleBvh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) : V_(V), F_(F) {
  if (F_.rows() > 0 && (F_.minCoeff() < 0 || F_.maxCoeff() >= V_.rows())) {
    throw InvalidInputError("TriangleBvh: a face index is outside [0, " +
                            std::to_string(V_.rows()) + ")");
  }
  build();
}

void TriangleBvh::fit_leaf(Node& node) const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (int k = node.first; k < node.first + node.count; ++k) {
    const int f = order_[static_cast<std::size_t>(k)];
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d p = V_.row(F_(f, j)).transpose();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  for (int a = 0; a < 3; ++a) {
    node.lo[a] = round_down(lo[a]);
    node.hi[a] = round_up(hi[a]);
  }
}

void TriangleBvh::build() {
  nodes_.clear();
  const int nf = static_cast<int>(F_.rows());
  order_.resize(static_cast<std::size_t>(nf));
  if (nf == 0) return;
  // Each triangle's centroid travels with its index, so the median splits below move
  // contiguous 16-byte items instead of chasing order_ → centroid for every comparison (5.5M
  // triangles: 4.7 → 3.8 s).
  struct Item {
    float c[3];
    std::int32_t face;
  };
  std::vector<Item> items(static_cast<std::size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d c = (V_.row(F_(f, 0)) + V_.row(F_(f, 1)) + V_.row(F_(f, 2))).transpose() / 3.0;
    items[static_cast<std::size_t>(f)] = Item{{static_cast<float>(c.x()), static_cast<float>(c.y()),
                                               static_cast<float>(c.z())}, f};
  }
  nodes_.reserve(static_cast<std::size_t>(2 * (nf / kLeafSize + 1)));
  nodes_.push_back(Node{{}, {}, 0, nf});
  // Split nodes breadth-agnostically with an explicit work list; children are allocated as a
  // pair, always after their parent, so refit can sweep the array backwards.
  std::vector<int> work = {0};
  while (!work.empty()) {
    const int index = work.back();
    work.pop_back();
    const int first = nodes_[static_cast<std::size_t>(index)].first;
    const int count = nodes_[static_cast<std::size_t>(index)].count;
    if (count <= kLeafSize) continue;
    const auto begin = items.begin() + first, end = begin + count;
    float lo[3] = {begin->c[0], begin->c[1], begin->c[2]}, hi[3] = {lo[0], lo[1], lo[2]};
    for (auto it = begin; it != end; ++it) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], it->c[a]);
        hi[a] = std::max(hi[a], it->c[a]);
      }
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    }
    const int half = count / 2;
    std::nth_element(begin, begin + half, end, [axis](const Item& x, const Item& y) { return x.c[axis] < y.c[axis]; });
    const auto left = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back(Node{{}, {}, first, half});
    nodes_.push_back(Node{{}, {}, first + half, count - half});
    nodes_[static_cast<std::size_t>(index)].first = left;
    nodes_[static_cast<std::size_t>(index)].count = 0;
    work.push_back(left);
    work.push_back(left + 1);
  }
  for (int k = 0; k < nf; ++k) order_[static_cast<std::size_t>(k)] = items[static_cast<std::size_t>(k)].face;
  refit(V_);
}

void TriangleBvh::refit(const Eigen::MatrixX3d& V) {
  if (V.rows() != V_.rows()) {
    throw InvalidInputError("TriangleBvh::refit: expected " + std::to_string(V_.rows()) +
                            " vertices, got " + std::to_string(V.rows()));
  }
  if (&V != &V_) V_ = V;
  for (std::size_t i = nodes_.size(); i-- > 0;) {
    Node& node = nodes_[i];
    if (node.count > 0) {
      fit_leaf(node);
    } else {
      const Node& l = nodes_[static_cast<std::size_t>(node.first)];
      const Node& r = nodes_[static_cast<std::size_t>(node.first) + 1];
      for (int a = 0; a < 3; ++a) {
        node.lo[a] = std::min(l.lo[a], r.lo[a]);
        node.hi[a] = std::max(l.hi[a], r.hi[a]);
      }
    }
  }
}

template <class Visit>
void TriangleBvh::traverse(const Ray& ray, double t_max, Visit&& visit) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3d inv = ray.direction.cwiseInverse();
  // Slab test; returns the entry distance or +inf when the box is missed within [0, t_max].
  auto enter = [&](const Node& n, double limit) {
    double t0 = 0.0, t1 = limit;
    for (int a = 0; a < 3; ++a) {
      double ta = (static_cast<double>(n.lo[a]) - ray.origin[a]) * inv[a];
      double tb = (static_cast<double>(n.hi[a]) - ray.origin[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      // NaN (0·inf for a ray lying in a slab plane) must not cull the box: keep the bounds.
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
      if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
  };
  std::array<std::pair<std::int32_t, double>, 128> stack{};
  int top = 0;
  const double root_entry = enter(nodes_[0], t_max);
  if (root_entry == std::numeric_limits<double>::infinity()) return;
  stack[static_cast<std::size_t>(top++)] = {0, root_entry};
  while (top > 0) {
    const auto [index, entry] = stack[static_cast<std::size_t>(--top)];
    if (entry > t_max) continue;
    const Node& node = nodes_[static_cast<std::size_t>(index)];
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        if (visit(order_[static_cast<std::size_t>(k)], t_max)) return;
      }
      continue;
    }
    const std::int32_t l = node.first, r = node.first + 1;
    double tl = enter(nodes_[static_cast<std::size_t>(l)], t_max);
    double tr = enter(nodes_[static_cast<std::size_t>(r)], t_max);
    const bool hit_l = tl != std::numeric_limits<double>::infinity();
    const bool hit_r = tr != std::numeric_limits<double>::infinity();
    if (top + 2 > static_cast<int>(stack.size())) {
      // Unreachable for median-split trees of any practical size (depth ≤ log2 F + 1).
      throw InvalidInputError("TriangleBvh: traversal stack overflow");
    }
    if (hit_l && hit_r) {
      // Push the farther child first so the nearer one is visited first.
      if (tl <= tr) {
        stack[static_cast<std::size_t>(top++)] = {r, tr};
        stack[static_cast<std::size_t>(top++)] = {l, tl};
      } else {
        stack[static_cast<std::size_t>(top++)] = {l, tl};
        stack[static_cast<std::size_t>(top++)] = {r, tr};
      }
    } else if (hit_l) {
      stack[static_cast<std::size_t>(top++)] = {l, tl};
    } else if (hit_r) {
      stack[static_cast<std::size_t>(top++)] = {r, tr};
    }
  }
}

std::optional<TriangleHit> TriangleBvh::closest_hit(const Ray& ray, FaceFilter filter,
                                                    double t_max) const {
  std::optional<TriangleHit> best;
  traverse(ray, t_max, [&](std::int32_t f, double& limit) {
    const auto hit = intersect_ray_triangle(ray, V_.row(F_(f, 0)).transpose(),
                                            V_.row(F_(f, 1)).transpose(),
                                            V_.row(F_(f, 2)).transpose(), 0.0, limit);
    if (hit && (filter == FaceFilter::any || hit->front_facing)) {
      best = *hit;
      best->face = f;
      limit = hit->t;
    }
    return false;
  });
  return best;
}

bool TriangleBvh::any_hit(const Ray& ray, FaceFilter filter, double t_min, double t_max) const {
  bool found = false;
  traverse(ray, t_max, [&](std::int32_t f, double& limit) {
    const auto hit = intersect_ray_triangle(ray, V_.row(F_(f, 0)).transpose(),
                                            V_.row(F_(f, 1)).transpose(),
                                            V_.row(F_(f, 2)).transpose(), t_min, limit);
    found = hit && (filter == FaceFilter::any || hit->front_facing);
    return found;
  });
  return found;
}

}  // namespace arapedit::ui
