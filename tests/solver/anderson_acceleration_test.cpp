// Anderson acceleration's step, one fused pass per vector on the pool's threads, against the
// textbook form computed from explicit histories (normal equations over every difference).
#include <doctest/doctest.h>

#include <deque>
#include <random>

#include <Eigen/Cholesky>

#include "solver/anderson_acceleration.h"
#include "solver/parallel_for.h"
#include "solver/solver_settings.h"

using arapedit::AndersonAccelerator;

namespace {

// A smooth contraction with a known fixed point: G(x) = x* + A (x − x*) + small curvature.
struct TestMap {
  Eigen::VectorXd fixed_point, scale;
  Eigen::VectorXd operator()(const Eigen::VectorXd& x) const {
    const Eigen::VectorXd d = x - fixed_point;
    return fixed_point + scale.cwiseProduct(d) + 0.05 * d.array().square().matrix();
  }
};

// The reference: keeps (x, g) pairs and solves min ‖f − ΔF θ‖ with the same light ridge.
struct ReferenceAnderson {
  int history;
  std::deque<Eigen::VectorXd> fs, gs;
  void reset() {
    fs.clear();
    gs.clear();
  }
  Eigen::VectorXd step(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
    fs.push_back(g - x);
    gs.push_back(g);
    if (static_cast<int>(fs.size()) > history + 1) {
      fs.pop_front();
      gs.pop_front();
    }
    const int m = static_cast<int>(fs.size()) - 1;
    if (m == 0) return g;
    Eigen::MatrixXd dF(x.size(), m), dG(x.size(), m);
    for (int j = 0; j < m; ++j) {
      dF.col(j) = fs[static_cast<std::size_t>(j) + 1] - fs[static_cast<std::size_t>(j)];
      dG.col(j) = gs[static_cast<std::size_t>(j) + 1] - gs[static_cast<std::size_t>(j)];
    }
    const Eigen::MatrixXd G = dF.transpose() * dF;
    const double ridge = 1e-10 * G.trace();
    const Eigen::VectorXd theta =
        (G + ridge * Eigen::MatrixXd::Identity(m, m)).ldlt().solve(dF.transpose() * fs.back());
    return g - dG * theta;
  }
};

TestMap random_map(Eigen::Index size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.5, 0.95);
  TestMap map;
  map.fixed_point.resize(size);
  map.scale.resize(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    map.fixed_point[i] = u(rng);
    map.scale[i] = s(rng);
  }
  return map;
}

// `steps` steps of the accelerator against the reference (both reset after step `reset_after`
// when ≥ 0), each iterate within 1e-10 of the reference's; returns the last iterate.
Eigen::VectorXd compare_with_textbook(const TestMap& map, int history, int steps, int threads, int reset_after) {
  const Eigen::Index size = map.fixed_point.size();
  arapedit::ParallelFor pool(threads);
  AndersonAccelerator fused(history, size);
  ReferenceAnderson reference{history, {}, {}};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size), next;
  int since_reset = 0;
  for (int k = 0; k < steps; ++k, ++since_reset) {
    CAPTURE(k);
    const Eigen::VectorXd g = map(x);
    Eigen::VectorXd taken = g;
    const bool accelerated = fused.step(x, taken, next, &pool);
    const Eigen::VectorXd expected = reference.step(x, g);
    CHECK(accelerated == (since_reset > 0));
    CHECK(fused.newest_image() == g);
    CHECK(taken.size() == size);
    CHECK((next - expected).norm() <= 1e-10 * expected.norm());
    x = next;
    if (k == reset_after) {
      fused.reset();
      reference.reset();
      CHECK(fused.newest_image() == g);  // a reset keeps the last image (a rejected step takes it)
      since_reset = -1;
    }
  }
  return x;
}

}  // namespace

TEST_CASE("Anderson's fused step equals the textbook step, on one thread and on two") {
  // Above ParallelFor::kParallelRows, so two threads split the passes; longer than a block and
  // not a multiple of one, so chunks and blocks end part-way.
  const Eigen::Index size = 40003;
  static_assert(40003 > arapedit::ParallelFor::kParallelRows);
  const TestMap map = random_map(size, 11);
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    // Past the ring buffer's wrap-around, then a reset and accelerated steps after it.
    const Eigen::VectorXd x = compare_with_textbook(map, 3, 12, threads, -1);
    compare_with_textbook(map, 3, 14, threads, 6);
    // Accelerated, the residual falls well below the plain iteration's after as many steps.
    Eigen::VectorXd plain = Eigen::VectorXd::Zero(size);
    for (int k = 0; k < 12; ++k) plain = map(plain);
    const double accelerated_residual = (map(x) - x).norm(), plain_residual = (map(plain) - plain).norm();
    MESSAGE("residual after 12 steps: accelerated " << accelerated_residual << ", plain " << plain_residual);
    CHECK(accelerated_residual < 0.2 * plain_residual);

    // After a reset the next step is the plain one again.
    arapedit::ParallelFor pool(threads);
    AndersonAccelerator fresh(3, size);
    Eigen::VectorXd next;
    Eigen::VectorXd taken = map(x);
    fresh.step(x, taken, next, &pool);
    fresh.reset();
    const Eigen::VectorXd after_reset = next, g = map(after_reset);
    taken = g;
    CHECK_FALSE(fresh.step(after_reset, taken, next, &pool));
    CHECK(next == g);
  }
}

TEST_CASE("Anderson's shortest and longest histories equal the textbook step past their wrap-around") {
  const TestMap map = random_map(517, 5);
  compare_with_textbook(map, 1, 8, 1, 4);
  compare_with_textbook(map, arapedit::kMaxAndersonHistory, arapedit::kMaxAndersonHistory + 8, 1, -1);
}
