// Anderson acceleration's step, one fused pass per vector on the pool's threads, against the
// textbook form computed from explicit histories (normal equations over every difference).
#include <doctest/doctest.h>

#include <deque>
#include <random>

#include <Eigen/Cholesky>

#include "solver/anderson_acceleration.h"
#include "solver/parallel_for.h"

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

}  // namespace

TEST_CASE("Anderson's fused step equals the textbook step, on one thread and on two") {
  // Longer than a block and than a chunk per thread, and not a multiple of either.
  const Eigen::Index size = 5003;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), s(0.5, 0.95);
  TestMap map;
  map.fixed_point.resize(size);
  map.scale.resize(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    map.fixed_point[i] = u(rng);
    map.scale[i] = s(rng);
  }
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    arapedit::ParallelFor pool(threads);
    const int history = 3;
    AndersonAccelerator fused(history, size);
    ReferenceAnderson reference{history, {}, {}};
    Eigen::VectorXd x = Eigen::VectorXd::Zero(size), next;
    for (int k = 0; k < 12; ++k) {  // past the ring buffer's wrap-around
      const Eigen::VectorXd g = map(x);
      Eigen::VectorXd taken = g;
      const bool accelerated = fused.step(x, taken, next, &pool);
      CHECK(fused.newest_image() == g);
      CHECK(taken.size() == size);
      const Eigen::VectorXd expected = reference.step(x, g);
      CHECK(accelerated == (k > 0));
      CHECK((next - expected).norm() <= 1e-10 * expected.norm());
      x = next;
    }
    // Accelerated, the residual falls well below the plain iteration's after as many steps.
    Eigen::VectorXd plain = Eigen::VectorXd::Zero(size);
    for (int k = 0; k < 12; ++k) plain = map(plain);
    const double accelerated_residual = (map(x) - x).norm(), plain_residual = (map(plain) - plain).norm();
    MESSAGE("residual after 12 steps: accelerated " << accelerated_residual << ", plain " << plain_residual);
    CHECK(accelerated_residual < 0.2 * plain_residual);

    // After a reset the next step is the plain one again.
    fused.reset();
    const Eigen::VectorXd g = map(x);
    Eigen::VectorXd taken = g;
    CHECK_FALSE(fused.step(x, taken, next, &pool));
    CHECK(next == g);
  }
}
