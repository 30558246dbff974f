#include "geometry/mesh_topology.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace arapedit {
namespace {

std::uint64_t directed_edge_key(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

}  // namespace

bool is_closed_oriented(const Eigen::MatrixX3i& F) {
  if (F.rows() == 0) return false;
  std::vector<std::uint64_t> edges;
  edges.reserve(static_cast<std::size_t>(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b || a < 0 || b < 0) return false;
      edges.push_back(directed_edge_key(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  if (std::adjacent_find(edges.begin(), edges.end()) != edges.end()) return false;  // an edge used twice one way
  for (const std::uint64_t e : edges) {
    const auto reverse = (e << 32) | (e >> 32);
    if (!std::binary_search(edges.begin(), edges.end(), reverse)) return false;  // boundary or flipped face
  }
  return true;
}

bool is_closed_outward(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (!is_closed_oriented(F) || F.maxCoeff() >= V.rows()) return false;
  // Components by union-find over the faces' vertices.
  std::vector<int> parent(static_cast<std::size_t>(V.rows()));
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
      v = parent[static_cast<std::size_t>(v)];
    }
    return v;
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[static_cast<std::size_t>(find(F(f, k)))] = find(F(f, 0));
  // Six times each component's signed volume (divergence theorem), about its first vertex's
  // component root so large coordinates do not swamp small parts.
  std::vector<double> volume(parent.size(), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int root = find(F(f, 0));
    const Eigen::Vector3d o = V.row(root).transpose();
    const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - o, b = V.row(F(f, 1)).transpose() - o,
                          c = V.row(F(f, 2)).transpose() - o;
    volume[static_cast<std::size_t>(root)] += a.dot(b.cross(c));
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!(volume[static_cast<std::size_t>(find(F(f, 0)))] > 0.0)) return false;  // inward, flat or NaN
  return true;
}

}  // namespace arapedit
