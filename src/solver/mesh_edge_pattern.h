#pragma once
// The sparsity pattern every ARAP system matrix of a mesh lies within: a vertex couples to
// itself and to the vertices it shares a triangle edge with (the diagonal is implied). Known from the topology alone, so
// the factorization's analysis can run before (and beside) the weights.
// Thread-safety: pure function.
#include <vector>

#include <Eigen/Core>

namespace arapedit {

struct SparsityPattern {
  int n = 0;
  std::vector<int> column_start;  ///< n + 1 offsets into row
  std::vector<int> row;           ///< increasing within each column; strictly below the diagonal
};

/// \param F triangles with indices in [0, num_vertices) (a validated mesh's).
SparsityPattern mesh_edge_pattern(int num_vertices, const Eigen::MatrixX3i& F);

}  // namespace arapedit
