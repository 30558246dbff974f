#include "solver/mesh_edge_pattern.h"

#include <algorithm>

namespace arapedit {

SparsityPattern mesh_edge_pattern(int num_vertices, const Eigen::MatrixX3i& F) {
  SparsityPattern p;
  p.n = num_vertices;
  const std::size_t n = static_cast<std::size_t>(num_vertices);
  // Each triangle names each of its vertices' two neighbours once; shared edges repeat, which
  // the per-column sort below removes.
  std::vector<int> count(n + 1, 1);  // the diagonal
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) count[static_cast<std::size_t>(F(f, c))] += 2;
  std::vector<int> start(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) start[v + 1] = start[v] + count[v];
  std::vector<int> rows(static_cast<std::size_t>(start[n]));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::size_t v = 0; v < n; ++v) rows[static_cast<std::size_t>(fill[v]++)] = static_cast<int>(v);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::size_t v = static_cast<std::size_t>(F(f, c));
      rows[static_cast<std::size_t>(fill[v]++)] = F(f, (c + 1) % 3);
      rows[static_cast<std::size_t>(fill[v]++)] = F(f, (c + 2) % 3);
    }
  p.column_start.assign(n + 1, 0);
  p.row.reserve(rows.size() / 4 + n);
  for (std::size_t v = 0; v < n; ++v) {
    auto begin = rows.begin() + start[v], end = rows.begin() + start[v + 1];
    std::sort(begin, end);
    end = std::unique(begin, end);
    // The lower triangle only: the analysis reads no more, and copies what it is given.
    p.row.insert(p.row.end(), std::lower_bound(begin, end, static_cast<int>(v)), end);
    p.column_start[v + 1] = static_cast<int>(p.row.size());
  }
  return p;
}

}  // namespace arapedit
