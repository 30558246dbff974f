#pragma once
// Anderson acceleration of a fixed-point iteration x ← G(x) (Peng et al. 2018, "Anderson
// acceleration for geometry optimization and physics simulation"): the next iterate combines
// the last m images so that the combined residual G(x) − x is smallest. The caller keeps the
// energy safeguard (reject and reset when the energy rises).
// Thread-safety: not thread-safe; one instance per solve.
#include <vector>

#include <Eigen/Core>

namespace arapedit {

class ParallelFor;

class AndersonAccelerator {
 public:
  /// `history` ≥ 1 past residual differences are kept; `size` is the length of x.
  AndersonAccelerator(int history, Eigen::Index size);

  /// Forgets the history (after a rejected step).
  void reset();

  /// Records the pair (x, g = G(x)) and writes the accelerated next iterate into `next`
  /// (g itself until there is a history). Returns true when `next` differs from g. With a
  /// pool, the passes over the vectors are split between its threads (the sums then depend
  /// on the thread count in their last bits).
  bool step(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::VectorXd& next, ParallelFor* pool = nullptr);

 private:
  void record_and_reduce(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::Index begin, Eigen::Index end,
                         double* sums);

  int history_;
  int count_ = 0;     // columns in use: 0 .. count_ − 1
  int newest_ = -1;   // ring-buffer column of the newest difference
  bool has_previous_ = false;
  Eigen::VectorXd previous_f_, previous_g_;
  Eigen::MatrixXd dF_, dG_;  // size × history
  Eigen::MatrixXd gram_;     // dFᵀ dF, kept up to date one column at a time
  std::vector<double> partial_sums_;  // per chunk: the new gram row, then dFᵀ f
};

}  // namespace arapedit
