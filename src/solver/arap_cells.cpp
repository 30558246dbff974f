#include "solver/arap_cells.h"

#include <algorithm>

namespace arapedit {

ArapCells make_cells(const Eigen::MatrixX3d& rest, const CellEdgeLists& lists) {
  ArapCells cells;
  const int num_cells = static_cast<int>(lists.cell_begin.size()) - 1;
  cells.num_vertices = static_cast<int>(rest.rows());
  cells.rest = rest;
  cells.cell_begin.assign(static_cast<std::size_t>(num_cells) + 1, 0);
  cells.rest_energy.assign(static_cast<std::size_t>(num_cells), 0.0);
  cells.edges.reserve(lists.a.size());
  for (int c = 0; c < num_cells; ++c) {
    for (int k = lists.cell_begin[static_cast<std::size_t>(c)]; k < lists.cell_begin[static_cast<std::size_t>(c) + 1]; ++k) {
      const double w = lists.w[static_cast<std::size_t>(k)];
      if (w == 0.0) continue;
      CellEdge e;
      e.a = lists.a[static_cast<std::size_t>(k)];
      e.b = lists.b[static_cast<std::size_t>(k)];
      e.w = w;
      double rest_sq = 0.0;
      for (int d = 0; d < 3; ++d) {
        const double diff = rest(e.a, d) - rest(e.b, d);
        rest_sq += diff * diff;
      }
      cells.rest_energy[static_cast<std::size_t>(c)] += w * rest_sq;
      cells.edges.push_back(e);
    }
    cells.cell_begin[static_cast<std::size_t>(c) + 1] = static_cast<int>(cells.edges.size());
  }
  // Incidences grouped by vertex (counting sort): b_a += R_c w e, b_b −= R_c w e. A vertex
  // gathers R_c once per distinct cell, so same-cell incidences are merged on the way (for the
  // spokes energy this halves the RHS work: b_i = R_i Σ_j w e_ij + Σ_j R_j w e_ij). Cells are
  // visited in order, so a vertex's incidences of one cell arrive together: comparing with the
  // vertex's last cell is enough to merge them. The merged ones are counted first and written
  // in place: a buffer for the unmerged ones cost the ×4 precompute ~66 MB of first touches.
  const auto n = static_cast<std::size_t>(cells.num_vertices);
  std::vector<int> last_cell(n, -1), rhs_count(n + 1, 0);
  auto count = [&](int v, int c) {
    if (last_cell[static_cast<std::size_t>(v)] == c) return;
    last_cell[static_cast<std::size_t>(v)] = c;
    ++rhs_count[static_cast<std::size_t>(v) + 1];
  };
  for (int c = 0; c < num_cells; ++c)
    for (int k = cells.cell_begin[static_cast<std::size_t>(c)]; k < cells.cell_begin[static_cast<std::size_t>(c) + 1]; ++k) {
      count(cells.edges[static_cast<std::size_t>(k)].a, c);
      count(cells.edges[static_cast<std::size_t>(k)].b, c);
    }
  for (std::size_t v = 1; v < rhs_count.size(); ++v) rhs_count[v] += rhs_count[v - 1];
  cells.rhs_begin = rhs_count;
  cells.rhs.resize(static_cast<std::size_t>(rhs_count.back()));
  std::vector<int> cursor(rhs_count.begin(), rhs_count.end() - 1);
  auto add = [&](int v, int c, const double* we, double sign) {
    const int begin = cells.rhs_begin[static_cast<std::size_t>(v)];
    int& end = cursor[static_cast<std::size_t>(v)];
    if (end > begin && cells.rhs[static_cast<std::size_t>(end) - 1].cell == c) {
      for (int d = 0; d < 3; ++d) cells.rhs[static_cast<std::size_t>(end) - 1].v[d] += sign * we[d];
      return;
    }
    RhsIncidence& inc = cells.rhs[static_cast<std::size_t>(end++)];
    inc.cell = c;
    for (int d = 0; d < 3; ++d) inc.v[d] = sign * we[d];
  };
  for (int c = 0; c < num_cells; ++c)
    for (int k = cells.cell_begin[static_cast<std::size_t>(c)]; k < cells.cell_begin[static_cast<std::size_t>(c) + 1]; ++k) {
      const CellEdge& e = cells.edges[static_cast<std::size_t>(k)];
      const Eigen::Vector3d we = cells.weighted_rest_edge(e);
      add(e.a, c, we.data(), 1.0);
      add(e.b, c, we.data(), -1.0);
    }
  return cells;
}

ArapCells make_cells(const Eigen::MatrixX3d& rest, int num_cells,
                     const std::vector<std::vector<std::pair<std::pair<int, int>, double>>>& cell_edges) {
  CellEdgeLists lists;
  for (int c = 0; c < num_cells; ++c) {
    for (const auto& [ab, w] : cell_edges[static_cast<std::size_t>(c)]) lists.add(ab.first, ab.second, w);
    lists.end_cell();
  }
  return make_cells(rest, lists);
}

Eigen::SparseMatrix<double> ArapCells::system_matrix() const {
  // Assembled straight into the matrix's own compressed arrays: each column's diagonal first,
  // summed in place, then its off-diagonal terms (two per edge) placed, and each column sorted
  // and merged leftwards. No separate buffer of terms: on ×4 that was 66 MB of first touches,
  // which in a fresh process cost more than the assembly's arithmetic.
  const auto n = static_cast<std::size_t>(num_vertices);
  std::vector<int> begin(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) begin[v + 1] = 1;  // the diagonal
  for (const CellEdge& e : edges) {
    ++begin[static_cast<std::size_t>(e.a) + 1];
    ++begin[static_cast<std::size_t>(e.b) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) begin[v + 1] += begin[v];
  Eigen::SparseMatrix<double> L(num_vertices, num_vertices);
  L.resizeNonZeros(static_cast<Eigen::Index>(begin[n]));
  int* row = L.innerIndexPtr();
  double* value = L.valuePtr();
  std::vector<int> cursor(n);
  for (std::size_t v = 0; v < n; ++v) {
    row[begin[v]] = static_cast<int>(v);
    value[begin[v]] = 0.0;
    cursor[v] = begin[v] + 1;
  }
  for (const CellEdge& e : edges) {
    const auto a = static_cast<std::size_t>(e.a), b = static_cast<std::size_t>(e.b);
    value[begin[a]] += e.w;
    value[begin[b]] += e.w;
    row[cursor[a]] = e.b, value[cursor[a]++] = -e.w;
    row[cursor[b]] = e.a, value[cursor[b]++] = -e.w;
  }
  // Sort each column by row, merge duplicates, and move it down to where the previous merged
  // column ended. A one-ring's worth takes an insertion sort; the long columns of large r-ring
  // cells (15,000 terms at r = 32 on the cactus: 77 s by insertion) a stable sort. Both are
  // stable, so duplicates are summed in the same order either way.
  int* outer = L.outerIndexPtr();
  int out = 0;
  std::vector<std::pair<int, double>> long_column;
  for (std::size_t col = 0; col < n; ++col) {
    const int first = begin[col], last = begin[col + 1];
    if (last - first > 64) {
      long_column.clear();
      for (int i = first; i < last; ++i) long_column.emplace_back(row[i], value[i]);
      std::stable_sort(long_column.begin(), long_column.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      for (int i = first; i < last; ++i)
        row[i] = long_column[static_cast<std::size_t>(i - first)].first,
        value[i] = long_column[static_cast<std::size_t>(i - first)].second;
    } else {
      for (int i = first + 1; i < last; ++i) {
        const int r = row[i];
        const double x = value[i];
        int k = i;
        for (; k > first && row[k - 1] > r; --k) row[k] = row[k - 1], value[k] = value[k - 1];
        row[k] = r, value[k] = x;
      }
    }
    outer[col] = out;
    for (int i = first; i < last;) {
      const int r = row[i];
      double sum = 0.0;
      for (; i < last && row[i] == r; ++i) sum += value[i];
      row[out] = r, value[out] = sum;
      ++out;
    }
  }
  outer[n] = out;
  L.resizeNonZeros(out);
  L.data().squeeze();  // the merged half of the terms' room back (the matrix lives as long as the solver)
  return L;
}

}  // namespace arapedit
