#include "solver/sparse_cholesky.h"

#include <memory>
#include <string>
#include <vector>

#include <Eigen/SparseCholesky>

#include "geometry/errors.h"
#include "solver/supernodal_cholesky.h"

namespace arapedit {

struct SparseCholesky::Impl {
  std::unique_ptr<SupernodalCholesky> supernodal;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> ldlt;
  std::string method = "none";
  Eigen::Index size = 0;  // rows of the factored matrix
  long long nonzeros = 0;
  long long bytes = 0;
  std::vector<int> identity_position;  // solve_position() of the LDLT fallback
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  SupernodalCholesky structure;
  if (A.rows() > 0) structure.analyze(A);
  factorize(A, std::move(structure), nullptr);
}

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A, SupernodalCholesky structure, ParallelFor* pool) {
  Impl& s = *impl_;
  s.supernodal.reset();
  s.ldlt.reset();
  s.identity_position.clear();
  s.method = "none";
  s.size = A.rows();
  if (A.rows() == 0) {
    s.method = "empty system";
    s.nonzeros = s.bytes = 0;
    return;
  }
  auto supernodal = std::make_unique<SupernodalCholesky>(std::move(structure));
  bool factored = false;
  try {
    factored = supernodal->factorize(A, pool);
  } catch (const SolverError&) {  // another size or a wider pattern than the structure's
    supernodal->analyze(A);
    factored = supernodal->factorize(A, pool);
  }
  if (factored) {
    s.nonzeros = supernodal->nonzeros();
    s.bytes = supernodal->factor_bytes();
    s.method = "supernodal LLT (AMD)";
    s.supernodal = std::move(supernodal);
    return;
  }
  supernodal.reset();
  auto ldlt = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
  ldlt->compute(A);
  if (ldlt->info() != Eigen::Success)
    throw SolverError("factorization failed: the ARAP system matrix is singular (with the raw weight "
                      "policy negative cotangent weights can cause this; try --weights clamped)");
  const Eigen::VectorXd d = ldlt->vectorD();
  if (!d.allFinite() || (d.array().abs() < 1e-300).any())
    throw SolverError("factorization failed: zero or non-finite pivot in LDLT");
  s.nonzeros = ldlt->matrixL().nestedExpression().nonZeros() + A.rows();
  s.bytes = s.nonzeros * 12;
  s.method = "Eigen SimplicialLDLT (matrix not positive definite)";
  s.ldlt = std::move(ldlt);
  s.identity_position.resize(static_cast<std::size_t>(A.rows()));
  for (Eigen::Index r = 0; r < A.rows(); ++r) s.identity_position[static_cast<std::size_t>(r)] = static_cast<int>(r);
}

void SparseCholesky::solve_in_place(Eigen::MatrixX3d& B, ParallelFor* pool) const {
  Impl& s = *impl_;
  if (B.rows() == 0) return;
  if (B.rows() != s.size)
    throw SolverError("solve: right-hand side has " + std::to_string(B.rows()) + " rows, the system " +
                      std::to_string(s.size));
  if (s.supernodal) {
    s.supernodal->solve_in_place(B, pool);
  } else if (s.ldlt) {
    B = s.ldlt->solve(B);
  } else {
    throw SolverError("solve called before a successful factorization");
  }
}

const std::vector<int>& SparseCholesky::solve_position() const {
  const Impl& s = *impl_;
  return s.supernodal ? s.supernodal->inverse_permutation() : s.identity_position;
}

void SparseCholesky::solve_in_solve_order(Row4* rows, ParallelFor* pool) const {
  const Impl& s = *impl_;
  if (s.size == 0) return;
  if (s.supernodal) {
    s.supernodal->solve_in_factor_order(rows, pool);
  } else if (s.ldlt) {
    Eigen::MatrixX3d B(s.size, 3);
    for (Eigen::Index r = 0; r < s.size; ++r)
      for (int c = 0; c < 3; ++c) B(r, c) = rows[r][c];
    B = s.ldlt->solve(B);
    for (Eigen::Index r = 0; r < s.size; ++r) rows[r] = Row4{B(r, 0), B(r, 1), B(r, 2), 0.0};
  } else {
    throw SolverError("solve called before a successful factorization");
  }
}

long long SparseCholesky::factor_nonzeros() const { return impl_->nonzeros; }
long long SparseCholesky::factor_bytes() const { return impl_->bytes; }
const std::string& SparseCholesky::method() const { return impl_->method; }

}  // namespace arapedit
