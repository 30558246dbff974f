#include "solver/anderson_acceleration.h"

#include <Eigen/Cholesky>

namespace arapedit {

AndersonAccelerator::AndersonAccelerator(int history, Eigen::Index size)
    : history_(history < 1 ? 1 : history),
      dF_(size, history_),
      dG_(size, history_),
      gram_(Eigen::MatrixXd::Zero(history_, history_)) {}

void AndersonAccelerator::reset() {
  count_ = 0;
  newest_ = -1;
  has_previous_ = false;
}

bool AndersonAccelerator::step(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& next) {
  f_ = g - x;  // same size every step: reuses the storage
  const Eigen::VectorXd& f = f_;
  if (has_previous_) {
    newest_ = (newest_ + 1) % history_;
    dF_.col(newest_) = f - previous_f_;
    dG_.col(newest_) = g - previous_g_;
    if (count_ < history_) ++count_;
    for (int j = 0; j < count_; ++j) gram_(newest_, j) = gram_(j, newest_) = dF_.col(newest_).dot(dF_.col(j));
  }
  previous_f_ = f;
  previous_g_ = g;
  has_previous_ = true;
  if (count_ == 0) {
    next = g;
    return false;
  }
  // θ = argmin ‖f − dF θ‖ through the normal equations, lightly regularised so a
  // rank-deficient history cannot produce a wild step.
  const Eigen::MatrixXd G = gram_.topLeftCorner(count_, count_);
  const double ridge = 1e-10 * std::max(G.trace(), 1e-300);
  const Eigen::VectorXd rhs = dF_.leftCols(count_).transpose() * f;
  const Eigen::VectorXd theta =
      (G + ridge * Eigen::MatrixXd::Identity(count_, count_)).ldlt().solve(rhs);
  if (!theta.allFinite()) {
    reset();
    next = g;
    return false;
  }
  next = g - dG_.leftCols(count_) * theta;
  return true;
}

}  // namespace arapedit
