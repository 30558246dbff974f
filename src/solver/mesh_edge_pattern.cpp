#include "solver/mesh_edge_pattern.h"

#include <algorithm>

namespace arapedit {

SparsityPattern mesh_edge_pattern(int num_vertices, const Eigen::MatrixX3i& F) {
  SparsityPattern p;
  p.n = num_vertices;
  const std::size_t n = static_cast<std::size_t>(num_vertices);
  // Each triangle edge {a, b} goes to column min(a, b) as row max(a, b); an edge shared by two
  // triangles comes twice, which the per-column sort below removes. A fresh process pays a
  // page fault for every page it touches first, so this builds only the lower triangle.
  std::vector<int> start(n + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a != b) ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<int> rows(static_cast<std::size_t>(start[n]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (a != b) rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] = std::max(a, b);
    }
  // Compacted in place: a column's unique rows never run past its own start.
  p.column_start.assign(n + 1, 0);
  std::size_t out = 0;
  for (std::size_t v = 0; v < n; ++v) {
    auto begin = rows.begin() + start[v], end = rows.begin() + start[v + 1];
    std::sort(begin, end);
    end = std::unique(begin, end);
    out = static_cast<std::size_t>(std::copy(begin, end, rows.begin() + static_cast<std::ptrdiff_t>(out)) - rows.begin());
    p.column_start[v + 1] = static_cast<int>(out);
  }
  rows.resize(out);
  p.row = std::move(rows);
  return p;
}

}  // namespace arapedit
