#pragma once
// The cells of an ARAP energy: each cell c has one rotation R_c and a list of weighted edges
// (a, b, w); its energy is Σ w ‖(p'_a − p'_b) − R_c (p_a − p_b)‖². Every variant of the
// energy (spokes, spokes-and-rims, r-ring, painted stiffness) is a different cell list over
// the same local/global machinery. Stored flat (CSR) for cache-friendly sweeps.
// Thread-safety: immutable after construction; safe to read from many threads.
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace arapedit {

/// 16 bytes: the local step streams every cell's edges each iteration and takes the rest edge
/// from the rest positions rather than from here (the plain variants' step keeps them beside
/// the deformed ones it reads anyway, one cache line per vertex).
struct CellEdge {
  int a = 0, b = 0;
  double w = 0.0;  ///< weight, already scaled by the cell's stiffness
};

/// Row-major #V×3 positions: the sweeps read p_a and p_b as three adjacent doubles.
using RowPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// One term of the global step's right-hand side: b_v += R_cell · v.
struct RhsIncidence {
  int cell = 0;
  double v[3] = {};
};

struct ArapCells {
  int num_vertices = 0;
  RowPositions rest;                 ///< the rest positions the cells were built on
  std::vector<int> cell_begin;       ///< #cells+1 offsets into edges
  std::vector<CellEdge> edges;
  std::vector<double> rest_energy;   ///< Σ w ‖rest edge‖² per cell
  std::vector<int> rhs_begin;        ///< #V+1 offsets into rhs
  std::vector<RhsIncidence> rhs;

  [[nodiscard]] int num_cells() const { return static_cast<int>(cell_begin.size()) - 1; }
  /// w · (rest_a − rest_b), the edge's weighted rest vector.
  [[nodiscard]] Eigen::Vector3d weighted_rest_edge(const CellEdge& e) const {
    return e.w * (rest.row(e.a) - rest.row(e.b)).transpose();
  }
  /// The global step's matrix Σ w (δ_a − δ_b)(δ_a − δ_b)ᵀ (#V×#V, symmetric, both triangles).
  [[nodiscard]] Eigen::SparseMatrix<double> system_matrix() const;
};

/// Per-cell weighted edges in flat (CSR) form: cell c owns entries [cell_begin[c], cell_begin[c+1]).
struct CellEdgeLists {
  std::vector<int> cell_begin{0};
  std::vector<int> a, b;
  std::vector<double> w;
  void add(int from, int to, double weight) {
    a.push_back(from);
    b.push_back(to);
    w.push_back(weight);
  }
  void end_cell() { cell_begin.push_back(static_cast<int>(a.size())); }
};

/// Builds the cell structure (edges, rest energies, merged right-hand-side incidences) in time
/// linear in the number of edges. Zero-weight edges are dropped.
ArapCells make_cells(const Eigen::MatrixX3d& rest, const CellEdgeLists& lists);

/// The same from per-cell edge lists ((a, b), w), one list per cell in cell order.
ArapCells make_cells(const Eigen::MatrixX3d& rest, int num_cells,
                     const std::vector<std::vector<std::pair<std::pair<int, int>, double>>>& cell_edges);

}  // namespace arapedit
