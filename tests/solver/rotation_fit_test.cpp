#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "solver/rotation_fit.h"

using namespace arapedit;

namespace {
Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}
bool is_rotation(const Eigen::Matrix3d& R) {
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-12 && R.determinant() > 0.0;
}
}  // namespace

TEST_CASE("the rotation fit recovers a known rotation from edge pairs") {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d R = random_rotation(rng);
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d e(g(rng), g(rng), g(rng));
      S += (0.3 + k) * e * (R * e).transpose();  // S = Σ w e e'ᵀ with e' = R e
    }
    CHECK((fit_rotation(S) - R).norm() < 1e-10);
    CHECK((fit_rotation_svd(S) - R).norm() < 1e-10);
  }
}

TEST_CASE("the det fix returns a rotation, not the reflection that fits best") {
  // The best orthogonal fit of diag(3, 2, −1) is the reflection diag(1, 1, −1); the best rotation is I.
  const Eigen::Matrix3d S = Eigen::Vector3d(3, 2, -1).asDiagonal();
  for (const Eigen::Matrix3d& R : {fit_rotation(S), fit_rotation_svd(S)}) {
    CHECK(is_rotation(R));
    CHECK((R - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  }
  // Rotated versions of the reflection case.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d A = random_rotation(rng), B = random_rotation(rng);
    const Eigen::Matrix3d M = A * S * B.transpose();
    const Eigen::Matrix3d R = fit_rotation(M);
    CHECK(is_rotation(R));
    CHECK((R - fit_rotation_svd(M)).norm() < 1e-9);
  }
}

TEST_CASE("fast and SVD fits agree on random, rank-deficient and tiny covariances") {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d S;
    for (int i = 0; i < 9; ++i) S(i / 3, i % 3) = g(rng);
    if (trial % 4 == 1) {  // planar one-ring: rank 2
      const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      S = S * (Eigen::Matrix3d::Identity() - n * n.transpose());
    }
    if (trial % 4 == 2) S *= 1e-150;
    const Eigen::Matrix3d fast = fit_rotation(S);
    REQUIRE(is_rotation(fast));
    // Compare the objective tr(R S), which is what the local step maximises: near-ties in the
    // singular values make R itself ill-determined but never the objective.
    const double a = (fast * S).trace(), b = (fit_rotation_svd(S) * S).trace();
    worst = std::max(worst, (b - a) / std::max(1e-300, S.norm()));
  }
  CHECK(worst < 1e-12);
  CHECK(fit_rotation(Eigen::Matrix3d::Zero()).isIdentity());
}

TEST_CASE("the warm-started Newton fit reaches the SVD optimum from near and far starts") {
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  double worst = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d S;
    for (int i = 0; i < 9; ++i) S(i / 3, i % 3) = g(rng);
    if (trial % 5 == 1) {  // planar one-ring: rank 2
      const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      S = S * (Eigen::Matrix3d::Identity() - n * n.transpose());
    }
    if (trial % 5 == 2) S *= 1e-150;
    if (trial % 5 == 3) S = S.col(0) * S.row(1);  // rank 1: a single edge
    const Eigen::Matrix3d best = fit_rotation_svd(S);
    // Start near the optimum (as between ARAP iterations), at a random rotation, or anywhere.
    Eigen::Quaterniond start;
    const int kind = trial % 3;
    if (kind == 0) {
      const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      start = Eigen::Quaterniond(best) * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * g(rng), axis));
    } else if (kind == 1) {
      start = Eigen::Quaterniond(random_rotation(rng));
    } else {
      start = Eigen::Quaterniond(best) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
    }
    Eigen::Quaterniond orientation = start;
    const Eigen::Matrix3d R = fit_rotation_from(S, orientation);
    REQUIRE(is_rotation(R));
    CHECK((orientation.toRotationMatrix() - R).norm() < 1e-12);  // the state matches the result
    const double a = (R * S).trace(), b = (best * S).trace();
    worst = std::max(worst, (b - a) / std::max(1e-300, S.norm()));
    ++checked;
  }
  CHECK(checked == 20000);
  CHECK(worst < 1e-12);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  CHECK(fit_rotation_from(Eigen::Matrix3d::Zero(), q).isIdentity());
}

TEST_CASE("warm-started Newton: one step suffices along a slowly changing sequence") {
  // The use it is built for: each covariance a small change of the last, started from the
  // previous answer. The result tracks the SVD fit at every step.
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  Eigen::Matrix3d S;
  for (int i = 0; i < 9; ++i) S(i / 3, i % 3) = g(rng);
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double worst = 0.0;
  for (int step = 0; step < 2000; ++step) {
    Eigen::Matrix3d dS;
    for (int i = 0; i < 9; ++i) dS(i / 3, i % 3) = 0.01 * g(rng);
    S += dS;
    const Eigen::Matrix3d R = fit_rotation_from(S, orientation);
    REQUIRE(is_rotation(R));
    worst = std::max(worst, ((fit_rotation_svd(S) - R) * S).trace() / S.norm());
  }
  CHECK(std::abs(worst) < 1e-12);
}

// Groups mix near starts, random and half-turn starts, rank-1 and tiny covariances, so the
// vector path, its per-lane fallback and the whole-group fallback are all exercised.
template <int kLanes, class Fit>
double worst_lane_fit_deficit(Fit fit, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  double worst = 0.0;
  for (int trial = 0; trial < 5000; ++trial) {
    Eigen::Matrix3d S[kLanes], R[kLanes];
    Eigen::Quaterniond q[kLanes];
    Eigen::Quaterniond* orientation[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      orientation[l] = &q[l];
      for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) = g(rng);
      const int kind = (trial + 3 * l) % 7;
      if (kind == 1) S[l] = S[l].col(0) * S[l].row(1);  // rank 1
      if (kind == 2 && trial % 11 == 0) S[l] *= 1e-150;  // forces the whole group scalar
      const Eigen::Matrix3d best = fit_rotation_svd(S[l]);
      if (kind == 3) {
        q[l] = Eigen::Quaterniond(random_rotation(rng));
      } else if (kind == 4) {
        q[l] = Eigen::Quaterniond(best) * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()));
      } else {
        const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
        q[l] = Eigen::Quaterniond(best) * Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * g(rng), axis));
      }
    }
    fit(S, orientation, R);
    for (int l = 0; l < kLanes; ++l) {
      REQUIRE(is_rotation(R[l]));
      CHECK((q[l].toRotationMatrix() - R[l]).norm() < 1e-12);
      const double deficit = ((fit_rotation_svd(S[l]) - R[l]) * S[l]).trace() / S[l].norm();
      worst = std::max(worst, deficit);
    }
  }
  return worst;
}

TEST_CASE("four fits side by side equal the SVD optimum, whatever mix of lanes") {
  CHECK(worst_lane_fit_deficit<4>(fit_rotations_from_x4, 13) < 1e-12);
}

TEST_CASE("eight fits side by side equal the SVD optimum, whatever mix of lanes") {
  // AVX-512 where the build has it (the solver's local step uses this one), else two fours.
  const auto pointer_form = [](const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
    fit_rotations_from_x8(S, orientation, R);
  };
  CHECK(worst_lane_fit_deficit<8>(pointer_form, 17) < 1e-12);
}

TEST_CASE("eight fits from covariances in lane form: the same optimum, and tr(R S) with it") {
  // The local step's form: covariances written straight into the lanes, consecutive cells'
  // starts and results, and the fit's share of the energy returned beside the rotations.
  double worst_trace_error = 0.0;
  const auto lane_form = [&](const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
    CovarianceLanes8 lanes;
    Eigen::Quaterniond q[8];
    double trace[8];
    for (int l = 0; l < 8; ++l) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) lanes.transposed[i][j][l] = S[l](j, i);
      REQUIRE(lanes.cell(l) == S[l]);
      q[l] = *orientation[l];
    }
    fit_rotations_from_x8(lanes, q, R, trace);
    for (int l = 0; l < 8; ++l) {
      *orientation[l] = q[l];
      worst_trace_error = std::max(worst_trace_error, std::abs(trace[l] - (R[l] * S[l]).trace()) / S[l].norm());
    }
  };
  CHECK(worst_lane_fit_deficit<8>(lane_form, 19) < 1e-12);
  CHECK(worst_trace_error < 1e-14);
}

TEST_CASE("this build's eight-cell fit runs where CMake said it would") {
  // A silent fall back to two four-lane fits would pass every other test.
  CHECK(rotation_fit_x8_uses_avx512() == (ARAPEDIT_EXPECT_AVX512_FIT != 0));
}

TEST_CASE("eight fits in lane form: cells outside Newton's range give the one-cell fit's answers") {
  // A lane with a zero, subnormal, huge, infinite or NaN covariance sends its group lane by
  // lane (Newton's products would underflow or overflow unscaled); the group's other lanes
  // must still come out as their own one-cell fits, state included.
  const double specials[] = {0.0, 1e-320, 1e120, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  std::mt19937 rng(23);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const double special = specials[trial % 5];
    const int odd_lane = trial % 8;
    CovarianceLanes8 lanes;
    Eigen::Matrix3d S[8];
    Eigen::Quaterniond q[8], q_one[8];
    for (int l = 0; l < 8; ++l) {
      for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) = g(rng);
      if (l == odd_lane) S[l] = std::isnan(special) ? Eigen::Matrix3d::Constant(special) : Eigen::Matrix3d(S[l] * special);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) lanes.transposed[i][j][l] = S[l](j, i);
      q[l] = q_one[l] = Eigen::Quaterniond(random_rotation(rng));
    }
    Eigen::Matrix3d R[8];
    double trace[8];
    fit_rotations_from_x8(lanes, q, R, trace);
    for (int l = 0; l < 8; ++l) {
      CAPTURE(special);
      CAPTURE(l);
      const Eigen::Matrix3d one = fit_rotation_from(S[l], q_one[l]);
      CHECK((R[l] - one).norm() < 1e-12);  // the four-lane fallback's other half is vector arithmetic
      CHECK((q[l].coeffs() - q_one[l].coeffs()).norm() < 1e-12);
      if (S[l].allFinite()) CHECK(trace[l] == doctest::Approx((one * S[l]).trace()));
    }
  }
}

TEST_CASE("eight fits in lane form track the one-cell fit along a warm sequence") {
  // The local step's use, in the local step's form: consecutive cells' states, covariances in
  // lanes, each drifting at its own rate.
  std::mt19937 rng(29);
  std::normal_distribution<double> g;
  Eigen::Matrix3d S[8], R[8];
  Eigen::Quaterniond q[8], q_one[8];
  for (int l = 0; l < 8; ++l) {
    for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) = g(rng);
    q[l] = q_one[l] = Eigen::Quaterniond::Identity();
  }
  double worst = 0.0, worst_trace = 0.0, worst_state = 0.0;
  for (int step = 0; step < 500; ++step) {
    CovarianceLanes8 lanes;
    for (int l = 0; l < 8; ++l) {
      for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) += (l + 1) * 0.004 * g(rng);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) lanes.transposed[i][j][l] = S[l](j, i);
    }
    double trace[8];
    fit_rotations_from_x8(lanes, q, R, trace);
    for (int l = 0; l < 8; ++l) {
      const Eigen::Matrix3d one = fit_rotation_from(S[l], q_one[l]);
      REQUIRE(is_rotation(R[l]));
      worst = std::max(worst, (R[l] - one).norm());
      worst_trace = std::max(worst_trace, std::abs(trace[l] - (R[l] * S[l]).trace()) / S[l].norm());
      // The state the next call starts from: the unit quaternion of this call's rotation.
      worst_state = std::max({worst_state, std::abs(q[l].norm() - 1.0), (q[l].toRotationMatrix() - R[l]).norm()});
    }
  }
  CHECK(worst < 1e-9);
  CHECK(worst_trace < 1e-14);
  CHECK(worst_state < 1e-12);
}

TEST_CASE("eight fits side by side agree with the one-cell fit along a warm sequence") {
  // The solver's use: each cell's covariance drifts a little between calls and each fit starts
  // from the last. Every lane must track its own scalar twin, whatever its neighbours do.
  std::mt19937 rng(21);
  std::normal_distribution<double> g;
  Eigen::Matrix3d S[8], R[8];
  Eigen::Quaterniond lanes[8], scalar[8];
  Eigen::Quaterniond* orientation[8];
  for (int l = 0; l < 8; ++l) {
    for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) = g(rng);
    lanes[l] = scalar[l] = Eigen::Quaterniond::Identity();
    orientation[l] = &lanes[l];
  }
  double worst = 0.0;
  for (int step = 0; step < 500; ++step) {
    for (int l = 0; l < 8; ++l)
      for (int i = 0; i < 9; ++i) S[l](i / 3, i % 3) += (l + 1) * 0.004 * g(rng);  // lanes drift at different rates
    fit_rotations_from_x8(S, orientation, R);
    for (int l = 0; l < 8; ++l) {
      const Eigen::Matrix3d one = fit_rotation_from(S[l], scalar[l]);
      REQUIRE(is_rotation(R[l]));
      worst = std::max(worst, (R[l] - one).norm());
    }
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("lane fits reach the optimum at covariance scales either side of the unscaled range's bounds") {
  // Newton's step takes S unscaled between 1e-70 and 1e70 (det M is cubic in S): just inside,
  // every product of the step must stay finite and normal; just outside, the group goes through
  // the rescaling path. Ill-conditioned cells (one tiny singular value, nearly rank 1) included.
  const double scales[] = {0.9e70, 1.1e70, 1.1e-70, 0.9e-70, 1.0};
  std::mt19937 rng(29);
  std::normal_distribution<double> g;
  for (const double scale : scales) {
    double worst = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
      CovarianceLanes8 lanes;
      Eigen::Matrix3d S[8];
      Eigen::Quaterniond q[8];
      for (int l = 0; l < 8; ++l) {
        const Eigen::Vector3d sigma(1.0, l % 3 == 0 ? 1e-6 : 0.5, l % 4 == 1 ? 1e-9 : 0.25);
        S[l] = random_rotation(rng) * sigma.asDiagonal() * random_rotation(rng).transpose() * scale;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) lanes.transposed[i][j][l] = S[l](j, i);
        q[l] = Eigen::Quaterniond(random_rotation(rng));
      }
      Eigen::Matrix3d R[8];
      double trace[8];
      fit_rotations_from_x8(lanes, q, R, trace);
      for (int l = 0; l < 8; ++l) {
        CAPTURE(scale);
        REQUIRE(R[l].allFinite());
        CHECK(is_rotation(R[l]));
        CHECK(std::abs(q[l].norm() - 1.0) < 1e-12);
        worst = std::max(worst, ((fit_rotation_svd(S[l]) - R[l]) * S[l]).trace() / S[l].norm());
        CHECK(std::abs(trace[l] - (R[l] * S[l]).trace()) <= 1e-12 * S[l].norm());
      }
    }
    CAPTURE(scale);
    CHECK(worst < 1e-12);
  }
}
