#include "solver/cotan_weights.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

namespace arapedit {
namespace {

// cot of the angle between u and v. A near-zero sine means a zero-area triangle.
double bounded_cotangent(const Eigen::Vector3d& u, const Eigen::Vector3d& v, bool& degenerate) {
  const double cross = u.cross(v).norm();
  const double dot = u.dot(v);
  const double scale = u.norm() * v.norm();
  if (!(cross > 1e-12 * scale)) {  // also catches scale == 0 (coincident vertices)
    degenerate = true;
    return 0.0;
  }
  const double cot = dot / cross;
  if (std::abs(cot) > kMaxCotangent) {
    degenerate = true;
    return std::copysign(kMaxCotangent, cot);
  }
  return cot;
}

}  // namespace

TriangleCotangents triangle_cotangents(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  TriangleCotangents out;
  out.cot.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    bool degenerate = false;
    double cots[3];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p = V.row(F(f, c));
      const Eigen::Vector3d u = V.row(F(f, (c + 1) % 3)).transpose() - p;
      const Eigen::Vector3d v = V.row(F(f, (c + 2) % 3)).transpose() - p;
      cots[c] = bounded_cotangent(u, v, degenerate);
    }
    // A zero-area triangle carries no shape to preserve: it contributes nothing at all.
    const bool zero_area = cots[0] == 0.0 && cots[1] == 0.0 && cots[2] == 0.0;
    for (int c = 0; c < 3; ++c) out.cot(f, c) = zero_area ? 0.0 : cots[c];
    // A sliver (one angle ~0, the others fine) keeps its cotangents, the huge one bounded.
    if (degenerate) ++out.degenerate_triangles;
  }
  return out;
}

EdgeWeights cotan_edge_weights(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                               WeightPolicy policy) {
  const TriangleCotangents tc = triangle_cotangents(V, F);
  // Half-edge weights bucketed by their smaller vertex (a counting sort), then each bucket —
  // a vertex's few larger neighbours — sorted by the other end and summed per edge.
  struct HalfWeight {
    int j;
    double w;
  };
  const auto n = static_cast<std::size_t>(V.rows());
  std::vector<int> begin(n + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      if (a != b) ++begin[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  for (std::size_t v = 0; v < n; ++v) begin[v + 1] += begin[v];
  std::vector<HalfWeight> half(static_cast<std::size_t>(begin[n]));
  std::vector<int> cursor(begin.begin(), begin.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, (c + 1) % 3), b = F(f, (c + 2) % 3);
      if (a == b) continue;
      half[static_cast<std::size_t>(cursor[static_cast<std::size_t>(std::min(a, b))]++)] = {std::max(a, b), 0.5 * tc.cot(f, c)};
    }
  EdgeWeights out;
  out.degenerate_triangles = tc.degenerate_triangles;
  out.i.reserve(half.size() / 2 + 1);
  out.j.reserve(half.size() / 2 + 1);
  out.w.reserve(half.size() / 2 + 1);
  for (std::size_t v = 0; v < n; ++v) {
    const auto first = half.begin() + begin[v], last = half.begin() + begin[v + 1];
    std::sort(first, last, [](const HalfWeight& x, const HalfWeight& y) { return x.j < y.j; });
    for (auto it = first; it != last;) {
      const int j = it->j;
      double w = 0.0;
      for (; it != last && it->j == j; ++it) w += it->w;
      if (policy == WeightPolicy::clamped && w < 0.0) {
        w = 0.0;
        ++out.clamped;
      }
      out.i.push_back(static_cast<int>(v));
      out.j.push_back(j);
      out.w.push_back(w);
    }
  }
  return out;
}

}  // namespace arapedit
