#include "solver/anderson_acceleration.h"

#include <algorithm>
#include <string>

#include <Eigen/Cholesky>

#include "geometry/errors.h"
#include "solver/parallel_for.h"

namespace arapedit {
namespace {
// Elements per block of the fused pass: the block's slices of f and of the new difference
// stay in L1 while every history column's dot products read them again.
constexpr Eigen::Index kBlock = 1024;
}  // namespace

AndersonAccelerator::AndersonAccelerator(int history, Eigen::Index size)
    : history_(history < 1 ? 1 : history),
      previous_f_(size),
      previous_g_(size),
      dF_(size, history_),
      dG_(size, history_),
      gram_(Eigen::MatrixXd::Zero(history_, history_)) {}

void AndersonAccelerator::reset() {
  count_ = 0;
  newest_ = -1;
  has_previous_ = false;
}

// One pass over [begin, end) in blocks: f = g − x becomes the previous residual, the new
// differences go into column newest_, and `sums` accumulates the new column's gram row and
// dFᵀ f (count_ values each). Before, these were a dozen whole-vector passes, each streaming
// 3·#free doubles from memory (4.6 ms a step on a 164k-vertex free set, single-threaded).
void AndersonAccelerator::record_and_reduce(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::Index begin,
                                            Eigen::Index end, double* sums) {
  const bool record = count_ > 0;
  double* gram_row = sums;
  double* dF_f = sums + count_;
  for (Eigen::Index b = begin; b < end; b += kBlock) {
    const Eigen::Index len = std::min(kBlock, end - b);
    auto f = previous_f_.segment(b, len);
    if (record) {
      auto dF_new = dF_.col(newest_).segment(b, len);
      dF_new = (g.segment(b, len) - x.segment(b, len)) - f;
      dG_.col(newest_).segment(b, len) = g.segment(b, len) - previous_g_.segment(b, len);
      f = g.segment(b, len) - x.segment(b, len);  // the block is still in L1
      for (int j = 0; j < count_; ++j) {
        const auto dF_j = dF_.col(j).segment(b, len);
        gram_row[j] += dF_new.dot(dF_j);
        dF_f[j] += dF_j.dot(f);
      }
    } else {
      f = g.segment(b, len) - x.segment(b, len);
    }
    previous_g_.segment(b, len) = g.segment(b, len);
  }
}

bool AndersonAccelerator::step(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& next,
                               ParallelFor* pool) {
  if (x.size() != dF_.rows() || g.size() != dF_.rows())
    throw SolverError("Anderson step: vectors of " + std::to_string(x.size()) + " and " + std::to_string(g.size()) +
                      " values for a history of " + std::to_string(dF_.rows()));
  if (has_previous_) {
    newest_ = (newest_ + 1) % history_;
    if (count_ < history_) ++count_;
  }
  const Eigen::Index size = x.size();
  const int chunks = pool ? pool->threads() : 1;
  const auto stride = static_cast<std::size_t>(2 * count_);
  partial_sums_.assign(static_cast<std::size_t>(chunks) * stride, 0.0);
  if (pool)
    pool->run_rows(static_cast<std::size_t>(size), [&](std::size_t begin, std::size_t end, int chunk) {
      record_and_reduce(x, g, static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end),
                        partial_sums_.data() + static_cast<std::size_t>(chunk) * stride);
    });
  else
    record_and_reduce(x, g, 0, size, partial_sums_.data());
  has_previous_ = true;
  if (count_ == 0) {
    next = g;
    return false;
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(count_);
  for (int j = 0; j < count_; ++j) gram_(newest_, j) = 0.0;
  for (int c = 0; c < chunks; ++c)  // in chunk order: the same sums on every run
    for (int j = 0; j < count_; ++j) {
      gram_(newest_, j) += partial_sums_[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(j)];
      rhs[j] += partial_sums_[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(count_ + j)];
    }
  for (int j = 0; j < count_; ++j) gram_(j, newest_) = gram_(newest_, j);

  // θ = argmin ‖f − dF θ‖ through the normal equations, lightly regularised so a
  // rank-deficient history cannot produce a wild step.
  const Eigen::MatrixXd G = gram_.topLeftCorner(count_, count_);
  const double ridge = 1e-10 * std::max(G.trace(), 1e-300);
  const Eigen::VectorXd theta = (G + ridge * Eigen::MatrixXd::Identity(count_, count_)).ldlt().solve(rhs);
  if (!theta.allFinite()) {
    reset();
    next = g;
    return false;
  }
  next.resize(size);
  auto extrapolate = [&](Eigen::Index begin, Eigen::Index end) {
    next.segment(begin, end - begin).noalias() =
        g.segment(begin, end - begin) - dG_.middleRows(begin, end - begin).leftCols(count_) * theta;
  };
  if (pool)
    pool->run_rows(static_cast<std::size_t>(size), [&](std::size_t begin, std::size_t end, int) {
      extrapolate(static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end));
    });
  else
    extrapolate(0, size);
  return true;
}

}  // namespace arapedit
