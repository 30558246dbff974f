// The cell structure every energy variant builds on: the global step's matrix and the merged
// right-hand-side incidences, against their definitions assembled the plain way.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SparseCore>

#include "solver/arap_cells.h"

namespace arapedit {
namespace {

using CellEdgeList = std::vector<std::vector<std::pair<std::pair<int, int>, double>>>;

// Cells whose edges repeat within and across cells, run in both directions, loop on one vertex
// (a == b), leave some vertices untouched and include zero weights: everything the assembly's
// merging has to get right.
CellEdgeList random_cells(int num_vertices, int num_cells, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> vertex(0, num_vertices - 2);  // the last vertex stays unused
  std::uniform_int_distribution<int> length(0, 9);
  std::uniform_real_distribution<double> weight(0.1, 2.0);
  CellEdgeList cells(static_cast<std::size_t>(num_cells));
  for (auto& cell : cells) {
    const int centre = vertex(rng);
    for (int k = 0, n = length(rng); k < n; ++k) {
      int other = vertex(rng);
      if (other == centre && k % 5 != 4) other = (centre + 1) % (num_vertices - 1);
      const double w = k % 7 == 3 ? 0.0 : weight(rng);
      if (k % 3 == 1)
        cell.push_back({{other, centre}, w});  // not from the centre
      else
        cell.push_back({{centre, other}, w});
      if (k % 4 == 2) cell.push_back(cell.back());  // the same edge twice in one cell
    }
  }
  return cells;
}

Eigen::MatrixX3d random_rest(int num_vertices, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d V(num_vertices, 3);
  for (int i = 0; i < num_vertices; ++i)
    for (int c = 0; c < 3; ++c) V(i, c) = u(rng);
  return V;
}

}  // namespace

TEST_CASE("the system matrix is Σ w (δ_a − δ_b)(δ_a − δ_b)ᵀ over the cells' edges, sorted and merged") {
  // 60 cells give columns of a one-ring's length (~15 terms, sorted by insertion); 2,000 give
  // columns of hundreds, as large r-ring cells do (sorted by a stable sort).
  for (const int num_cells : {60, 2000})
  for (unsigned seed = 1; seed <= 20; ++seed) {
    CAPTURE(num_cells);
    const int n = 40;
    const CellEdgeList lists = random_cells(n, num_cells, seed);
    const ArapCells cells = make_cells(random_rest(n, seed), num_cells, lists);
    std::vector<Eigen::Triplet<double>> terms;
    for (const auto& cell : lists)
      for (const auto& [ab, w] : cell) {
        if (w == 0.0) continue;
        const auto [a, b] = ab;
        terms.emplace_back(a, a, w), terms.emplace_back(b, b, w);
        terms.emplace_back(a, b, -w), terms.emplace_back(b, a, -w);
      }
    for (int v = 0; v < n; ++v) terms.emplace_back(v, v, 0.0);  // every column has its diagonal
    Eigen::SparseMatrix<double> expected(n, n);
    expected.setFromTriplets(terms.begin(), terms.end());
    const Eigen::SparseMatrix<double> L = cells.system_matrix();
    REQUIRE(L.isCompressed());
    CHECK(L.nonZeros() == expected.nonZeros());
    // To rounding: the two sum a column's duplicates in different orders.
    const double scale = Eigen::MatrixXd(expected).cwiseAbs().maxCoeff();
    CHECK((Eigen::MatrixXd(L) - Eigen::MatrixXd(expected)).cwiseAbs().maxCoeff() <= 1e-14 * scale);
    for (int col = 0; col < n; ++col)  // strictly increasing rows: merged and sorted
      for (int p = L.outerIndexPtr()[col] + 1; p < L.outerIndexPtr()[col + 1]; ++p)
        CHECK(L.innerIndexPtr()[p - 1] < L.innerIndexPtr()[p]);
  }
}

TEST_CASE("the merged RHS incidences give b_v = Σ ±R_c w e over the cells' edges, one per vertex and cell") {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const int n = 40, num_cells = 60;
    const CellEdgeList lists = random_cells(n, num_cells, seed);
    const Eigen::MatrixX3d rest = random_rest(n, seed + 100);
    const ArapCells cells = make_cells(rest, num_cells, lists);
    std::mt19937 rng(seed);
    std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(num_cells));
    for (auto& r : R) r = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    Eigen::MatrixX3d expected = Eigen::MatrixX3d::Zero(n, 3);
    for (int c = 0; c < num_cells; ++c)
      for (const auto& [ab, w] : lists[static_cast<std::size_t>(c)]) {
        const auto [a, b] = ab;
        const Eigen::Vector3d term = R[static_cast<std::size_t>(c)] * (w * (rest.row(a) - rest.row(b)).transpose());
        expected.row(a) += term.transpose();
        expected.row(b) -= term.transpose();
      }
    REQUIRE(cells.rhs_begin.size() == static_cast<std::size_t>(n) + 1);
    // One incidence per vertex and distinct cell with a non-zero-weight edge at the vertex.
    std::vector<std::set<int>> touching(static_cast<std::size_t>(n));
    for (int c = 0; c < num_cells; ++c)
      for (const auto& [ab, w] : lists[static_cast<std::size_t>(c)])
        if (w != 0.0) touching[static_cast<std::size_t>(ab.first)].insert(c), touching[static_cast<std::size_t>(ab.second)].insert(c);
    for (int v = 0; v < n; ++v)
      CHECK(cells.rhs_begin[static_cast<std::size_t>(v) + 1] - cells.rhs_begin[static_cast<std::size_t>(v)] ==
            static_cast<int>(touching[static_cast<std::size_t>(v)].size()));
    Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(n, 3);
    for (int v = 0; v < n; ++v) {
      std::vector<int> seen;
      for (int k = cells.rhs_begin[static_cast<std::size_t>(v)]; k < cells.rhs_begin[static_cast<std::size_t>(v) + 1]; ++k) {
        const RhsIncidence& inc = cells.rhs[static_cast<std::size_t>(k)];
        CHECK(std::find(seen.begin(), seen.end(), inc.cell) == seen.end());  // merged: each cell once
        seen.push_back(inc.cell);
        b.row(v) += (R[static_cast<std::size_t>(inc.cell)] * Eigen::Vector3d(inc.v[0], inc.v[1], inc.v[2])).transpose();
      }
    }
    CHECK(cells.rhs_begin.back() == static_cast<int>(cells.rhs.size()));
    CHECK(cells.rhs_begin[static_cast<std::size_t>(n)] == cells.rhs_begin[static_cast<std::size_t>(n) - 1]);  // unused vertex
    CHECK((b - expected).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

}  // namespace arapedit
