#include "solver/vertex_locality_order.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace arapedit {
namespace {

// The 21 low bits of x spread to every third bit.
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

VertexOrder morton_vertex_order(const Eigen::MatrixX3d& V) {
  const auto n = static_cast<std::size_t>(V.rows());
  VertexOrder order;
  order.external_of.resize(n);
  std::iota(order.external_of.begin(), order.external_of.end(), 0);
  if (n > 1) {
    const Eigen::RowVector3d low = V.colwise().minCoeff(), extent = V.colwise().maxCoeff() - low;
    const double largest = extent.maxCoeff();
    if (largest > 0.0) {
      const double scale = static_cast<double>((1u << 21) - 1) / largest;
      std::vector<std::uint64_t> code(n);
      for (std::size_t v = 0; v < n; ++v) {
        std::uint64_t key = 0;
        for (int axis = 0; axis < 3; ++axis) {
          const double q = (V(static_cast<Eigen::Index>(v), axis) - low[axis]) * scale;
          key |= spread_bits(static_cast<std::uint64_t>(std::clamp(q, 0.0, scale * largest))) << axis;
        }
        code[v] = key;
      }
      std::stable_sort(order.external_of.begin(), order.external_of.end(),
                       [&](int a, int b) { return code[static_cast<std::size_t>(a)] < code[static_cast<std::size_t>(b)]; });
    }
  }
  order.internal_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) order.internal_of[static_cast<std::size_t>(order.external_of[i])] = static_cast<int>(i);
  return order;
}

Mesh reordered_mesh(const Mesh& mesh, const VertexOrder& order) {
  Mesh out;
  out.V = rows_to_internal<Eigen::MatrixX3d>(mesh.V, order);
  // Counting sort of the triangles by their lowest new vertex (stable: ties keep file order).
  const auto n = static_cast<std::size_t>(mesh.V.rows());
  std::vector<int> start(n + 1, 0);
  std::vector<int> lowest(static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    int m = order.internal_of[static_cast<std::size_t>(mesh.F(f, 0))];
    for (int c = 1; c < 3; ++c) m = std::min(m, order.internal_of[static_cast<std::size_t>(mesh.F(f, c))]);
    lowest[static_cast<std::size_t>(f)] = m;
    ++start[static_cast<std::size_t>(m) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  out.F.resize(mesh.F.rows(), 3);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int row = start[static_cast<std::size_t>(lowest[static_cast<std::size_t>(f)])]++;
    for (int c = 0; c < 3; ++c) out.F(row, c) = order.internal_of[static_cast<std::size_t>(mesh.F(f, c))];
  }
  return out;
}

}  // namespace arapedit
