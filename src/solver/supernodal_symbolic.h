#pragma once
// Symbolic Cholesky factorization for a given fill-reducing ordering: elimination tree,
// postorder, column counts (Gilbert, Ng & Peyton), fundamental supernodes relaxed by CHOLMOD's
// default rules, and each supernode's row structure. CHOLMOD's own analysis does the same
// through several general transposes and copies; this one relabels the pattern twice and
// merges each supernode's rows once, about a third of the time on the armadillo (9 ms; the
// ordering, AMD, stays SuiteSparse's: 15-17 ms).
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

/// \param column_start, row the pattern in compressed columns (sorted rows); entries above the
///        diagonal and the diagonal itself are ignored, so either one triangle or both may be given.
/// \param ordering a permutation of [0, n): the elimination order (position k eliminates unknown
///        ordering[k]), e.g. AMD's.
SupernodalStructure supernodal_symbolic(int n, const int* column_start, const int* row, const int* ordering);

}  // namespace arapedit
