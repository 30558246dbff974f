#include "solver/supernodal_cholesky.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <amd.h>

#include "geometry/errors.h"
#include "solver/parallel_for.h"
#include "solver/prefetch.h"
#include "solver/supernodal_symbolic.h"

namespace arapedit {
namespace {

constexpr double kSingularPivot = 1e-13;
// Below these sizes Eigen's blocked kernels cost more in set-up than they save.
constexpr long long kDenseProductWork = 16384;
constexpr int kDenseBlockColumns = 32;

using Stride = Eigen::OuterStride<>;

// Factors one supernode's block in place (rows × cols, column-major, its first cols rows the
// diagonal block): L11 L11ᵀ = A11, then L21 = A21 L11⁻ᵀ. `diagonal` holds A's diagonal
// entries of these columns, the scale against which a pivot counts as cancelled.
bool factor_block(double* Ls, int rows, int cols, const double* diagonal) {
  if (cols >= kDenseBlockColumns) {
    Eigen::Map<Eigen::MatrixXd, 0, Stride> block(Ls, rows, cols, Stride(rows));
    auto a11 = block.topRows(cols);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(a11);  // in place
    if (llt.info() != Eigen::Success) return false;
    for (int j = 0; j < cols; ++j) {
      const double ljj = a11(j, j);
      if (!(ljj * ljj > kSingularPivot * diagonal[j]) || !std::isfinite(ljj)) return false;
    }
    if (rows > cols) {
      auto a21 = block.bottomRows(rows - cols);
      a11.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(a21);
    }
    return true;
  }
  // Column by column, right-looking within the block.
  for (int j = 0; j < cols; ++j) {
    double* cj = Ls + static_cast<std::ptrdiff_t>(j) * rows;
    const double pivot = cj[j];
    // A pivot that cancelled to round-off of its diagonal entry means a singular matrix.
    if (!(pivot > kSingularPivot * diagonal[j]) || !std::isfinite(pivot)) return false;
    const double ljj = std::sqrt(pivot), inv = 1.0 / ljj;
    cj[j] = ljj;
    for (int i = j + 1; i < rows; ++i) cj[i] *= inv;
    for (int k = j + 1; k < cols; ++k) {
      double* ck = Ls + static_cast<std::ptrdiff_t>(k) * rows;
      const double a = cj[k];
      for (int i = k; i < rows; ++i) ck[i] -= cj[i] * a;
    }
  }
  return true;
}

// AMD's ordering of a symmetric pattern. amd_order would check the input and build A + Aᵀ in
// passes of its own; here the adjacency (symmetric_adjacency, which checked the pattern) is
// copied into the workspace of amd_2, the routine amd_order calls, which amd.h calls not meant
// for users because it checks nothing. Its contract, met here: each row's neighbours at Pe[i],
// Len[i] of them, no diagonal and no duplicates, iwlen ≥ pfree + n; the permutation comes back
// in Last. amd_2 overwrites its workspace: the adjacency itself stays for the symbolic pass.
std::vector<int> amd_ordering(const SymmetricAdjacency& pattern) {
  const int n = pattern.size();
  const auto un = static_cast<std::size_t>(n);
  std::vector<int> ordering(un);
  if (n == 0) return ordering;
  const auto used = static_cast<long long>(pattern.neighbour.size());
  const long long capacity = amd_workspace_size(used, n);  // within int: symmetric_adjacency checked
  std::vector<int> workspace(static_cast<std::size_t>(capacity));
  std::copy(pattern.neighbour.begin(), pattern.neighbour.end(), workspace.begin());
  std::vector<int> start(pattern.start.begin(), pattern.start.end() - 1), length(un);
  for (std::size_t v = 0; v < un; ++v) length[v] = pattern.start[v + 1] - pattern.start[v];
  std::vector<int> supervariable_size(un), inverse(un), head(un), element_length(un), degree(un), work(un);
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  amd_2(n, start.data(), workspace.data(), length.data(), static_cast<int>(capacity), static_cast<int>(used),
        supervariable_size.data(), inverse.data(), ordering.data(), head.data(), element_length.data(),
        degree.data(), work.data(), control, info);
  return ordering;
}

}  // namespace

void SupernodalCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != A.cols()) throw SolverError("analyze: the matrix is not square");
  if (!A.isCompressed()) {
    Eigen::SparseMatrix<double> compressed = A;
    compressed.makeCompressed();
    analyze(static_cast<int>(compressed.rows()), compressed.outerIndexPtr(), compressed.innerIndexPtr());
    return;
  }
  analyze(static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr());
}

void SupernodalCholesky::analyze(int n, const int* column_start, const int* row) {
  // Nothing changes until the new analysis is complete: a refused pattern leaves the last one.
  const SymmetricAdjacency pattern = symmetric_adjacency(n, column_start, row);
  const std::vector<int> ordering = amd_ordering(pattern);
  SupernodalStructure structure = supernodal_symbolic(pattern, ordering.data());
  n_ = n;
  perm_ = std::move(structure.perm);
  super_ = std::move(structure.super);
  row_start_ = std::move(structure.row_start);
  row_index_ = std::move(structure.row_index);
  finish_structure();
}

SupernodalCholesky SupernodalCholesky::restricted(const std::vector<int>& index) const {
  if (static_cast<int>(index.size()) != n_)
    throw SolverError("restricted: " + std::to_string(index.size()) + " indices for " + std::to_string(n_) +
                      " unknowns");
  SupernodalCholesky r;
  std::vector<int> position(static_cast<std::size_t>(n_), -1);  // full position → restricted one
  for (int k = 0; k < n_; ++k) {
    const int kept = index[static_cast<std::size_t>(perm_[static_cast<std::size_t>(k)])];
    if (kept < 0) continue;
    position[static_cast<std::size_t>(k)] = static_cast<int>(r.perm_.size());
    r.perm_.push_back(kept);
  }
  r.n_ = static_cast<int>(r.perm_.size());
  r.row_start_.push_back(0);
  r.row_index_.reserve(row_index_.size());
  for (std::size_t s = 0; s + 1 < super_.size(); ++s) {
    int first = -1;
    for (int k = super_[s]; k < super_[s + 1] && first < 0; ++k) first = position[static_cast<std::size_t>(k)];
    if (first < 0) continue;  // every column struck out
    r.super_.push_back(first);
    for (std::int64_t p = row_start_[s]; p < row_start_[s + 1]; ++p) {
      const int kept = position[static_cast<std::size_t>(row_index_[static_cast<std::size_t>(p)])];
      if (kept >= 0) r.row_index_.push_back(kept);
    }
    r.row_start_.push_back(static_cast<std::int64_t>(r.row_index_.size()));
  }
  r.super_.push_back(r.n_);
  r.finish_structure();
  return r;
}

// The triangular solves' split (split_for_two_threads by solve work): its subtrees on two
// threads, the columns above them gathered.
void SupernodalCholesky::set_solve_split(std::vector<signed char> owner) {
  owner_ = std::move(owner);
  top_columns_.clear();
  column_is_top_.clear();
  for (auto& v : top_delta_) v.clear();
  for (auto& v : thread_tmp_) v.clear();
  if (owner_.empty()) return;
  column_is_top_.assign(static_cast<std::size_t>(n_), -1);
  for (std::size_t s = 0; s < owner_.size(); ++s)
    if (owner_[s] < 0)
      for (int k = super_[s]; k < super_[s + 1]; ++k) {
        column_is_top_[static_cast<std::size_t>(k)] = static_cast<int>(top_columns_.size());
        top_columns_.push_back(k);
      }
  for (auto& v : top_delta_) v.assign(top_columns_.size(), Row4{});
  for (auto& v : thread_tmp_) v.assign(static_cast<std::size_t>(max_rows_), Row4{});
}

// The arrays derived from perm_, super_, row_start_ and row_index_.
void SupernodalCholesky::finish_structure() {
  const std::size_t nsuper = super_.size() - 1;
  inverse_perm_.assign(static_cast<std::size_t>(n_), 0);
  for (int k = 0; k < n_; ++k) inverse_perm_[static_cast<std::size_t>(perm_[static_cast<std::size_t>(k)])] = k;
  super_of_column_.assign(static_cast<std::size_t>(n_), 0);
  value_start_.assign(nsuper + 1, 0);
  max_rows_ = 0;
  nonzeros_ = 0;
  for (std::size_t s = 0; s < nsuper; ++s) {
    const int cols = super_[s + 1] - super_[s];
    const std::int64_t rows = row_start_[s + 1] - row_start_[s];
    for (int k = super_[s]; k < super_[s + 1]; ++k) super_of_column_[static_cast<std::size_t>(k)] = static_cast<int>(s);
    max_rows_ = std::max(max_rows_, static_cast<int>(rows));
    value_start_[s + 1] = value_start_[s] + rows * cols;
    nonzeros_ += rows * cols - static_cast<long long>(cols) * (cols - 1) / 2;
  }
  values_.reset();
  solve_start_.clear();
  factored_on_two_threads_ = false;
  set_solve_split({});
  work_.clear();
  tmp_.clear();
}

// The packed blocks hold the strict lower triangles: with the inverse pivots, one double per
// non-zero.
long long SupernodalCholesky::factor_bytes() const {
  return nonzeros_ * 8 + static_cast<long long>(row_index_.size()) * 4;
}

// Column j' = inverse_perm(j) of the permuted matrix takes the entries of A's column j whose
// permuted row is ≥ j'; A stores both triangles, so every off-diagonal pair lands once.
void SupernodalCholesky::permute_lower(const Eigen::SparseMatrix<double>& A) {
  const int* Ap = A.outerIndexPtr();
  const int* Ai = A.innerIndexPtr();
  const double* Ax = A.valuePtr();
  const int* ip = inverse_perm_.data();
  lower_start_.assign(static_cast<std::size_t>(n_) + 1, 0);
  for (int j = 0; j < n_; ++j) {
    const int jp = ip[j];
    for (int p = Ap[j]; p < Ap[j + 1]; ++p) lower_start_[static_cast<std::size_t>(jp) + 1] += ip[Ai[p]] >= jp ? 1 : 0;
  }
  for (int j = 0; j < n_; ++j) lower_start_[static_cast<std::size_t>(j) + 1] += lower_start_[static_cast<std::size_t>(j)];
  const std::size_t count = static_cast<std::size_t>(lower_start_.back());
  lower_row_.resize(count);
  lower_value_.resize(count);
  diagonal_.assign(static_cast<std::size_t>(n_), 0.0);
  for (int j = 0; j < n_; ++j) {
    const int jp = ip[j];
    int q = lower_start_[static_cast<std::size_t>(jp)];
    for (int p = Ap[j]; p < Ap[j + 1]; ++p) {
      const int ir = ip[Ai[p]];
      if (ir < jp) continue;
      lower_row_[static_cast<std::size_t>(q)] = ir;
      lower_value_[static_cast<std::size_t>(q)] = Ax[p];
      if (ir == jp) diagonal_[static_cast<std::size_t>(jp)] = Ax[p];
      ++q;
    }
  }
}

// Left-looking: supernode s gathers the updates of every earlier supernode d whose rows reach
// its columns. Each d waits in a linked list keyed by the supernode that holds its next row
// (CHOLMOD's and Ng & Peyton's scheme), so each d is visited only by the supernodes it updates.
// The factorization builds each supernode's block column-major (rows × cols); the solves read
// it in another order, so once factored each block is rewritten as
//   the strict lower triangle of its diagonal block, packed by columns (column j holds rows
//   j+1 .. cols−1: the diagonal lives on as inverse_pivot_, the upper triangle is zeros), then
//   the rows below in groups of eight columns (the last one narrower), each group row by row:
//   entry (i, j0 + k) of the group at columns j0.. of width W sits at W·i + k,
// the order in which the passes read it (the backward pass from the end). Every row of a group
// of eight is one cache line, read whole: the column-major block had the passes read eight
// lines a row apart at a time, and the prefetchers followed neither pass's stream well.
// ×4 solve in the benchmark 4.41–4.60 → 4.10–4.21 ms in interleaved pairs; the rewrite costs
// the factorization ~5 ms of its ~55.
// The packed blocks move down to solve_start_, each of the two halves rewritten in ascending
// order (a block's new place never reaches past its old end, and it is copied out first): the
// passes then stream only the entries they use. The full diagonal blocks had been a quarter of
// the values on a mesh's factor (×4: 2.4 of 9.6 M), all fetched by the prefetches.
namespace {
std::int64_t packed_diagonal_entries(std::int64_t cols) { return cols * (cols - 1) / 2; }
// Offset of column j's entries (rows j+1 ..) in a packed strict lower triangle of `cols` columns.
std::ptrdiff_t packed_column(int j, int cols) {
  return static_cast<std::ptrdiff_t>(j) * (2 * cols - j - 1) / 2;
}
}  // namespace

std::int64_t SupernodalCholesky::solve_block_entries(std::size_t s) const {
  const std::int64_t cols = super_[s + 1] - super_[s];
  const std::int64_t rows = row_start_[s + 1] - row_start_[s];
  return packed_diagonal_entries(cols) + cols * (rows - cols);
}

void SupernodalCholesky::arrange_for_solves(ParallelFor* pool) {
  const int num_super = num_supernodes();
  // Both threads above ~0.5 MB of values (a few tens of µs of copying), halves of the values,
  // not of the supernodes: the big ones are all near the end.
  constexpr std::int64_t kValuesWorthTwoThreads = 1 << 16;
  const bool two_threads = pool && pool->threads() >= 2 && value_start_.back() >= kValuesWorthTwoThreads;
  std::size_t split = static_cast<std::size_t>(num_super);
  if (two_threads) {
    const auto middle = static_cast<std::size_t>(
        std::lower_bound(value_start_.begin(), value_start_.end(), value_start_.back() / 2) - value_start_.begin());
    split = std::min(middle, static_cast<std::size_t>(num_super));
  }
  solve_start_.assign(static_cast<std::size_t>(num_super), 0);
  for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, split}, {split, static_cast<std::size_t>(num_super)}}) {
    std::int64_t at = begin < static_cast<std::size_t>(num_super) ? value_start_[begin] : 0;
    for (std::size_t s = begin; s < end; ++s) {
      solve_start_[s] = at;
      at += solve_block_entries(s);
    }
  }
  std::vector<double> scratch[2];
  auto arrange = [&](std::size_t begin, std::size_t end, int chunk) {
    std::vector<double>& column_major = scratch[static_cast<std::size_t>(chunk)];
    for (std::size_t s = begin; s < end; ++s) {
      const int cols = super_[s + 1] - super_[s];
      const int rows = static_cast<int>(row_start_[s + 1] - row_start_[s]);
      const int below = rows - cols;
      const double* old_block = values_.get() + value_start_[s];
      column_major.assign(old_block, old_block + static_cast<std::ptrdiff_t>(rows) * cols);
      auto old_entry = [&](int i, int j) {
        return column_major[static_cast<std::size_t>(j) * static_cast<std::size_t>(rows) + static_cast<std::size_t>(i)];
      };
      double* Ls = values_.get() + solve_start_[s];
      for (int j = 0; j < cols; ++j)
        for (int i = j + 1; i < cols; ++i) Ls[packed_column(j, cols) + (i - j - 1)] = old_entry(i, j);
      double* group = Ls + packed_diagonal_entries(cols);
      for (int j0 = 0; j0 < cols;) {
        const int width = std::min(8, cols - j0);
        for (int i = 0; i < below; ++i)
          for (int k = 0; k < width; ++k) group[static_cast<std::ptrdiff_t>(i) * width + k] = old_entry(cols + i, j0 + k);
        group += static_cast<std::ptrdiff_t>(width) * below;
        j0 += width;
      }
    }
  };
  if (two_threads)
    pool->run_beside([&] { arrange(0, split, 0); }, [&] { arrange(split, static_cast<std::size_t>(num_super), 1); });
  else
    arrange(0, static_cast<std::size_t>(num_super), 0);
}

bool SupernodalCholesky::factorize(const Eigen::SparseMatrix<double>& A, ParallelFor* pool) {
  if (A.rows() != n_ || A.cols() != n_)
    throw SolverError("factorize: the matrix has " + std::to_string(A.rows()) + " rows, the analysis " +
                      std::to_string(n_));
  permute_lower(A);
  bool factored = false;
  try {
    factored = factorize_permuted(pool);
  } catch (...) {
    release_permuted_copy();
    values_.reset();  // partly factored: no solve may read it
    throw;
  }
  release_permuted_copy();
  if (!factored) {
    values_.reset();
    return false;
  }
  inverse_pivot_.resize(static_cast<std::size_t>(n_));
  for (int s = 0; s < num_supernodes(); ++s) {
    const int k1 = super_[static_cast<std::size_t>(s)], cols = super_[static_cast<std::size_t>(s) + 1] - k1;
    const auto rows = row_start_[static_cast<std::size_t>(s) + 1] - row_start_[static_cast<std::size_t>(s)];
    const double* Ls = values_.get() + value_start_[static_cast<std::size_t>(s)];
    for (int j = 0; j < cols; ++j) inverse_pivot_[static_cast<std::size_t>(k1 + j)] = 1.0 / Ls[j * rows + j];
  }
  try {
    arrange_for_solves(pool);
  } catch (...) {
    values_.reset();  // half rewritten: no solve may read it
    throw;
  }
  work_.assign(static_cast<std::size_t>(n_), Row4{});
  tmp_.assign(static_cast<std::size_t>(max_rows_), Row4{});
  return true;
}

// The permuted copy of A is needed only while factoring (the solves read the factor).
void SupernodalCholesky::release_permuted_copy() {
  std::vector<int>().swap(lower_start_);
  std::vector<int>().swap(lower_row_);
  std::vector<double>().swap(lower_value_);
  std::vector<double>().swap(diagonal_);
}

// One thread's scratch for the left-looking loop. `head` holds the lists of supernodes waiting
// to update each later one; a thread pushes only its own supernodes, into its own lists.
struct SupernodalCholesky::Workspace {
  std::vector<int> row_map, row_owner, head;
  // Written before read: left uninitialized, so its pages are touched only as far as used.
  std::unique_ptr<double[]> update;
  Workspace(int n, int num_super, int max_rows)
      : row_map(static_cast<std::size_t>(n), 0),
        row_owner(static_cast<std::size_t>(n), -1),
        head(static_cast<std::size_t>(num_super), -1),
        update(new double[static_cast<std::size_t>(max_rows) * static_cast<std::size_t>(max_rows)]) {}
};

// Assembles, updates and factors supernode s. Returns false for a pivot that is not positive.
bool SupernodalCholesky::factor_supernode(int s, Workspace& w) {
  const int* Cp = lower_start_.data();
  const int* Ci = lower_row_.data();
  const double* Cx = lower_value_.data();
  const int k1 = super_[static_cast<std::size_t>(s)], k2 = super_[static_cast<std::size_t>(s) + 1];
  const int cols = k2 - k1;
  const int* rows = row_index_.data() + row_start_[static_cast<std::size_t>(s)];
  const int nrows = static_cast<int>(row_start_[static_cast<std::size_t>(s) + 1] - row_start_[static_cast<std::size_t>(s)]);
  double* Ls = values_.get() + value_start_[static_cast<std::size_t>(s)];
  std::fill(Ls, Ls + static_cast<std::ptrdiff_t>(nrows) * cols, 0.0);  // first touch, in cache
  for (int i = 0; i < nrows; ++i) {
    w.row_map[static_cast<std::size_t>(rows[i])] = i;
    w.row_owner[static_cast<std::size_t>(rows[i])] = s;
  }
  for (int j = k1; j < k2; ++j) {
    double* col = Ls + static_cast<std::ptrdiff_t>(j - k1) * nrows;
    for (int p = Cp[j]; p < Cp[j + 1]; ++p) {
      const std::size_t row = static_cast<std::size_t>(Ci[p]);
      if (w.row_owner[row] != s) throw SolverError("factorize: the matrix has entries outside the analyzed pattern");
      col[w.row_map[row]] = Cx[p];
    }
  }

  for (int d = w.head[static_cast<std::size_t>(s)]; d != -1;) {
    const int d_next = next_[static_cast<std::size_t>(d)];
    const int d_cols = super_[static_cast<std::size_t>(d) + 1] - super_[static_cast<std::size_t>(d)];
    const int* d_rows = row_index_.data() + row_start_[static_cast<std::size_t>(d)];
    const int d_nrows = static_cast<int>(row_start_[static_cast<std::size_t>(d) + 1] - row_start_[static_cast<std::size_t>(d)]);
    const double* Ld = values_.get() + value_start_[static_cast<std::size_t>(d)];
    const int p1 = next_row_[static_cast<std::size_t>(d)];
    int p2 = p1;
    while (p2 < d_nrows && d_rows[p2] < k2) ++p2;
    const int in_s = p2 - p1, below = d_nrows - p1;  // rows in s's columns; rows from p1 on
    // update(i, j) = Σ_k Ld(p1 + i, k) Ld(p1 + j, k) for j < in_s, i ≥ j; then subtracted
    // from s's block at the rows' positions. Big blocks (near the root) go through Eigen's
    // blocked product; the many small ones through loops without its set-up cost.
    const double* Lp = Ld + p1;
    double* update = w.update.get();
    if (static_cast<long long>(below) * in_s * d_cols >= kDenseProductWork) {
      Eigen::Map<const Eigen::MatrixXd, 0, Stride> rows_from_p1(Lp, below, d_cols, Stride(d_nrows));
      Eigen::Map<Eigen::MatrixXd> u(update, below, in_s);
      u.noalias() = rows_from_p1 * rows_from_p1.topRows(in_s).transpose();
    } else {
      for (int j = 0; j < in_s; ++j) {
        double* u = update + static_cast<std::ptrdiff_t>(j) * below;
        for (int i = j; i < below; ++i) u[i] = 0.0;
        for (int k = 0; k < d_cols; ++k) {
          const double* lk = Lp + static_cast<std::ptrdiff_t>(k) * d_nrows;
          const double a = lk[j];
          for (int i = j; i < below; ++i) u[i] += lk[i] * a;
        }
      }
    }
    for (int j = 0; j < in_s; ++j) {
      const double* u = update + static_cast<std::ptrdiff_t>(j) * below;
      double* target = Ls + static_cast<std::ptrdiff_t>(d_rows[p1 + j] - k1) * nrows;
      for (int i = j; i < below; ++i) target[w.row_map[static_cast<std::size_t>(d_rows[p1 + i])]] -= u[i];
    }
    if (p2 < d_nrows) {
      const int t = super_of_column_[static_cast<std::size_t>(d_rows[p2])];
      next_row_[static_cast<std::size_t>(d)] = p2;
      next_[static_cast<std::size_t>(d)] = w.head[static_cast<std::size_t>(t)];
      w.head[static_cast<std::size_t>(t)] = d;
    }
    d = d_next;
  }

  if (!factor_block(Ls, nrows, cols, diagonal_.data() + k1)) return false;
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(nrows) * cols; ++i)
    if (!std::isfinite(Ls[i])) return false;
  if (nrows > cols) {
    const int t = super_of_column_[static_cast<std::size_t>(rows[cols])];
    next_row_[static_cast<std::size_t>(s)] = cols;
    next_[static_cast<std::size_t>(s)] = w.head[static_cast<std::size_t>(t)];
    w.head[static_cast<std::size_t>(t)] = s;
  }
  return true;
}

// Splits the supernodal elimination tree for two threads: disjoint subtrees, whose updates
// stay inside them, go to thread 0 or 1; what remains above them (owner −1) runs afterwards on
// one thread. Greedy: expand the heaviest subtree into its children while that shortens the
// estimated makespan. A supernode costs, for the factorization, ~ columns × rows² (its own and
// its updates' flops); for the solves, columns × rows (its entries).
// Empty when one thread is as good.
std::vector<signed char> SupernodalCholesky::split_for_two_threads(SplitCost kind) const {
  const int num_super = num_supernodes();
  std::vector<int> parent(static_cast<std::size_t>(num_super), -1);
  std::vector<double> cost(static_cast<std::size_t>(num_super)), subtree(static_cast<std::size_t>(num_super), 0.0);
  std::vector<int> child_count(static_cast<std::size_t>(num_super) + 1, 0);
  double total = 0.0;
  for (int s = 0; s < num_super; ++s) {
    const std::size_t us = static_cast<std::size_t>(s);
    const int cols = super_[us + 1] - super_[us];
    const double rows = static_cast<double>(row_start_[us + 1] - row_start_[us]);
    cost[us] = kind == SplitCost::factorization ? cols * rows * rows : cols * rows;
    total += cost[us];
    subtree[us] += cost[us];
    if (rows > cols) {
      parent[us] = super_of_column_[static_cast<std::size_t>(row_index_[static_cast<std::size_t>(row_start_[us]) + static_cast<std::size_t>(cols)])];
      subtree[static_cast<std::size_t>(parent[us])] += subtree[us];
      ++child_count[static_cast<std::size_t>(parent[us])];
    }
  }
  // Children in compressed rows.
  std::vector<int> child_start(static_cast<std::size_t>(num_super) + 1, 0), children(static_cast<std::size_t>(num_super));
  for (int s = 0; s < num_super; ++s) child_start[static_cast<std::size_t>(s) + 1] = child_start[static_cast<std::size_t>(s)] + child_count[static_cast<std::size_t>(s)];
  std::vector<int> fill(child_start.begin(), child_start.end() - 1);
  std::vector<int> candidates;
  for (int s = 0; s < num_super; ++s) {
    const int p = parent[static_cast<std::size_t>(s)];
    if (p >= 0) children[static_cast<std::size_t>(fill[static_cast<std::size_t>(p)]++)] = s;
    else candidates.push_back(s);
  }

  std::vector<signed char> owner(static_cast<std::size_t>(num_super), -1);
  double above = 0.0, best = total;
  std::vector<std::pair<int, int>> best_assignment;  // (subtree root, thread)
  for (int step = 0; step < 256 && !candidates.empty(); ++step) {
    std::sort(candidates.begin(), candidates.end(),
              [&](int a, int b) { return subtree[static_cast<std::size_t>(a)] > subtree[static_cast<std::size_t>(b)]; });
    double bin[2] = {0.0, 0.0};
    std::vector<std::pair<int, int>> assignment;
    for (int c : candidates) {
      const int t = bin[0] <= bin[1] ? 0 : 1;
      bin[t] += subtree[static_cast<std::size_t>(c)];
      assignment.emplace_back(c, t);
    }
    const double makespan = above + std::max(bin[0], bin[1]);
    if (makespan < best) {
      best = makespan;
      best_assignment = std::move(assignment);
    }
    // Expand the heaviest subtree: its root moves above, its children become candidates.
    const int heaviest = candidates.front();
    candidates.erase(candidates.begin());
    above += cost[static_cast<std::size_t>(heaviest)];
    for (int k = child_start[static_cast<std::size_t>(heaviest)]; k < child_start[static_cast<std::size_t>(heaviest) + 1]; ++k)
      candidates.push_back(children[static_cast<std::size_t>(k)]);
  }
  // Not worth waking a second thread: too little work (~0.3 ms of flops; a solve of ~30k
  // entries takes ~50 µs, a few wake-ups) or too little gain.
  const double too_little = kind == SplitCost::factorization ? 1e6 : 3e4;
  if (total < too_little || best > 0.85 * total) return {};
  std::vector<int> stack;
  for (const auto& [root, thread] : best_assignment) {
    stack.push_back(root);
    while (!stack.empty()) {
      const int s = stack.back();
      stack.pop_back();
      owner[static_cast<std::size_t>(s)] = static_cast<signed char>(thread);
      for (int k = child_start[static_cast<std::size_t>(s)]; k < child_start[static_cast<std::size_t>(s) + 1]; ++k)
        stack.push_back(children[static_cast<std::size_t>(k)]);
    }
  }
  return owner;
}

bool SupernodalCholesky::factorize_permuted(ParallelFor* pool) {
  const int num_super = num_supernodes();
  values_.reset(new double[static_cast<std::size_t>(value_start_.back())]);  // zeroed block by block
  next_.assign(static_cast<std::size_t>(num_super), -1);
  next_row_.assign(static_cast<std::size_t>(num_super), 0);
  Workspace first(n_, num_super, max_rows_);
  // The factorization and the solves split the tree each by their own work: balanced by
  // flops, the armadillo's solves had 40% and 60% of the entries on the two threads.
  std::vector<signed char> owner;
  if (pool && pool->threads() >= 2) owner = split_for_two_threads(SplitCost::factorization);
  const bool split = !owner.empty();
  factored_on_two_threads_ = split;
  set_solve_split(pool && pool->threads() >= 2 ? split_for_two_threads(SplitCost::solve) : std::vector<signed char>{});
  if (!split) {
    for (int s = 0; s < num_super; ++s)
      if (!factor_supernode(s, first)) return false;
    return true;
  }
  Workspace second(n_, num_super, max_rows_);
  bool ok[2] = {true, true};
  auto run = [&](int thread, Workspace& w) {
    for (int s = 0; s < num_super && ok[thread]; ++s)
      if (owner[static_cast<std::size_t>(s)] == thread) ok[thread] = factor_supernode(s, w);
  };
  pool->run_beside([&] { run(0, first); }, [&] { run(1, second); });
  if (!ok[0] || !ok[1]) return false;
  // The second thread's waiting lists join the first's for the supernodes above the split.
  // (A list is live only for supernodes not factored yet: those above.)
  for (int t = 0; t < num_super; ++t) {
    int d = second.head[static_cast<std::size_t>(t)];
    if (owner[static_cast<std::size_t>(t)] >= 0 || d == -1) continue;
    while (next_[static_cast<std::size_t>(d)] != -1) d = next_[static_cast<std::size_t>(d)];
    next_[static_cast<std::size_t>(d)] = first.head[static_cast<std::size_t>(t)];
    first.head[static_cast<std::size_t>(t)] = second.head[static_cast<std::size_t>(t)];
  }
  for (int s = 0; s < num_super; ++s)
    if (owner[static_cast<std::size_t>(s)] < 0 && !factor_supernode(s, first)) return false;
  return true;
}

// The solves read the factor's values in storage order (the backward solve in reverse), a few KB
// per supernode between dependency chains, and the hardware prefetcher loses that stream. Asking
// for the values 4 KB ahead took the ×4 solve from 9.8–11.0 to 7.5–8.6 ms and the ×16 one from
// 53–65 to 37 ms on two threads (16–128 KB ahead did no better; the row indices' stream, 4 B a
// row, gained nothing more). The lines are requested as non-temporal (the values are not read
// again before the other pass, and in L2 they displaced the solve vector): the solve alone on
// ×4 6.0 → 5.1–5.2 ms (harness).
// The requests go out as the rows below the diagonal blocks (most of the values) are read, one
// per row, 4 KB ahead of it, which also covers the diagonal blocks that follow in storage.
// Requests for a whole block at once, at the start of each supernode, had left the demand
// loads queued behind them (×4 harness, two threads: 4.07–4.12 → 3.59–3.69 ms with the rows'
// requests instead; 3.39–3.49 → 3.19–3.22 ms without the diagonal blocks' bursts too; one
// thread 7.1–7.2 → 5.0 ms; 2 and 12 KB ahead no better, one request per line instead of per
// row slower).
namespace {
constexpr std::int64_t kPrefetchAhead = 4096;  // bytes
}  // namespace

namespace {
// The line kPrefetchAhead bytes past p in the pass's direction. Integer arithmetic: the
// address may lie outside the factor, which a prefetch never faults on.
template <bool Forward>
inline void prefetch_ahead_of(const double* p) {
  const auto at = reinterpret_cast<std::uintptr_t>(p) + static_cast<std::uintptr_t>(Forward ? kPrefetchAhead : -kPrefetchAhead);
  prefetch_line_once(reinterpret_cast<const void*>(at));
}
// The parts below the diagonal blocks come in groups of up to eight columns, each group's
// entries row by row (see arrange_for_solves); W is a group's width. Each row's sum is a chain
// of W multiply-adds, the rows independent of one another.

// tmp[i] += Σ_k g(i, k) y[k] (forward, supernodes of several groups).
template <int W>
void forward_group(const double* g, int below, const Row4* y, Row4* tmp) {
  Row4 yk[W];
  for (int k = 0; k < W; ++k) yk[k] = y[k];
  for (int i = 0; i < below; ++i, g += W) {
    prefetch_ahead_of<true>(g);
    Row4 t = tmp[i];
    for (int k = 0; k < W; ++k) t += g[k] * yk[k];
    tmp[i] = t;
  }
}

// w[row i] −= Σ_k g(i, k) y[k] straight to the scattered rows (forward, a supernode of one
// group: no buffer to clear, fill and read back); with `top_delta`, rows above the two-thread
// split gather there instead.
template <int W>
void forward_single_group(const double* g, int below, const Row4* y, const int* rows_below, Row4* w, Row4* top_delta,
                          const int* column_is_top) {
  Row4 yk[W];
  for (int k = 0; k < W; ++k) yk[k] = y[k];
  for (int i = 0; i < below; ++i, g += W) {
    prefetch_ahead_of<true>(g);
    Row4 t = g[0] * yk[0];
    for (int k = 1; k < W; ++k) t += g[k] * yk[k];
    const int r = rows_below[i];
    const int slot = top_delta ? column_is_top[r] : -1;
    if (slot >= 0)
      top_delta[slot] += t;
    else
      w[r] -= t;
  }
}

// x[k] −= Σ_i g(i, k) tmp[i] (backward), rows bottom to top. Groups narrower than five split
// each sum over R interleaved sets of rows, so that about eight chains of multiply-adds run
// side by side (W·R: 8, 8, 9, 8 for W = 1..4), where one chain per column would leave the FMA
// pipes waiting on their latency.
template <int W>
void backward_group(const double* g, int below, const Row4* tmp, Row4* x) {
  constexpr int R = W == 1 ? 8 : W == 2 ? 4 : W == 3 ? 3 : W == 4 ? 2 : 1;
  Row4 a[R][W]{};
  int i = below - 1;
  const double* gi = g + static_cast<std::ptrdiff_t>(W) * (below - 1);
  for (; i >= R - 1; i -= R, gi -= R * W)
    for (int r = 0; r < R; ++r) {
      if (r * W % 8 == 0) prefetch_ahead_of<false>(gi - r * W);  // about one per 64 bytes read
      const Row4 t = tmp[i - r];
      for (int k = W - 1; k >= 0; --k) a[r][k] += gi[k - r * W] * t;
    }
  for (; i >= 0; --i, gi -= W) {
    prefetch_ahead_of<false>(gi);
    const Row4 t = tmp[i];
    for (int k = W - 1; k >= 0; --k) a[0][k] += gi[k] * t;
  }
  for (int k = 0; k < W; ++k) {
    Row4 sum = a[0][k];
    for (int r = 1; r < R; ++r) sum += a[r][k];
    x[k] -= sum;
  }
}

template <typename F>
void with_group_width(int width, F&& f) {
  switch (width) {
    case 1: f(std::integral_constant<int, 1>{}); break;
    case 2: f(std::integral_constant<int, 2>{}); break;
    case 3: f(std::integral_constant<int, 3>{}); break;
    case 4: f(std::integral_constant<int, 4>{}); break;
    case 5: f(std::integral_constant<int, 5>{}); break;
    case 6: f(std::integral_constant<int, 6>{}); break;
    case 7: f(std::integral_constant<int, 7>{}); break;
    default: f(std::integral_constant<int, 8>{}); break;
  }
}
}  // namespace

// Each factor entry costs one broadcast multiply-add on a whole padded row (simd_row.h): for
// three right-hand sides this does the work of per-supernode BLAS calls in far fewer
// instructions. With `top_delta`, updates of rows above the two-thread split are gathered
// there instead of in w (the other thread may be updating the same rows).
void SupernodalCholesky::forward_supernode(int s, Row4* w, Row4* tmp, Row4* top_delta) const {
  const int k1 = super_[static_cast<std::size_t>(s)], cols = super_[static_cast<std::size_t>(s) + 1] - k1;
  const int rows = static_cast<int>(row_start_[static_cast<std::size_t>(s) + 1] - row_start_[static_cast<std::size_t>(s)]);
  const int* ri = row_index_.data() + row_start_[static_cast<std::size_t>(s)];
  const double* Ls = values_.get() + solve_start_[static_cast<std::size_t>(s)];
  Row4* y = w + k1;
  const double* inverse_pivot = inverse_pivot_.data() + k1;
  // Diagonal block (its strict lower triangle packed by columns: column(j)[d] = L(j+1+d, j)):
  // dense forward substitution on consecutive rows, four columns per pass over the rows below
  // them (a quarter of the loads and stores; each row's updates in the same order as one
  // column at a time).
  auto column = [&](int j) { return Ls + packed_column(j, cols); };
  int j = 0;
  for (; j + 4 <= cols; j += 4) {
    const double *c0 = column(j), *c1 = column(j + 1), *c2 = column(j + 2), *c3 = column(j + 3);
    const Row4 y0 = y[j] * inverse_pivot[j];
    const Row4 y1 = (y[j + 1] - c0[0] * y0) * inverse_pivot[j + 1];
    const Row4 y2 = ((y[j + 2] - c0[1] * y0) - c1[0] * y1) * inverse_pivot[j + 2];
    const Row4 y3 = (((y[j + 3] - c0[2] * y0) - c1[1] * y1) - c2[0] * y2) * inverse_pivot[j + 3];
    y[j] = y0, y[j + 1] = y1, y[j + 2] = y2, y[j + 3] = y3;
    for (int i = j + 4, d = 3; i < cols; ++i, ++d) {  // d: row i's place in column j
      Row4 t = y[i];
      t -= c0[d] * y0;
      t -= c1[d - 1] * y1;
      t -= c2[d - 2] * y2;
      t -= c3[d - 3] * y3;
      y[i] = t;
    }
  }
  for (; j < cols; ++j) {
    const double* col = column(j);
    const Row4 yj = y[j] * inverse_pivot[j];
    y[j] = yj;
    for (int i = j + 1; i < cols; ++i) y[i] -= col[i - j - 1] * yj;
  }
  // Below the block: L_below · y_block subtracted at the scattered rows, through tmp when the
  // block has more than one group of columns.
  const int below = rows - cols;
  if (below == 0) return;
  const double* group = Ls + packed_diagonal_entries(cols);
  if (cols <= 8) {  // most supernodes of a mesh's factor
    with_group_width(cols, [&](auto W) {
      forward_single_group<W>(group, below, y, ri + cols, w, top_delta, column_is_top_.data());
    });
    return;
  }
  for (int i = 0; i < below; ++i) tmp[i] = Row4{};
  for (j = 0; j < cols; j += 8, group += 8 * static_cast<std::ptrdiff_t>(below))
    with_group_width(std::min(8, cols - j), [&](auto W) { forward_group<W>(group, below, y + j, tmp); });
  if (top_delta) {
    for (int i = 0; i < below; ++i) {
      const int r = ri[cols + i];
      const int slot = column_is_top_[static_cast<std::size_t>(r)];
      if (slot >= 0)
        top_delta[slot] += tmp[i];
      else
        w[r] -= tmp[i];
    }
  } else {
    for (int i = 0; i < below; ++i) w[ri[cols + i]] -= tmp[i];
  }
}

void SupernodalCholesky::backward_supernode(int s, Row4* w, Row4* tmp) const {
  const int k1 = super_[static_cast<std::size_t>(s)], cols = super_[static_cast<std::size_t>(s) + 1] - k1;
  const int rows = static_cast<int>(row_start_[static_cast<std::size_t>(s) + 1] - row_start_[static_cast<std::size_t>(s)]);
  const int* ri = row_index_.data() + row_start_[static_cast<std::size_t>(s)];
  const double* Ls = values_.get() + solve_start_[static_cast<std::size_t>(s)];
  Row4* x = w + k1;
  const int below = rows - cols;
  // x_block −= L_belowᵀ · x_below (gathered once).
  // The backward pass visits the supernodes in decreasing storage order, so each block is read
  // from its end to its start too (groups right to left, rows bottom to top): one descending
  // stream for the prefetchers instead of short ascending runs stepping backwards, whose lines
  // fetched ahead belonged to the block just done.
  if (below > 0) {
    for (int i = below - 1; i >= 0; --i) tmp[i] = w[ri[cols + i]];
    // The forward pass's groups, last first.
    const double* B = Ls + packed_diagonal_entries(cols);
    for (int j = (cols - 1) / 8 * 8; j >= 0; j -= 8)
      with_group_width(std::min(8, cols - j), [&](auto W) {
        backward_group<W>(B + static_cast<std::ptrdiff_t>(j) * below, below, tmp, x + j);
      });
  }
  // Diagonal block: dense backward substitution with its transpose, by rows of Lᵀ: once x[i]
  // is final it leaves every x[j < i] at once, so the updates are independent instead of one
  // dot product's chain per column.
  // Four rows of Lᵀ per pass over the columns left of them, as in the forward solve (there the
  // four entries of a column are adjacent in memory, where one row of Lᵀ at a time strides).
  const double* inverse_pivot = inverse_pivot_.data() + k1;
  // L(row, col), row > col, in the packed triangle
  auto entry = [&](int row, int col) -> const double& { return Ls[packed_column(col, cols) + (row - col - 1)]; };
  int i = cols - 1;
  for (; i >= 3; i -= 4) {
    const Row4 x0 = x[i] * inverse_pivot[i];
    const Row4 x1 = (x[i - 1] - entry(i, i - 1) * x0) * inverse_pivot[i - 1];
    const Row4 x2 = ((x[i - 2] - entry(i, i - 2) * x0) - entry(i - 1, i - 2) * x1) * inverse_pivot[i - 2];
    const Row4 x3 =
        (((x[i - 3] - entry(i, i - 3) * x0) - entry(i - 1, i - 3) * x1) - entry(i - 2, i - 3) * x2) * inverse_pivot[i - 3];
    x[i] = x0, x[i - 1] = x1, x[i - 2] = x2, x[i - 3] = x3;
    for (int j = i - 4; j >= 0; --j) {  // right to left, as the rest of the pass reads memory
      const double* c = &entry(i - 3, j);  // L(i−3..i, j), adjacent
      Row4 t = x[j];
      t -= c[3] * x0;
      t -= c[2] * x1;
      t -= c[1] * x2;
      t -= c[0] * x3;
      x[j] = t;
    }
  }
  for (; i >= 0; --i) {
    const Row4 xi = x[i] * inverse_pivot[i];
    x[i] = xi;
    for (int j = i - 1; j >= 0; --j) x[j] -= entry(i, j) * xi;
  }
}

void SupernodalCholesky::solve_in_place(Eigen::MatrixX3d& B, ParallelFor* pool) const {
  if (B.rows() != n_)
    throw SolverError("solve: right-hand side has " + std::to_string(B.rows()) + " rows, the system " +
                      std::to_string(n_));
  if (!values_) throw SolverError("solve called before a successful factorization");
  Row4* w = work_.data();
  // The permutations in and out read and write B at scattered rows, three columns apart: on
  // big systems they are worth both threads (×4: ~1.5 ms of the 11 ms solve on one).
  auto permuted_rows = [&](const std::function<void(int, int)>& body) {
    const auto rows = [&](std::size_t begin, std::size_t end, int) { body(static_cast<int>(begin), static_cast<int>(end)); };
    if (pool)
      pool->run_rows(static_cast<std::size_t>(n_), rows);
    else
      rows(0, static_cast<std::size_t>(n_), 0);
  };
  permuted_rows([&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      const int r = perm_[static_cast<std::size_t>(k)];
      w[k] = Row4{B(r, 0), B(r, 1), B(r, 2), 0.0};
    }
  });
  solve_in_factor_order(w, pool);
  permuted_rows([&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      const int r = perm_[static_cast<std::size_t>(k)];
      for (int c = 0; c < 3; ++c) B(r, c) = w[k][c];
    }
  });
}

void SupernodalCholesky::solve_in_factor_order(Row4* w, ParallelFor* pool) const {
  if (!values_) throw SolverError("solve called before a successful factorization");
  const int num_super = num_supernodes();
  if (pool && pool->threads() >= 2 && !owner_.empty()) {
    // Forward: the two threads' subtrees side by side, then the part above them, which also
    // takes the updates they gathered. Backward: the part above first, then the subtrees.
    auto forward_subtrees = [&](int thread) {
      for (int s = 0; s < num_super; ++s)
        if (owner_[static_cast<std::size_t>(s)] == thread)
          forward_supernode(s, w, thread_tmp_[static_cast<std::size_t>(thread)].data(),
                            top_delta_[static_cast<std::size_t>(thread)].data());
    };
    pool->run_beside([&] { forward_subtrees(0); }, [&] { forward_subtrees(1); });
    for (std::size_t t = 0; t < top_columns_.size(); ++t) {
      w[top_columns_[t]] -= top_delta_[0][t] + top_delta_[1][t];
      top_delta_[0][t] = top_delta_[1][t] = Row4{};
    }
    for (int s = 0; s < num_super; ++s)
      if (owner_[static_cast<std::size_t>(s)] < 0) forward_supernode(s, w, tmp_.data(), nullptr);
    for (int s = num_super - 1; s >= 0; --s)
      if (owner_[static_cast<std::size_t>(s)] < 0) backward_supernode(s, w, tmp_.data());
    auto backward_subtrees = [&](int thread) {
      for (int s = num_super - 1; s >= 0; --s)
        if (owner_[static_cast<std::size_t>(s)] == thread) backward_supernode(s, w, thread_tmp_[static_cast<std::size_t>(thread)].data());
    };
    pool->run_beside([&] { backward_subtrees(0); }, [&] { backward_subtrees(1); });
  } else {
    for (int s = 0; s < num_super; ++s) forward_supernode(s, w, tmp_.data(), nullptr);
    for (int s = num_super - 1; s >= 0; --s) backward_supernode(s, w, tmp_.data());
  }
}

}  // namespace arapedit
