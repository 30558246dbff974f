#pragma once
// Factorization of the reduced ARAP system (symmetric positive definite for the clamped
// policy): the project's supernodal LLᵀ on SuiteSparse AMD's ordering (supernodal_cholesky.h),
// falling back to Eigen's SimplicialLDLT when LLᵀ fails (raw weights can make the matrix
// indefinite).
// Thread-safety: not thread-safe; one instance per solver.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "solver/simd_row.h"

namespace arapedit {

class ParallelFor;
class SupernodalCholesky;

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  /// Factorizes A (n×n, symmetric; both triangles stored). \throw SolverError when neither
  /// LLᵀ nor LDLᵀ succeeds (singular matrix).
  void factorize(const Eigen::SparseMatrix<double>& A);
  /// The same on a given supernodal structure (e.g. SupernodalCholesky::restricted from the
  /// mesh's analysis), skipping the analysis; A's own is computed only if A does not fit it.
  /// With a pool of ≥ 2 threads the numeric factorization uses two.
  void factorize(const Eigen::SparseMatrix<double>& A, SupernodalCholesky structure, ParallelFor* pool);

  /// Solves A X = B for the n×3 right-hand side in place (one multi-RHS solve), on two of the
  /// pool's threads where the factorization split its tree.
  void solve_in_place(Eigen::MatrixX3d& B, ParallelFor* pool = nullptr) const;

  /// Where each row of the system sits in the order the solve works in (the supernodal
  /// factor's; the identity for the LDLᵀ fallback).
  [[nodiscard]] const std::vector<int>& solve_position() const;
  /// The solve on a right-hand side built in that order: rows[solve_position()[r]] holds row r
  /// of B as (x, y, z, ·), and receives row r of X. Skips solve_in_place's two permutations.
  void solve_in_solve_order(Row4* rows, ParallelFor* pool = nullptr) const;

  [[nodiscard]] long long factor_nonzeros() const;
  /// Bytes of factor values and indices one triangular solve streams.
  [[nodiscard]] long long factor_bytes() const;
  [[nodiscard]] const std::string& method() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arapedit
