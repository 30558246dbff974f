// Our numeric factorization on CHOLMOD's supernodal structure: L Lᵀ must reproduce A and the
// solve must agree with an independent factorization on shapes that exercise every path —
// narrow supernodes (a thin grid), wide ones (a 3D box), one dense supernode, a forest of
// disconnected blocks; matrices that are not positive definite must be refused, not factored.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>

#include <Eigen/SparseCholesky>
#include <amd.h>

#include "geometry/errors.h"
#include "solver/cotan_weights.h"
#include "solver/mesh_edge_pattern.h"
#include "solver/parallel_for.h"
#include "solver/supernodal_cholesky.h"
#include "solver/supernodal_symbolic.h"
#include "solver_test_helpers.h"
#include "test_support.h"

namespace {

using arapedit::test::random_rhs;

using SparseMatrix = Eigen::SparseMatrix<double>;

// Graph Laplacian of the mesh edges with random positive weights plus `shift` on the diagonal.
SparseMatrix weighted_laplacian(const arapedit::Mesh& m, double shift, unsigned seed) {
  const auto w = arapedit::cotan_edge_weights(m.V, m.F, arapedit::WeightPolicy::clamped);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t e = 0; e < w.w.size(); ++e) {
    const double we = u(rng);
    t.emplace_back(w.i[e], w.i[e], we);
    t.emplace_back(w.j[e], w.j[e], we);
    t.emplace_back(w.i[e], w.j[e], -we);
    t.emplace_back(w.j[e], w.i[e], -we);
  }
  for (int v = 0; v < m.num_vertices(); ++v) t.emplace_back(v, v, shift);
  SparseMatrix A(m.num_vertices(), m.num_vertices());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

SparseMatrix dense_spd(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = u(rng);
  const Eigen::MatrixXd S = M * M.transpose() + n * Eigen::MatrixXd::Identity(n, n);
  return S.sparseView();
}

// A's entries at the unknowns `index` keeps (index[u] = the new number, or −1 to drop u).
SparseMatrix relabelled(const SparseMatrix& A, const std::vector<int>& index, int size) {
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) {
      const int r = index[static_cast<std::size_t>(it.row())], c = index[static_cast<std::size_t>(it.col())];
      if (r >= 0 && c >= 0) t.emplace_back(r, c, it.value());
    }
  SparseMatrix out(size, size);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

// ‖A X − B‖ / ‖B‖ for X solved by `chol` (factorized for A) from a random B with 3 columns.
double relative_residual(const arapedit::SupernodalCholesky& chol, const SparseMatrix& A, unsigned seed) {
  const Eigen::MatrixX3d B = random_rhs(A.rows(), seed);
  Eigen::MatrixX3d X = B;
  chol.solve_in_place(X);
  return (A * X - B).norm() / B.norm();
}

// Returns the threads the factorization and the solves ran their subtrees on.
std::pair<int, int> check_solves(const SparseMatrix& A) {
  arapedit::SupernodalCholesky chol;
  chol.analyze(A);
  REQUIRE(chol.factorize(A));
  CHECK(chol.size() == A.rows());
  CHECK(chol.nonzeros() >= A.rows());
  CHECK(chol.factor_bytes() >= chol.nonzeros() * 8);
  const Eigen::MatrixX3d B = random_rhs(A.rows(), 3);
  Eigen::MatrixX3d X = B;
  chol.solve_in_place(X);
  CHECK((A * X - B).norm() <= 1e-11 * B.norm());
  const Eigen::MatrixX3d reference = Eigen::SimplicialLDLT<SparseMatrix>(A).solve(B);
  CHECK((X - reference).norm() <= 1e-9 * reference.norm());
  // Two threads (independent subtrees side by side) give the same factor to round-off.
  arapedit::ParallelFor pool(2);
  arapedit::SupernodalCholesky parallel;
  parallel.analyze(A);
  REQUIRE(parallel.factorize(A, &pool));
  Eigen::MatrixX3d Xp = B;
  parallel.solve_in_place(Xp);
  CHECK((Xp - X).norm() <= 1e-12 * X.norm());
  // ...and so does the solve on the factorization's two-thread split, twice in a row (its
  // gathered updates must be cleared between solves).
  for (int round = 0; round < 2; ++round) {
    Eigen::MatrixX3d Xs = B;
    parallel.solve_in_place(Xs, &pool);
    CHECK((Xs - X).norm() <= 1e-12 * X.norm());
  }
  // Refactoring new values on the same pattern reuses the analysis.
  const SparseMatrix A2 = 2.0 * A;
  REQUIRE(chol.factorize(A2));
  Eigen::MatrixX3d X2 = B;
  chol.solve_in_place(X2);
  CHECK((X2 - 0.5 * X).norm() <= 1e-11 * X.norm());
  return {parallel.threads_used(), parallel.solve_threads()};
}

}  // namespace

TEST_CASE("supernodal factorization: thin grid, 3D box, one dense block, disconnected blocks") {
  SUBCASE("grid 300x3") { check_solves(weighted_laplacian(arapedit::test::make_grid(300, 3), 1e-3, 1)); }
  SUBCASE("box 14x14x14") {
    CHECK(check_solves(weighted_laplacian(arapedit::test::make_box(14, 14, 14, 1, 1, 1), 1e-3, 2)) ==
          std::pair{2, 2});
  }
  SUBCASE("box 20x20x20: factor values enough for the blocks' rewrite on two threads") {
    const SparseMatrix A = weighted_laplacian(arapedit::test::make_box(20, 20, 20, 1, 1, 1), 1e-3, 9);
    arapedit::SupernodalCholesky chol;
    chol.analyze(A);
    REQUIRE(chol.factorize(A));
    REQUIRE(chol.nonzeros() > (1 << 16));  // above the rewrite's threshold for two threads
    CHECK(check_solves(A) == std::pair{2, 2});
  }
  SUBCASE("dense 260") {
    const SparseMatrix A = dense_spd(260, 4);
    arapedit::SupernodalCholesky chol;
    chol.analyze(A);
    CHECK(chol.num_supernodes() == 1);
    check_solves(A);
  }
  SUBCASE("four disconnected grids") {
    const SparseMatrix block = weighted_laplacian(arapedit::test::make_grid(30, 20), 1e-2, 5);
    const Eigen::Index n = block.rows();
    std::vector<Eigen::Triplet<double>> t;
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < block.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(block, k); it; ++it)
          t.emplace_back(it.row() + b * n, it.col() + b * n, it.value() * (b + 1));
    SparseMatrix A(4 * n, 4 * n);
    A.setFromTriplets(t.begin(), t.end());
    CHECK(check_solves(A) == std::pair{2, 2});  // a forest: four roots, two per thread
  }
}

// Cliques of 1..20 unknowns, each coupled to a shared separator (all of it, or about half):
// each clique is a supernode of its own width with the separator's rows below, so the solves'
// blocks come in every layout they know (one group of 1..8 columns, several groups with a
// narrower last one), on both threads' subtrees and updating rows above their split.
SparseMatrix cliques_on_a_separator(int copies, int separator, double coupling, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-1.0, 1.0), draw(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  int n = 0;
  for (int copy = 0; copy < copies; ++copy)
    for (int size = 1; size <= 20; ++size) n += size;
  const int first_separator = n;
  n += separator;
  std::vector<double> diagonal(static_cast<std::size_t>(n), 1.0);
  auto couple = [&](int a, int b) {
    const double v = value(rng);
    t.emplace_back(a, b, v);
    t.emplace_back(b, a, v);
    diagonal[static_cast<std::size_t>(a)] += std::abs(v);
    diagonal[static_cast<std::size_t>(b)] += std::abs(v);
  };
  int first = 0;
  for (int copy = 0; copy < copies; ++copy)
    for (int size = 1; size <= 20; ++size) {
      for (int i = 0; i < size; ++i)
        for (int j = i + 1; j < size; ++j) couple(first + i, first + j);
      for (int i = 0; i < size; ++i)
        for (int k = 0; k < separator; ++k)
          if (draw(rng) < coupling) couple(first + i, first_separator + k);
      first += size;
    }
  for (int i = 0; i < separator; ++i)
    for (int j = i + 1; j < separator; ++j) couple(first_separator + i, first_separator + j);
  for (int v = 0; v < n; ++v) t.emplace_back(v, v, diagonal[static_cast<std::size_t>(v)]);  // diagonally dominant
  SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

TEST_CASE("supernodal solves: supernodes of every width from 1 to 20 with rows below them") {
  SUBCASE("fully coupled") { CHECK(check_solves(cliques_on_a_separator(6, 24, 1.0, 7)).second == 2); }
  SUBCASE("half coupled") { CHECK(check_solves(cliques_on_a_separator(6, 24, 0.5, 8)).second == 2); }
}

TEST_CASE("supernodal factorization refuses matrices that are not positive definite") {
  const SparseMatrix base = weighted_laplacian(arapedit::test::make_grid(12, 12), 1e-3, 6);
  SUBCASE("a negative pivot") {
    SparseMatrix A = base;
    A.coeffRef(70, 70) = -1.0;
    arapedit::SupernodalCholesky chol;
    chol.analyze(A);
    CHECK_FALSE(chol.factorize(A));
  }
  SUBCASE("a negative pivot, two threads") {
    const arapedit::Mesh box = arapedit::test::make_box(14, 14, 14, 1, 1, 1);
    for (int v : {0, 1000, box.num_vertices() - 1}) {
      CAPTURE(v);
      SparseMatrix A = weighted_laplacian(box, 1e-3, 6);
      A.coeffRef(v, v) = -1.0;
      arapedit::ParallelFor pool(2);
      arapedit::SupernodalCholesky chol;
      chol.analyze(A);
      CHECK_FALSE(chol.factorize(A, &pool));
    }
  }
  SUBCASE("singular: the pure Laplacian") {
    const SparseMatrix A = weighted_laplacian(arapedit::test::make_grid(12, 12), 0.0, 6);
    arapedit::SupernodalCholesky chol;
    chol.analyze(A);
    CHECK_FALSE(chol.factorize(A));
  }
  SUBCASE("a NaN entry") {
    SparseMatrix A = base;
    A.coeffRef(3, 3) = std::numeric_limits<double>::quiet_NaN();
    arapedit::SupernodalCholesky chol;
    chol.analyze(A);
    CHECK_FALSE(chol.factorize(A));
  }
  SUBCASE("a matrix of another size") {
    arapedit::SupernodalCholesky chol;
    chol.analyze(base);
    const SparseMatrix other = weighted_laplacian(arapedit::test::make_grid(5, 5), 1e-3, 7);
    CHECK_THROWS_AS((void)chol.factorize(other), arapedit::SolverError);
  }
}

TEST_CASE("supernodal factorization: a pattern wider than the analyzed one is refused by name") {
  const SparseMatrix analyzed = weighted_laplacian(arapedit::test::make_grid(12, 12), 1e-3, 8);
  arapedit::SupernodalCholesky chol;
  chol.analyze(analyzed);
  SparseMatrix wider = analyzed;
  wider.coeffRef(0, 143) = -0.01;  // opposite corners: never in the grid's factor pattern
  wider.coeffRef(143, 0) = -0.01;
  CHECK_THROWS_WITH_AS((void)chol.factorize(wider), doctest::Contains("outside the analyzed pattern"),
                       arapedit::SolverError);
  // A narrower pattern (an edge removed) is a subset, and factors.
  SparseMatrix narrower = analyzed;
  narrower.coeffRef(0, 0) += narrower.coeffRef(0, 1);
  narrower.coeffRef(1, 1) += narrower.coeffRef(0, 1);
  narrower.coeffRef(0, 1) = 0.0;
  narrower.coeffRef(1, 0) = 0.0;
  narrower.prune(0.0);
  CHECK(narrower.nonZeros() == analyzed.nonZeros() - 2);
  CHECK(chol.factorize(narrower));
}

TEST_CASE("the mesh's analysis, restricted to a free set, factors that set's system") {
  const arapedit::Mesh mesh = arapedit::test::make_box(10, 10, 10, 1, 1, 1);
  const int n = mesh.num_vertices();
  const arapedit::SparsityPattern pattern = arapedit::mesh_edge_pattern(n, mesh.F);
  // The edge graph strictly below the diagonal: one entry per edge.
  const auto edges = arapedit::cotan_edge_weights(mesh.V, mesh.F, arapedit::WeightPolicy::clamped);
  CHECK(pattern.row.size() == edges.w.size());
  for (int c = 0; c < n; ++c)
    for (int p = pattern.column_start[static_cast<std::size_t>(c)]; p < pattern.column_start[static_cast<std::size_t>(c) + 1]; ++p)
      CHECK(pattern.row[static_cast<std::size_t>(p)] > c);
  arapedit::SupernodalCholesky whole;
  whole.analyze(pattern.n, pattern.column_start.data(), pattern.row.data());

  // Constrain a cap (x < 0.25) as the editor's handle groups do; keep the rest in order.
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  int kept = 0;
  for (int v = 0; v < n; ++v)
    if (!(mesh.V(v, 0) < 0.25)) index[static_cast<std::size_t>(v)] = kept++;
  const SparseMatrix L = weighted_laplacian(mesh, 1e-3, 9);
  const SparseMatrix L_ff = relabelled(L, index, kept);

  arapedit::SupernodalCholesky restricted = whole.restricted(index);
  CHECK(restricted.size() == kept);
  REQUIRE(restricted.factorize(L_ff));  // throws if L_ff left the restricted structure
  CHECK(relative_residual(restricted, L_ff, 10) <= 1e-11);
  // Struck-out rows add little for a cap: within 15% of the subsystem's own analysis.
  arapedit::SupernodalCholesky own;
  own.analyze(L_ff);
  CHECK(restricted.nonzeros() <= own.nonzeros() * 115 / 100);
  CHECK(restricted.nonzeros() >= own.nonzeros() / 2);
  CHECK_THROWS_AS((void)whole.restricted(std::vector<int>(3, 0)), arapedit::SolverError);
}

TEST_CASE("an analysis refuses a pattern with rows out of range or out of order, naming the column") {
  // Column starts {0, 2, 3, 3}: column 0 holds rows 1 and 2, column 1 row 2.
  const int column_start[] = {0, 2, 3, 3};
  const int good[] = {1, 2, 2};
  arapedit::SupernodalCholesky small;
  small.analyze(3, column_start, good);
  CHECK(small.size() == 3);
  // A refused pattern leaves the last analysis as it was: it still factors its own matrix.
  const SparseMatrix A = weighted_laplacian(arapedit::test::make_grid(8, 8), 1e-3, 3);
  arapedit::SupernodalCholesky chol;
  chol.analyze(A);
  const int outside[] = {1, 3, 2};
  CHECK_THROWS_WITH_AS(chol.analyze(3, column_start, outside), doctest::Contains("column 0 of the pattern has row 3 outside [0, 3)"),
                       arapedit::SolverError);
  const int repeated[] = {2, 2, 2};
  CHECK_THROWS_WITH_AS(chol.analyze(3, column_start, repeated), doctest::Contains("column 0 of the pattern has row 2 out of increasing order"),
                       arapedit::SolverError);
  CHECK(chol.size() == A.rows());
  REQUIRE(chol.factorize(A));
  CHECK(relative_residual(chol, A, 1) <= 1e-11);
}

TEST_CASE("the analysis's AMD ordering fills as little as SuiteSparse's amd_order gives") {
  // amd_2 takes the adjacency we build; a wrong input or the wrong output array would still
  // give a valid permutation, only a much worse one.
  const SparseMatrix A = weighted_laplacian(arapedit::test::make_box(14, 14, 14, 1, 1, 1), 1e-3, 2);
  const int n = static_cast<int>(A.rows());
  std::vector<int> ordering(static_cast<std::size_t>(n));
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  REQUIRE(amd_order(n, A.outerIndexPtr(), A.innerIndexPtr(), ordering.data(), control, info) == AMD_OK);
  const arapedit::SupernodalStructure reference =
      arapedit::supernodal_symbolic(n, A.outerIndexPtr(), A.innerIndexPtr(), ordering.data());
  long long reference_entries = 0;
  for (std::size_t s = 0; s + 1 < reference.super.size(); ++s) {
    const long long cols = reference.super[s + 1] - reference.super[s];
    const long long rows = reference.row_start[s + 1] - reference.row_start[s];
    reference_entries += rows * cols - cols * (cols - 1) / 2;
  }
  arapedit::SupernodalCholesky chol;
  chol.analyze(A);
  MESSAGE("factor entries: ours " << chol.nonzeros() << ", amd_order's " << reference_entries);
  CHECK(chol.nonzeros() <= reference_entries * 101 / 100);
}
