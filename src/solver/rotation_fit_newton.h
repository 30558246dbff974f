#pragma once
// Internal to the rotation fit: the Newton step on SO(3) and its lane-parallel iteration,
// written once for one cell (double) and for a vector of cells, a lane each (Row4 with AVX2,
// Row8 with AVX-512). No Eigen here: rotation_fit_avx512.cpp includes this alone, so nothing
// it compiles with AVX-512 is an inline function the rest of the program shares.
// Thread-safety: pure functions, reentrant.
#include <cmath>

#include "solver/simd_row.h"

namespace arapedit::rotation_fit_detail {

// The covariance scales (largest |S_ij|) Newton's step takes without rescaling S: det M is
// cubic in S, as is its definiteness test, so these bounds keep every product of the step normal.
inline constexpr double kUnscaledMin = 1e-70, kUnscaledMax = 1e70;

inline double abs_lanes(double x) { return std::abs(x); }
template <class V>
V abs_lanes(V x) {
  return x < 0.0 ? -x : x;
}
// 1 where all three are positive, else 0 (NaN is not positive).
inline double all_positive(double x0, double x1, double x2) { return x0 > 0.0 && x1 > 0.0 && x2 > 0.0 ? 1.0 : 0.0; }
template <class V>
V all_positive(V x0, V x1, V x2) {
  const V one = V{} + 1.0, zero{};
  return ((x0 > 0.0) & (x1 > 0.0) & (x2 > 0.0)) ? one : zero;
}

// One Newton step of max f(R) = tr(Rᵀ A) on SO(3) (see fit_rotation_from), from B = Rᵀ A:
// gradient g = vee(B − Bᵀ), Hessian M = tr(B) I − sym(B), θ = M⁻¹ g. T is one cell (double)
// or a vector of cells, a lane each. θ comes from M's adjugate and one division by det M: its
// entries are independent products, where an L D Lᵀ solve chains three divisions one after
// another, and the fit's time is that chain's latency (the lane fit 1.6× faster this way).
// `ok` is 1 where M is clearly positive definite (its L D Lᵀ pivots m00, c22/m00, det/c22 all
// above a floor relative to M), else 0: no maximum within reach (a rank-1 cell, or a start
// near a saddle) and θ is meaningless (but finite: a failed test divides by 1).
template <class T>
struct NewtonStep {
  T th0, th1, th2, ok;
};

template <class T>
inline __attribute__((always_inline)) NewtonStep<T> newton_step(const T (&b)[3][3]) {
  const T g0 = b[2][1] - b[1][2], g1 = b[0][2] - b[2][0], g2 = b[1][0] - b[0][1];
  const T t = b[0][0] + b[1][1] + b[2][2];
  const T m00 = t - b[0][0], m11 = t - b[1][1], m22 = t - b[2][2];
  const T m01 = -0.5 * (b[0][1] + b[1][0]), m02 = -0.5 * (b[0][2] + b[2][0]), m12 = -0.5 * (b[1][2] + b[2][1]);
  const T floor = 1e-9 * (abs_lanes(m00) + abs_lanes(m11) + abs_lanes(m22));
  // The adjugate of the symmetric M (its cofactors) and det M along the first row.
  const T c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
  const T c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
  const T det = m00 * c00 + m01 * c01 + m02 * c02;
  const T ok = all_positive(m00 - floor, c22 - floor * m00, det - floor * c22);
  const T one = T{} + 1.0;
  const T inv_det = 1.0 / (ok != 0.0 ? det : one);
  const T th0 = (c00 * g0 + c01 * g1 + c02 * g2) * inv_det;
  const T th1 = (c01 * g0 + c11 * g1 + c12 * g2) * inv_det;
  const T th2 = (c02 * g0 + c12 * g1 + c22 * g2) * inv_det;
  return {th0, th1, th2, ok};
}

/// The Newton iteration of fit_rotation_from on a vector of cells, one per lane: A = Sᵀ per
/// lane, the start quaternion q = (w, x, y, z) updated in place, R its rotation on return. The
/// steps run without branches, so their divisions overlap instead of queueing. q is normalised
/// once, at the end: in between, R is the rotation of q scaled by 2/|q|², with |q|² carried as
/// a product (|q ⊗ (1, θ/2)|² = |q|²(1 + |θ|²/4)), so no square root lies on the steps' chain.
/// Returns 1 in the lanes that settled, 0 where Newton could not (those need the robust fit).
template <class V>
inline __attribute__((always_inline)) V newton_lanes(const V (&a)[3][3], V (&q)[4], V (&r)[3][3]) {
  constexpr int kMaxSteps = 6;
  constexpr double kConverged = 1e-10;  // as fit_rotation_from
  V& qw = q[0];
  V& qx = q[1];
  V& qy = q[2];
  V& qz = q[3];
  auto rotation_of_q = [&](V s) {  // s = 2 / |q|²
    const V xx = qx * qx, yy = qy * qy, zz = qz * qz, xy = qx * qy, xz = qx * qz, yz = qy * qz;
    const V wx = qw * qx, wy = qw * qy, wz = qw * qz;
    r[0][0] = 1.0 - s * (yy + zz), r[0][1] = s * (xy - wz), r[0][2] = s * (xz + wy);
    r[1][0] = s * (xy + wz), r[1][1] = 1.0 - s * (xx + zz), r[1][2] = s * (yz - wx);
    r[2][0] = s * (xz - wy), r[2][1] = s * (yz + wx), r[2][2] = 1.0 - s * (xx + yy);
  };
  V norm_sq = qw * qw + qx * qx + qy * qy + qz * qz;
  rotation_of_q(2.0 / norm_sq);
  V usable = V{} + 1.0;  // 1 while every step so far was well posed, else 0
  V last_step{};
  for (int step = 0; step < kMaxSteps; ++step) {
    V b[3][3];  // B = Rᵀ A
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b[i][j] = r[0][i] * a[0][j] + r[1][i] * a[1][j] + r[2][i] * a[2][j];
    // A lane whose Hessian is not clearly definite is marked unusable for good and its step
    // replaced by zero, so the other lanes go on undisturbed.
    const NewtonStep<V> newton = newton_step(b);
    usable *= newton.ok;
    const V th0 = newton.th0 * usable, th1 = newton.th1 * usable, th2 = newton.th2 * usable;
    // q ← q ⊗ (1, θ/2), left unnormalised
    const V hx = 0.5 * th0, hy = 0.5 * th1, hz = 0.5 * th2;
    const V nw = qw - qx * hx - qy * hy - qz * hz;
    const V nx = qx + qw * hx + qy * hz - qz * hy;
    const V ny = qy + qw * hy + qz * hx - qx * hz;
    const V nz = qz + qw * hz + qx * hy - qy * hx;
    qw = nw, qx = nx, qy = ny, qz = nz;
    last_step = th0 * th0 + th1 * th1 + th2 * th2;
    norm_sq = norm_sq * (1.0 + 0.25 * last_step);
    rotation_of_q(2.0 / norm_sq);
    if (all_lanes((usable == 0.0) | (last_step < kConverged))) break;
  }
  const V inv_norm = 1.0 / sqrt_lanes(norm_sq);
  qw *= inv_norm, qx *= inv_norm, qy *= inv_norm, qz *= inv_norm;
  const V one = V{} + 1.0, zero{};
  return ((usable != 0.0) & (last_step < kConverged)) ? one : zero;
}

}  // namespace arapedit::rotation_fit_detail
