#pragma once
// Supernodal LLᵀ of a symmetric positive definite matrix: SuiteSparse's AMD ordering, our
// symbolic analysis (supernodal_symbolic.h: CHOLMOD's relaxed supernodes and row structure),
// our left-looking numeric factorization and 3-column triangular solves on that structure.
//
// Why not CHOLMOD's numeric factorization: a mesh Laplacian's supernodes are mostly 8-16
// columns by ~24 rows, where CHOLMOD spends its time in per-supernode BLAS calls and in the
// OpenMP regions Debian's build opens (and wakes 4 threads for) around each one; on the
// armadillo it ran at 0.6 GFLOP/s. Plain loops over the same column-major blocks do the same
// arithmetic 5x faster (Eigen's blocked kernels take the few big blocks near the root), the
// tree's independent subtrees run on two threads, and the factor lives in our own arrays,
// visible to ThreadSanitizer. Once factored, each block is rewritten in the order the
// triangular solves read it (arrange_for_solves in the .cpp): the solves stream the factor
// twice per ARAP iteration, the factorization builds it once per handle set.
// Thread-safety: not thread-safe; one instance per solver. The const members other than the
// solves (solve_in_place, solve_in_factor_order: they use scratch) only read, so an analysis
// shared between solvers may be restricted() from several threads at once.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>

#include "solver/simd_row.h"

namespace arapedit {

class ParallelFor;

class SupernodalCholesky {
 public:
  /// Computes the ordering and the supernodal structure of A (n×n, both triangles stored;
  /// only the pattern is read). \throw SolverError when the analysis fails (out of memory).
  void analyze(const Eigen::SparseMatrix<double>& A);
  /// The same from a pattern in compressed columns (n + 1 column starts, rows increasing
  /// within a column); only its lower triangle is read. \throw SolverError naming the column
  /// when a row is outside [0, n) or out of order.
  void analyze(int n, const int* column_start, const int* row);

  /// The structure for the principal submatrix of the unknowns k with index[k] ≥ 0, where
  /// index[k] (increasing in k) is the unknown's index in the submatrix: this analysis's
  /// ordering and supernodes with the other rows and columns struck out. Eliminating a subset
  /// in the induced order fills no entry the whole matrix's elimination does not, so the
  /// result holds the submatrix's factor: the mesh is analyzed once and every constrained set
  /// costs only this pass and the numeric factorization.
  [[nodiscard]] SupernodalCholesky restricted(const std::vector<int>& index) const;

  /// Numeric factorization of A, whose pattern must lie within the one given to analyze()
  /// (\throw SolverError otherwise, or for another size). Returns
  /// false when A is not positive definite: a pivot not finite, or ≤ 1e-13 of its
  /// diagonal entry (cancelled to round-off, numerically singular).
  /// With a pool of ≥ 2 threads, independent subtrees of the elimination tree are factored on
  /// two threads.
  [[nodiscard]] bool factorize(const Eigen::SparseMatrix<double>& A, ParallelFor* pool = nullptr);

  /// Solves A X = B for the n×3 right-hand side in place; with a pool of ≥ 2 threads, on a
  /// two-thread split of the tree balanced by solve work (chosen when the factorization was
  /// given a pool of ≥ 2 threads; see solve_threads()).
  void solve_in_place(Eigen::MatrixX3d& B, ParallelFor* pool = nullptr) const;

  /// The same solve on a right-hand side already in the factor's order: row k of `rows` is
  /// row permutation()[k] of B (x, y, z; the fourth lane is solved alongside and means
  /// nothing), solved in place.
  /// A caller that builds its right-hand side there skips solve_in_place's two scattered
  /// passes (~12% of the solve on armadillo ×4).
  void solve_in_factor_order(Row4* rows, ParallelFor* pool = nullptr) const;
  /// Factor position → row of A (L Lᵀ = A(perm, perm)), and its inverse.
  [[nodiscard]] const std::vector<int>& permutation() const { return perm_; }
  [[nodiscard]] const std::vector<int>& inverse_permutation() const { return inverse_perm_; }

  [[nodiscard]] int size() const { return n_; }
  /// Non-zeros of L's supernodal blocks (lower triangles of the diagonal blocks and the rows
  /// below; relaxed supernodes count their explicit zeros).
  [[nodiscard]] long long nonzeros() const { return nonzeros_; }
  /// Bytes one triangular solve streams: the blocks' non-zeros (the diagonals as inverse pivots)
  /// plus one row index per block row.
  [[nodiscard]] long long factor_bytes() const;
  [[nodiscard]] int num_supernodes() const { return static_cast<int>(super_.size()) - 1; }
  /// Threads the last factorization ran on (2 when its tree split into balanced subtrees).
  [[nodiscard]] int threads_used() const { return factored_on_two_threads_ ? 2 : 1; }
  /// Threads solve_in_place runs its subtrees on with a pool of ≥ 2 (2 when the tree splits
  /// into subtrees of balanced solve work).
  [[nodiscard]] int solve_threads() const { return owner_.empty() ? 1 : 2; }

 private:
  void finish_structure();
  void permute_lower(const Eigen::SparseMatrix<double>& A);
  struct Workspace;
  bool factorize_permuted(ParallelFor* pool);
  void release_permuted_copy();
  bool factor_supernode(int s, Workspace& w);
  // What a supernode costs when the tree is split between two threads: the factorization's
  // flops (columns × rows², near the root most of it) or the solves' entries (columns × rows).
  enum class SplitCost { factorization, solve };
  [[nodiscard]] std::vector<signed char> split_for_two_threads(SplitCost kind) const;
  // Rewrites the factored blocks in the order the solves read them (see the .cpp).
  void arrange_for_solves(ParallelFor* pool);
  // Entries of supernode s's block as the solves store it (arrange_for_solves).
  [[nodiscard]] std::int64_t solve_block_entries(std::size_t s) const;
  void forward_supernode(int s, Row4* w, Row4* tmp, Row4* top_delta) const;
  void backward_supernode(int s, Row4* w, Row4* tmp) const;
  void set_solve_split(std::vector<signed char> owner);

  int n_ = 0;
  long long nonzeros_ = 0;
  int max_rows_ = 0;
  std::vector<int> perm_;          // L Lᵀ = A(perm, perm)
  std::vector<int> inverse_perm_;  // inverse_perm_[perm_[k]] = k
  std::vector<int> super_;         // first column of each supernode, then n
  std::vector<int> super_of_column_;
  std::vector<std::int64_t> row_start_;    // offsets into row_index_ (num_supernodes + 1)
  std::vector<std::int64_t> value_start_;  // offsets into values_ (num_supernodes + 1)
  std::vector<int> row_index_;     // each supernode's rows: its own columns, then those below
  // Each supernode's rows × columns block: column-major at value_start_ while it is factored,
  // then packed in the solves' order at solve_start_ (arrange_for_solves).
  std::unique_ptr<double[]> values_;
  std::vector<std::int64_t> solve_start_;  // offsets into values_ once arranged (num_supernodes)
  // 1 / L(k, k) per column: a multiply in the triangular solves' dependency chains instead of
  // a division several times as slow.
  std::vector<double> inverse_pivot_;

  // The lower triangle of A(perm, perm) by columns (rows unsorted), rebuilt per factorization.
  std::vector<int> lower_start_, lower_row_;
  std::vector<double> lower_value_;
  std::vector<double> diagonal_;  // A(perm, perm)'s diagonal, the scale of each pivot

  mutable std::vector<Row4> work_, tmp_;  // solve scratch
  bool factored_on_two_threads_ = false;
  // The solves' two-thread split (empty: none): each supernode's thread, or
  // −1 above the split; the columns above it; per thread, the updates of those columns
  // gathered during the forward solve, and scratch.
  std::vector<signed char> owner_;
  std::vector<int> column_is_top_;  // a column's slot in top_columns_, or −1
  std::vector<int> top_columns_;
  mutable std::vector<Row4> top_delta_[2], thread_tmp_[2];
  // The factorization's waiting lists: the next supernode d updates, from row next_row_[d] on.
  std::vector<int> next_, next_row_;
};

}  // namespace arapedit
