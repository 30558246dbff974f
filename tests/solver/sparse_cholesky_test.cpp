// The reduced system's factorization and our 3-column supernodal solve: the solution must
// satisfy A X = B to round-off on systems whose factor has wide supernodes (a 3D box
// Laplacian), narrow ones (a thin grid) and on the indefinite fallback path.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include <Eigen/SparseCholesky>

#include "geometry/errors.h"
#include "solver/cotan_weights.h"
#include "solver/parallel_for.h"
#include "solver/sparse_cholesky.h"
#include "solver/supernodal_cholesky.h"
#include "solver_test_helpers.h"
#include "test_support.h"

namespace {

using arapedit::test::random_rhs;

// Uniform-weight graph Laplacian of the mesh edges plus `shift` on the diagonal (SPD for shift > 0).
Eigen::SparseMatrix<double> shifted_laplacian(const arapedit::Mesh& m, double shift) {
  const auto w = arapedit::cotan_edge_weights(m.V, m.F, arapedit::WeightPolicy::clamped);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t e = 0; e < w.w.size(); ++e) {
    t.emplace_back(w.i[e], w.i[e], 1.0);
    t.emplace_back(w.j[e], w.j[e], 1.0);
    t.emplace_back(w.i[e], w.j[e], -1.0);
    t.emplace_back(w.j[e], w.i[e], -1.0);
  }
  for (int v = 0; v < m.num_vertices(); ++v) t.emplace_back(v, v, shift);
  Eigen::SparseMatrix<double> A(m.num_vertices(), m.num_vertices());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

double relative_residual(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& B) {
  return (A * X - B).norm() / B.norm();
}

// solve_in_solve_order on B laid out by solve_position(), read back into the rows' order.
Eigen::MatrixX3d solved_in_solve_order(const arapedit::SparseCholesky& chol, const Eigen::MatrixX3d& B,
                                       arapedit::ParallelFor* pool) {
  const std::vector<int>& position = chol.solve_position();
  REQUIRE(position.size() == static_cast<std::size_t>(B.rows()));
  std::vector<arapedit::Row4> rows(position.size());
  for (Eigen::Index r = 0; r < B.rows(); ++r)
    rows[static_cast<std::size_t>(position[static_cast<std::size_t>(r)])] = arapedit::Row4{B(r, 0), B(r, 1), B(r, 2), 0.0};
  chol.solve_in_solve_order(rows.data(), pool);
  Eigen::MatrixX3d X(B.rows(), 3);
  for (Eigen::Index r = 0; r < B.rows(); ++r)
    for (int c = 0; c < 3; ++c) X(r, c) = rows[static_cast<std::size_t>(position[static_cast<std::size_t>(r)])][c];
  return X;
}

}  // namespace

TEST_CASE("the solve in its own row order gives solve_in_place's answer, on one thread or two") {
  const auto box = arapedit::test::make_box(16, 16, 16, 1, 1, 1);
  const auto A = shifted_laplacian(box, 1e-3);
  arapedit::ParallelFor pool(2);
  arapedit::SparseCholesky chol;
  chol.factorize(A, [&] {
    arapedit::SupernodalCholesky structure;
    structure.analyze(A);
    return structure;
  }(), &pool);
  REQUIRE(chol.method() == "supernodal LLT (AMD)");
  const std::vector<int>& position = chol.solve_position();
  std::vector<int> seen(position.size(), 0);
  for (int k : position) {
    REQUIRE(k >= 0);
    REQUIRE(k < static_cast<int>(position.size()));
    ++seen[static_cast<std::size_t>(k)];
  }
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(seen.size()));  // a permutation
  CHECK_FALSE(std::is_sorted(position.begin(), position.end()));  // and not the identity
  const Eigen::MatrixX3d B = random_rhs(A.rows(), 11);
  Eigen::MatrixX3d reference = B;
  chol.solve_in_place(reference, &pool);
  CHECK(relative_residual(A, reference, B) < 1e-10);
  CHECK(solved_in_solve_order(chol, B, &pool) == reference);  // the same arithmetic, bit for bit
  Eigen::MatrixX3d one_thread = B;  // the two-thread split sums the subtrees' updates apart
  chol.solve_in_place(one_thread);
  CHECK(solved_in_solve_order(chol, B, nullptr) == one_thread);

  // The LDLT fallback's order is the identity; its answer is solve_in_place's.
  Eigen::SparseMatrix<double> indefinite = A;
  indefinite.coeffRef(0, 0) = -5.0;
  arapedit::SparseCholesky fallback;
  fallback.factorize(indefinite);
  REQUIRE(fallback.method().find("LDLT") != std::string::npos);
  CHECK(std::is_sorted(fallback.solve_position().begin(), fallback.solve_position().end()));
  Eigen::MatrixX3d fallback_reference = B;
  fallback.solve_in_place(fallback_reference);
  CHECK((solved_in_solve_order(fallback, B, nullptr) - fallback_reference).norm() <= 1e-12 * fallback_reference.norm());
}

TEST_CASE("supernodal solve: A X = B to round-off on wide and narrow supernodes") {
  for (const auto& [name, mesh] : {std::pair{"box 12x12x12", arapedit::test::make_box(12, 12, 12, 1, 1, 1)},
                                   std::pair{"grid 200x3", arapedit::test::make_grid(200, 3)}}) {
    CAPTURE(name);
    const auto A = shifted_laplacian(mesh, 1e-3);
    arapedit::SparseCholesky chol;
    chol.factorize(A);
    CHECK(chol.method() == "supernodal LLT (AMD)");
    CHECK(chol.factor_nonzeros() >= A.rows());
    const Eigen::MatrixX3d B = random_rhs(A.rows(), 7);
    Eigen::MatrixX3d X = B;
    chol.solve_in_place(X);
    CHECK(relative_residual(A, X, B) < 1e-10);
    // Same answer as an independent factorization, column by column.
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    const Eigen::MatrixX3d reference = ldlt.solve(B);
    CHECK((X - reference).norm() <= 1e-8 * reference.norm());
    // The solve reuses its scratch: a second right-hand side must not see the first one.
    const Eigen::MatrixX3d B2 = random_rhs(A.rows(), 8);
    Eigen::MatrixX3d X2 = B2;
    chol.solve_in_place(X2);
    CHECK(relative_residual(A, X2, B2) < 1e-10);
  }
}

TEST_CASE("indefinite systems fall back to LDLT; wrong right-hand sides are rejected") {
  const auto grid = arapedit::test::make_grid(10, 10);
  Eigen::SparseMatrix<double> A = shifted_laplacian(grid, 1e-3);
  A.coeffRef(0, 0) = -5.0;  // one negative pivot: LLᵀ fails, LDLᵀ does not
  arapedit::SparseCholesky chol;
  chol.factorize(A);
  CHECK(chol.method().find("LDLT") != std::string::npos);
  const Eigen::MatrixX3d B = random_rhs(A.rows(), 9);
  Eigen::MatrixX3d X = B;
  chol.solve_in_place(X);
  CHECK(relative_residual(A, X, B) < 1e-10);

  arapedit::SparseCholesky spd;
  spd.factorize(shifted_laplacian(grid, 1e-3));
  Eigen::MatrixX3d wrong = Eigen::MatrixX3d::Zero(A.rows() + 1, 3);
  CHECK_THROWS_AS(spd.solve_in_place(wrong), arapedit::SolverError);
}
