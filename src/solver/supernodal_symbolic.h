#pragma once
// Symbolic Cholesky factorization for a given fill-reducing ordering: elimination tree,
// postorder, column counts (Gilbert, Ng & Peyton), fundamental supernodes relaxed by CHOLMOD's
// default rules, and each supernode's row structure. CHOLMOD's own analysis does the same
// through several general transposes and copies; this one reads the adjacency AMD ordered,
// relabels it twice (each a single pass writing in order) and merges each supernode's rows
// once, about a third of CHOLMOD's time on the armadillo (the ordering, AMD, stays
// SuiteSparse's: 15-17 ms).
// Thread-safety: pure function.
#include <cstdint>
#include <vector>

namespace arapedit {

struct SupernodalStructure {
  std::vector<int> perm;                ///< position k holds unknown perm[k] (postordered)
  std::vector<int> super;               ///< first column of each supernode, then n
  std::vector<std::int64_t> row_start;  ///< offsets into row_index, one per supernode + 1
  std::vector<int> row_index;           ///< each supernode's own columns, then the rows below, increasing
};

/// A symmetric pattern as each unknown's neighbours, both triangles and no diagonal: unknown
/// v's are neighbour[start[v]] .. neighbour[start[v + 1] - 1], in any order, none twice. The
/// form AMD orders, kept so the symbolic pass reads the same arrays.
struct SymmetricAdjacency {
  std::vector<int> start;      ///< n + 1 offsets
  std::vector<int> neighbour;
  [[nodiscard]] int size() const { return start.empty() ? 0 : static_cast<int>(start.size()) - 1; }
};

/// The workspace AMD orders `entries` neighbour entries of n unknowns in: n free slots past the
/// input, which it needs, and a fifth more, which spares it most of its compactions.
[[nodiscard]] constexpr long long amd_workspace_size(long long entries, int n) { return entries + entries / 5 + n; }

/// The adjacency of the pattern whose strictly lower entries the compressed columns give
/// (entries on or above the diagonal are ignored, so either one triangle or both may be given).
/// \throw SolverError naming the column for a row outside [0, n) or out of increasing order,
///        or for more entries than AMD's 32-bit workspace (amd_workspace_size) can index.
SymmetricAdjacency symmetric_adjacency(int n, const int* column_start, const int* row);

/// \param ordering a permutation of [0, n): the elimination order (position k eliminates unknown
///        ordering[k]), e.g. AMD's.
SupernodalStructure supernodal_symbolic(const SymmetricAdjacency& pattern, const int* ordering);

/// The same on a pattern in compressed columns (sorted rows; as symmetric_adjacency reads it).
SupernodalStructure supernodal_symbolic(int n, const int* column_start, const int* row, const int* ordering);

}  // namespace arapedit
