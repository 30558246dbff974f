#pragma once
// Anderson acceleration of a fixed-point iteration x ← G(x) (Peng et al. 2018, "Anderson
// acceleration for geometry optimization and physics simulation"): the next iterate combines
// the last m images so that the combined residual G(x) − x is smallest. The caller keeps the
// energy safeguard (reject and reset when the energy rises).
// Thread-safety: not thread-safe; one instance per solve.
#include <cstdint>
#include <vector>

#include <Eigen/Cholesky>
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
  /// (g itself until there is a history). Returns true when `next` differs from g. The
  /// history takes g's buffer: on return `g` holds a retired buffer of the same size (its
  /// values unspecified) and newest_image() the g given. With a pool, the passes over the
  /// vectors are split between its threads (the sums then depend on the thread count in
  /// their last bits).
  bool step(const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::VectorXd& next, ParallelFor* pool = nullptr);

  /// The g of the last step (until the next step; a reset keeps it).
  const Eigen::VectorXd& newest_image() const;

 private:
  void record_and_reduce(const Eigen::VectorXd& x, const Eigen::VectorXd& g, Eigen::Index begin, Eigen::Index end,
                         double* sums);
  int image_column(std::int64_t age) const { return static_cast<int>(age % (history_ + 1)); }

  int history_;
  int count_ = 0;     // differences in use: 0 .. count_ − 1
  int newest_ = -1;   // ring-buffer column of the newest difference
  std::int64_t images_ = 0;  // images recorded since the reset, image a in column image_column(a)
  int newest_image_column_ = 0;
  Eigen::VectorXd previous_f_;
  Eigen::MatrixXd dF_;  // size × history: residual differences, for the gram matrix
  // The images themselves (history + 1), not their differences: the next iterate is a
  // combination of them, and the caller's g is taken by a swap, where a ring of differences
  // needed a copy of the previous image to difference against (a read and a write of the whole
  // vector fewer per step, and the step is bound by memory traffic).
  std::vector<Eigen::VectorXd> images_ring_;
  Eigen::MatrixXd gram_;     // dFᵀ dF, kept up to date one column at a time
  std::vector<double> partial_sums_;  // per chunk: the new gram row, then dFᵀ f
  // The step's small solve, sized once for the whole history so a step allocates nothing (the
  // solver thread runs it on every drag frame): the normal equations padded with identity rows
  // past count_, their factorization, and the combination's images and weights.
  Eigen::MatrixXd normal_matrix_;
  Eigen::VectorXd normal_rhs_, theta_;
  Eigen::LDLT<Eigen::MatrixXd> normal_ldlt_;
  std::vector<const double*> image_data_;
  std::vector<double> image_weight_;
};

}  // namespace arapedit
