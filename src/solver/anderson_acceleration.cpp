#include "solver/anderson_acceleration.h"

#include <algorithm>
#include <string>
#include <utility>

#include "geometry/errors.h"
#include "solver/parallel_for.h"
#include "solver/simd_row.h"

namespace arapedit {
namespace {
// Elements per block of the fused passes: the block's slices of f and of the new difference
// (or of the next iterate) stay in L1 while every history column is read against them.
constexpr Eigen::Index kBlock = 1024;
}  // namespace

AndersonAccelerator::AndersonAccelerator(int history, Eigen::Index size)
    : history_(history < 1 ? 1 : history),
      previous_f_(size),
      dF_(size, history_),
      images_ring_(static_cast<std::size_t>(history_) + 1, Eigen::VectorXd(size)),
      gram_(Eigen::MatrixXd::Zero(history_, history_)),
      normal_matrix_(history_, history_),
      normal_rhs_(history_),
      theta_(history_),
      normal_ldlt_(history_),
      image_data_(static_cast<std::size_t>(history_) + 1),
      image_weight_(static_cast<std::size_t>(history_) + 1) {}

void AndersonAccelerator::reset() {
  count_ = 0;
  newest_ = -1;
  images_ = 0;
}

const Eigen::VectorXd& AndersonAccelerator::newest_image() const {
  return images_ring_[static_cast<std::size_t>(newest_image_column_)];
}

// One pass over [begin, end) in blocks: f = g − x becomes the previous residual, the new
// difference goes into column newest_, and `sums` accumulates the new column's gram row and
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
      f = g.segment(b, len) - x.segment(b, len);  // the block is still in L1
      for (int j = 0; j < count_; ++j) {
        const auto dF_j = dF_.col(j).segment(b, len);
        gram_row[j] += dF_new.dot(dF_j);
        dF_f[j] += dF_j.dot(f);
      }
    } else {
      f = g.segment(b, len) - x.segment(b, len);
    }
  }
}

bool AndersonAccelerator::step(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::VectorXd& next,
                               ParallelFor* pool) {
  if (x.size() != dF_.rows() || g.size() != dF_.rows())
    throw SolverError("Anderson step: vectors of " + std::to_string(x.size()) + " and " + std::to_string(g.size()) +
                      " values for a history of " + std::to_string(dF_.rows()));
  if (images_ > 0) {
    newest_ = (newest_ + 1) % history_;
    if (count_ < history_) ++count_;
  }
  const Eigen::Index size = x.size();
  const int chunks = pool ? pool->threads() : 1;
  // A fixed stride (the whole history's) and room for every chunk, kept across steps: resized
  // only when the pool's thread count is new, never while the history fills.
  const auto stride = static_cast<std::size_t>(2 * history_);
  if (partial_sums_.size() < static_cast<std::size_t>(chunks) * stride)
    partial_sums_.resize(static_cast<std::size_t>(chunks) * stride);
  std::fill(partial_sums_.begin(), partial_sums_.begin() + static_cast<std::ptrdiff_t>(chunks * stride), 0.0);
  if (pool) {
    // One captured reference: std::function keeps a lambda of 16 bytes or less in place, where
    // four captures (32 bytes) were a heap allocation every step.
    struct Pass {
      AndersonAccelerator* self;
      const Eigen::VectorXd* x;
      const Eigen::VectorXd* g;
      std::size_t stride;
    } const pass{this, &x, &g, stride};
    pool->run_rows(static_cast<std::size_t>(size), [&pass](std::size_t begin, std::size_t end, int chunk) {
      pass.self->record_and_reduce(*pass.x, *pass.g, static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end),
                                   pass.self->partial_sums_.data() + static_cast<std::size_t>(chunk) * pass.stride);
    });
  } else {
    record_and_reduce(x, g, 0, size, partial_sums_.data());
  }
  const std::int64_t newest_age = images_++;
  newest_image_column_ = image_column(newest_age);
  images_ring_[static_cast<std::size_t>(newest_image_column_)].swap(g);
  if (count_ == 0) {
    next = newest_image();
    return false;
  }
  Eigen::VectorXd& rhs = normal_rhs_;
  rhs.setZero();
  for (int j = 0; j < count_; ++j) gram_(newest_, j) = 0.0;
  for (int c = 0; c < chunks; ++c)  // in chunk order: the same sums on every run
    for (int j = 0; j < count_; ++j) {
      gram_(newest_, j) += partial_sums_[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(j)];
      rhs[j] += partial_sums_[static_cast<std::size_t>(c) * stride + static_cast<std::size_t>(count_ + j)];
    }
  for (int j = 0; j < count_; ++j) gram_(j, newest_) = gram_(newest_, j);

  // θ = argmin ‖f − dF θ‖ through the normal equations, lightly regularised so a
  // rank-deficient history cannot produce a wild step. Rows past count_ are identity rows with
  // a zero right-hand side (θ = 0 there), so the system keeps one size.
  const double ridge = 1e-10 * std::max(gram_.topLeftCorner(count_, count_).trace(), 1e-300);
  normal_matrix_.setIdentity();
  normal_matrix_.topLeftCorner(count_, count_) = gram_.topLeftCorner(count_, count_);
  normal_matrix_.diagonal().head(count_).array() += ridge;
  normal_ldlt_.compute(normal_matrix_);
  theta_ = normal_ldlt_.solve(rhs);
  const Eigen::VectorXd& theta = theta_;
  if (!theta.allFinite()) {
    reset();
    next = newest_image();
    return false;
  }
  // next = G_k − Σ_a θ_a (G_a − G_{a−1}) over the differences' ages a = k−c+1 .. k, as one
  // combination Σ α_a G_a of the images k−c .. k: α_a = θ_{a+1} − θ_a, with θ_{k+1} = 1
  // (G_k's own term) and θ_{k−c} = 0.
  const auto theta_of_age = [&](std::int64_t age) {
    if (age > newest_age) return 1.0;
    if (age <= newest_age - count_) return 0.0;
    return theta[(newest_ - static_cast<int>(newest_age - age) + history_) % history_];
  };
  const auto terms = static_cast<std::size_t>(count_) + 1;
  const double* const* image = image_data_.data();
  double* const alpha = image_weight_.data();
  for (int i = 0; i <= count_; ++i) {
    const std::int64_t age = newest_age - count_ + i;
    image_data_[static_cast<std::size_t>(i)] = images_ring_[static_cast<std::size_t>(image_column(age))].data();
    alpha[i] = theta_of_age(age + 1) - theta_of_age(age);
  }
  next.resize(size);
  // Every image read in the same pass, four values at a time (a pass per image over blocks
  // in L1 was 50% slower: each block restarted six streams).
  auto extrapolate = [&](Eigen::Index begin, Eigen::Index end) {
    double* out = next.data();
    Eigen::Index i = begin;
    for (; i + 4 <= end; i += 4) {
      Row4 sum{0.0, 0.0, 0.0, 0.0};
      for (std::size_t j = 0; j < terms; ++j) {
        Row4 v;
        __builtin_memcpy(&v, image[j] + i, sizeof(Row4));
        sum += alpha[j] * v;
      }
      __builtin_memcpy(out + i, &sum, sizeof(Row4));
    }
    for (; i < end; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < terms; ++j) sum += alpha[j] * image[j][i];
      out[i] = sum;
    }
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
