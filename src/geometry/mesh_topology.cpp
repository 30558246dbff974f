#include "geometry/mesh_topology.h"

#include <algorithm>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/disjoint_sets.h"

namespace arapedit {

bool is_closed_oriented(const Eigen::MatrixX3i& F) {
  if (F.rows() == 0) return false;
  int num_vertices = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if (a == b || a < 0 || b < 0) return false;
      num_vertices = std::max(num_vertices, a + 1);
    }
  }
  // Directed edges bucketed by their tail (a counting sort, O(#F)), each vertex's heads then
  // sorted: a global sort of the 3·#F edges took 4.4 s on a 5.5M-triangle mesh, these short
  // per-vertex sorts stay O(#F log valence) even for a hostile fan around one vertex.
  const auto nv = static_cast<std::size_t>(num_vertices);
  std::vector<int> begin(nv + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++begin[static_cast<std::size_t>(F(f, k)) + 1];
  for (std::size_t v = 0; v < nv; ++v) begin[v + 1] += begin[v];
  std::vector<int> head(static_cast<std::size_t>(begin[nv]));
  std::vector<int> fill(begin.begin(), begin.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) head[static_cast<std::size_t>(fill[static_cast<std::size_t>(F(f, k))]++)] = F(f, (k + 1) % 3);
  auto out_of = [&](int v) {
    return std::pair(head.begin() + begin[static_cast<std::size_t>(v)], head.begin() + begin[static_cast<std::size_t>(v) + 1]);
  };
  for (int v = 0; v < num_vertices; ++v) {
    const auto [first, last] = out_of(v);
    std::sort(first, last);
    if (std::adjacent_find(first, last) != last) return false;  // an edge used twice one way
  }
  for (int a = 0; a < num_vertices; ++a) {
    const auto [first, last] = out_of(a);
    for (auto it = first; it != last; ++it) {
      const auto [rfirst, rlast] = out_of(*it);
      if (!std::binary_search(rfirst, rlast, a)) return false;  // no b→a: a boundary or a flipped face
    }
  }
  return true;
}

bool is_closed_outward(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  if (!is_closed_oriented(F) || F.maxCoeff() >= V.rows()) return false;
  // Components by union-find over the faces' vertices.
  DisjointSets sets(static_cast<int>(V.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 1; k < 3; ++k) sets.unite(F(f, 0), F(f, k));
  auto find = [&](int v) { return sets.find(v); };
  // Six times each component's signed volume (divergence theorem), about its first vertex's
  // component root so large coordinates do not swamp small parts.
  std::vector<double> volume(static_cast<std::size_t>(V.rows()), 0.0);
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
