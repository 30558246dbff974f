#include "solver/sparse_cholesky.h"

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include "geometry/errors.h"
#include "solver/simd_row.h"

namespace arapedit {
namespace {

// Exposes CHOLMOD's factor for its size figures and our own solve (Eigen keeps it protected).
class CholmodLLT : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
 public:
  [[nodiscard]] const cholmod_factor* factor() const { return m_cholmodFactor; }
};


// Each factor entry costs one broadcast multiply-add on a whole padded row (simd_row.h).

// The supernodal factor's arrays (CHOLMOD's layout, int indices), read by our 3-column
// triangular solves. CHOLMOD's own solve makes BLAS calls per supernode on column-major
// copies; for three right-hand sides, whose supernodes here are mostly 9-16 columns by ~24
// rows, these loops over padded rows do the same arithmetic in a fraction of the instructions.
struct SupernodalFactor {
  int n = 0, num_supernodes = 0, max_rows = 0;
  const int* perm = nullptr;    // L Lᵀ = A(perm, perm)
  const int* super = nullptr;   // first column of each supernode (num_supernodes + 1)
  const int* pi = nullptr;      // offsets into row_index
  const int* px = nullptr;      // offsets into values
  const int* row_index = nullptr;
  const double* values = nullptr;  // each supernode's rows × columns block, column-major

  static bool from(const cholmod_factor* L, SupernodalFactor& out) {
    if (!L || !L->is_super || !L->is_ll || L->itype != CHOLMOD_INT || L->xtype != CHOLMOD_REAL ||
        L->dtype != CHOLMOD_DOUBLE)
      return false;
    out.n = static_cast<int>(L->n);
    out.num_supernodes = static_cast<int>(L->nsuper);
    out.perm = static_cast<const int*>(L->Perm);
    out.super = static_cast<const int*>(L->super);
    out.pi = static_cast<const int*>(L->pi);
    out.px = static_cast<const int*>(L->px);
    out.row_index = static_cast<const int*>(L->s);
    out.values = static_cast<const double*>(L->x);
    out.max_rows = 0;
    for (int s = 0; s < out.num_supernodes; ++s) out.max_rows = std::max(out.max_rows, out.pi[s + 1] - out.pi[s]);
    return true;
  }

  // Solves L y = w in place (w: the permuted right-hand side, one Row4 per row); tmp holds
  // max_rows rows.
  void forward(Row4* w, Row4* tmp) const {
    for (int s = 0; s < num_supernodes; ++s) {
      const int k1 = super[s], cols = super[s + 1] - k1;
      const int rows = pi[s + 1] - pi[s];
      const int* ri = row_index + pi[s];
      const double* Ls = values + px[s];
      Row4* y = w + k1;
      // Diagonal block: dense forward substitution on consecutive rows.
      for (int j = 0; j < cols; ++j) {
        const double* col = Ls + static_cast<std::ptrdiff_t>(j) * rows;
        const Row4 yj = y[j] / col[j];
        y[j] = yj;
        for (int i = j + 1; i < cols; ++i) y[i] -= col[i] * yj;
      }
      // Below the block: tmp = L_below · y_block, then subtract at the scattered rows.
      const int below = rows - cols;
      if (below == 0) continue;
      for (int i = 0; i < below; ++i) tmp[i] = Row4{};
      for (int j = 0; j < cols; ++j) {
        const double* col = Ls + static_cast<std::ptrdiff_t>(j) * rows + cols;
        const Row4 yj = y[j];
        for (int i = 0; i < below; ++i) tmp[i] += col[i] * yj;
      }
      for (int i = 0; i < below; ++i) w[ri[cols + i]] -= tmp[i];
    }
  }

  // Solves Lᵀ x = w in place.
  void backward(Row4* w, Row4* tmp) const {
    for (int s = num_supernodes - 1; s >= 0; --s) {
      const int k1 = super[s], cols = super[s + 1] - k1;
      const int rows = pi[s + 1] - pi[s];
      const int* ri = row_index + pi[s];
      const double* Ls = values + px[s];
      Row4* x = w + k1;
      const int below = rows - cols;
      // x_block −= L_belowᵀ · x_below (gathered once).
      if (below > 0) {
        for (int i = 0; i < below; ++i) tmp[i] = w[ri[cols + i]];
        for (int j = 0; j < cols; ++j) {
          const double* col = Ls + static_cast<std::ptrdiff_t>(j) * rows + cols;
          Row4 acc{};
          for (int i = 0; i < below; ++i) acc += col[i] * tmp[i];
          x[j] -= acc;
        }
      }
      // Diagonal block: dense backward substitution with its transpose.
      for (int j = cols - 1; j >= 0; --j) {
        const double* col = Ls + static_cast<std::ptrdiff_t>(j) * rows;
        Row4 acc = x[j];
        for (int i = j + 1; i < cols; ++i) acc -= col[i] * x[i];
        x[j] = acc / col[j];
      }
    }
  }
};

// ThreadSanitizer cannot see CHOLMOD (not instrumented) write the factor, so each of our reads
// of it is checked against whichever thread last used that memory — reported as a race, and so
// slowly that the suite stalls. The triangular solve runs on one thread; the TSan build uses
// CHOLMOD's own solve instead.
#if defined(__SANITIZE_THREAD__)
constexpr bool kOwnSolve = false;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kOwnSolve = false;
#else
constexpr bool kOwnSolve = true;
#endif
#else
constexpr bool kOwnSolve = true;
#endif

}  // namespace

struct SparseCholesky::Impl {
  std::unique_ptr<CholmodLLT> cholmod;
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> ldlt;
  SupernodalFactor supernodal;
  bool own_solve = false;
  std::vector<Row4> work, tmp;  // solve scratch, sized once per factorization
  std::string method = "none";
  Eigen::Index size = 0;  // rows of the factored matrix
  long long nonzeros = 0;
  long long bytes = 0;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  Impl& s = *impl_;
  s.cholmod.reset();
  s.ldlt.reset();
  s.own_solve = false;
  s.method = "none";
  s.size = A.rows();
  if (A.rows() == 0) {
    s.method = "empty system";
    s.nonzeros = s.bytes = 0;
    return;
  }
  auto llt = std::make_unique<CholmodLLT>();
  // AMD alone: mesh Laplacians never reach the fill at which CHOLMOD's default would also try
  // METIS, so asking for one method only skips nothing but the check.
  llt->cholmod().nmethods = 1;
  llt->cholmod().method[0].ordering = CHOLMOD_AMD;
  llt->cholmod().postorder = 1;
  llt->compute(A);
  if (llt->info() == Eigen::Success) {
    const cholmod_factor* L = llt->factor();
    s.nonzeros = static_cast<long long>(llt->cholmod().lnz);
    // Supernodal storage: dense blocks of doubles plus one row index per block row.
    s.bytes = L && L->is_super ? static_cast<long long>(L->xsize) * 8 + static_cast<long long>(L->ssize) * 4
                               : s.nonzeros * 12;
    s.own_solve = kOwnSolve && SupernodalFactor::from(L, s.supernodal);
    if (s.own_solve) {
      s.work.assign(static_cast<std::size_t>(s.supernodal.n), Row4{});
      s.tmp.assign(static_cast<std::size_t>(s.supernodal.max_rows), Row4{});
    }
    s.method = "CHOLMOD supernodal LLT";
    s.cholmod = std::move(llt);
    return;
  }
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
}

void SparseCholesky::solve_in_place(Eigen::MatrixX3d& B) const {
  Impl& s = *impl_;
  if (B.rows() == 0) return;
  if (B.rows() != s.size)
    throw SolverError("solve: right-hand side has " + std::to_string(B.rows()) + " rows, the system " +
                      std::to_string(s.size));
  if (s.own_solve) {
    const SupernodalFactor& f = s.supernodal;
    Row4* w = s.work.data();
    for (int k = 0; k < f.n; ++k) w[k] = Row4{B(f.perm[k], 0), B(f.perm[k], 1), B(f.perm[k], 2), 0.0};
    f.forward(w, s.tmp.data());
    f.backward(w, s.tmp.data());
    for (int k = 0; k < f.n; ++k)
      for (int c = 0; c < 3; ++c) B(f.perm[k], c) = w[k][c];
  } else if (s.cholmod) {
    B = s.cholmod->solve(B);
  } else if (s.ldlt) {
    B = s.ldlt->solve(B);
  } else {
    throw SolverError("solve called before a successful factorization");
  }
}

long long SparseCholesky::factor_nonzeros() const { return impl_->nonzeros; }
long long SparseCholesky::factor_bytes() const { return impl_->bytes; }
const std::string& SparseCholesky::method() const { return impl_->method; }

}  // namespace arapedit
