#pragma once
// Internal to the rotation fit: the Newton step on SO(3) and its lane-parallel iteration,
// written once for one cell (double) and for a vector of cells, a lane each (Row4 with AVX2,
// Row8 with AVX-512). No Eigen here: rotation_fit_avx512.cpp includes this alone, so nothing
// it compiles with AVX-512 is an inline function the rest of the program shares.
// Thread-safety: pure functions, reentrant.
#include <cmath>

#include "solver/simd_row.h"

namespace arapedit::rotation_fit_detail {

inline double abs_lanes(double x) { return std::abs(x); }
template <class V>
V abs_lanes(V x) {
  return x < 0.0 ? -x : x;
}
inline double all_above(double d0, double d1, double d2, double floor) {
  return d0 > floor && d1 > floor && d2 > floor ? 1.0 : 0.0;
}
template <class V>
V all_above(V d0, V d1, V d2, V floor) {
  const V one = V{} + 1.0, zero{};
  return ((d0 > floor) & (d1 > floor) & (d2 > floor)) ? one : zero;
}

// One Newton step of max f(R) = tr(Rᵀ A) on SO(3) (see fit_rotation_from), from B = Rᵀ A:
// gradient g = vee(B − Bᵀ), Hessian M = tr(B) I − sym(B), θ = M⁻¹ g by M = L D Lᵀ. T is one
// cell (double) or a vector of cells, a lane each. `ok` is 1 where every pivot is clearly
// positive, else 0: no maximum within reach (a rank-1 cell, or a start near a saddle) and θ is
// meaningless (but finite: a failed pivot divides by 1).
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
  const T one = T{} + 1.0;
  const T d0 = m00;
  const T inv0 = 1.0 / (d0 > floor ? d0 : one);
  const T l10 = m01 * inv0, l20 = m02 * inv0;
  const T d1 = m11 - l10 * m01;
  const T inv1 = 1.0 / (d1 > floor ? d1 : one);
  const T m12_reduced = m12 - l10 * m02;
  const T l21 = m12_reduced * inv1;
  const T d2 = m22 - l20 * m02 - l21 * m12_reduced;
  const T inv2 = 1.0 / (d2 > floor ? d2 : one);
  const T y0 = g0, y1 = g1 - l10 * y0, y2 = g2 - l20 * y0 - l21 * y1;
  const T th2 = y2 * inv2;
  const T th1 = y1 * inv1 - l21 * th2;
  const T th0 = y0 * inv0 - l10 * th1 - l20 * th2;
  return {th0, th1, th2, all_above(d0, d1, d2, floor)};
}

/// The Newton iteration of fit_rotation_from on a vector of cells, one per lane: A = Sᵀ per
/// lane, the start quaternion q = (w, x, y, z) updated in place, R its rotation on return. The
/// steps run without branches, so their divisions and square roots overlap instead of queueing.
/// Returns 1 in the lanes that settled, 0 where Newton could not (those need the robust fit).
template <class V>
inline __attribute__((always_inline)) V newton_lanes(const V (&a)[3][3], V (&q)[4], V (&r)[3][3]) {
  constexpr int kMaxSteps = 6;
  constexpr double kConverged = 1e-10;  // as fit_rotation_from
  V& qw = q[0];
  V& qx = q[1];
  V& qy = q[2];
  V& qz = q[3];
  auto rotation_of_q = [&] {
    const V xx = qx * qx, yy = qy * qy, zz = qz * qz, xy = qx * qy, xz = qx * qz, yz = qy * qz;
    const V wx = qw * qx, wy = qw * qy, wz = qw * qz;
    r[0][0] = 1.0 - 2.0 * (yy + zz), r[0][1] = 2.0 * (xy - wz), r[0][2] = 2.0 * (xz + wy);
    r[1][0] = 2.0 * (xy + wz), r[1][1] = 1.0 - 2.0 * (xx + zz), r[1][2] = 2.0 * (yz - wx);
    r[2][0] = 2.0 * (xz - wy), r[2][1] = 2.0 * (yz + wx), r[2][2] = 1.0 - 2.0 * (xx + yy);
  };
  rotation_of_q();
  V usable = V{} + 1.0;  // 1 while every pivot so far was positive, else 0
  V last_step{};
  for (int step = 0; step < kMaxSteps; ++step) {
    V b[3][3];  // B = Rᵀ A
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b[i][j] = r[0][i] * a[0][j] + r[1][i] * a[1][j] + r[2][i] * a[2][j];
    // A lane whose pivot is not clearly positive is marked unusable for good and its step
    // replaced by zero, so the other lanes go on undisturbed.
    const NewtonStep<V> newton = newton_step(b);
    usable *= newton.ok;
    const V th0 = newton.th0 * usable, th1 = newton.th1 * usable, th2 = newton.th2 * usable;
    // q ← normalise(q ⊗ (1, θ/2))
    const V hx = 0.5 * th0, hy = 0.5 * th1, hz = 0.5 * th2;
    const V nw = qw - qx * hx - qy * hy - qz * hz;
    const V nx = qx + qw * hx + qy * hz - qz * hy;
    const V ny = qy + qw * hy + qz * hx - qx * hz;
    const V nz = qz + qw * hz + qx * hy - qy * hx;
    const V inv_norm = 1.0 / sqrt_lanes(nw * nw + nx * nx + ny * ny + nz * nz);
    qw = nw * inv_norm, qx = nx * inv_norm, qy = ny * inv_norm, qz = nz * inv_norm;
    rotation_of_q();
    last_step = th0 * th0 + th1 * th1 + th2 * th2;
    if (all_lanes((usable == 0.0) | (last_step < kConverged))) break;
  }
  const V one = V{} + 1.0, zero{};
  return ((usable != 0.0) & (last_step < kConverged)) ? one : zero;
}

}  // namespace arapedit::rotation_fit_detail
