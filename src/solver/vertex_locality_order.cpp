#include "solver/vertex_locality_order.h"

#include <algorithm>
#include <cstdint>
#include <numeric>

namespace arapedit {
namespace {

constexpr int kBitsPerAxis = 10;  // a 1024³ grid: finer buys no locality a cache can see

// The 10 low bits of x spread to every third bit.
std::uint64_t spread_bits(std::uint64_t x) {
  x &= 0x3ff;
  x = (x | x << 16) & 0x30000ffULL;
  x = (x | x << 8) & 0x300f00fULL;
  x = (x | x << 4) & 0x30c30c3ULL;
  x = (x | x << 2) & 0x9249249ULL;
  return x;
}

// Sorts code << 32 | index keys whose indices increase in input order, by code and then index:
// least-significant-digit radix passes over the code's bits, stable, so equal codes keep their
// index order, as a comparison sort of the whole keys would give. Linear, where std::sort took
// most of the renumbering's time (×4: ~10 of 16 ms), and the renumbering is on the precompute's
// critical path.
void sort_by_code(std::vector<std::uint64_t>& keyed) {
  constexpr int kDigitBits = 10;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  std::vector<std::uint64_t> other(keyed.size());
  for (int shift = 32; shift < 32 + 3 * kBitsPerAxis; shift += kDigitBits) {
    std::vector<std::size_t> start(kBuckets + 1, 0);
    for (const std::uint64_t k : keyed) ++start[((k >> shift) & (kBuckets - 1)) + 1];
    for (std::size_t b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
    for (const std::uint64_t k : keyed) other[start[(k >> shift) & (kBuckets - 1)]++] = k;
    keyed.swap(other);
  }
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
      // Sorted as one integer each, the code above the vertex index: ties keep the caller's order.
      const double top = static_cast<double>((1u << kBitsPerAxis) - 1), scale = top / largest;
      std::vector<std::uint64_t> keyed(n);
      for (std::size_t v = 0; v < n; ++v) {
        std::uint64_t code = 0;
        for (int axis = 0; axis < 3; ++axis) {
          const double q = (V(static_cast<Eigen::Index>(v), axis) - low[axis]) * scale;
          code |= spread_bits(static_cast<std::uint64_t>(std::clamp(q, 0.0, top))) << axis;
        }
        keyed[v] = code << 32 | v;
      }
      sort_by_code(keyed);
      for (std::size_t i = 0; i < n; ++i) order.external_of[i] = static_cast<int>(keyed[i] & 0xffffffffULL);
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
