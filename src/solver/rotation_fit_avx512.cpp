// The eight-lane Newton fit (rotation_fit_avx512.h). CMake compiles this file alone with
// -mavx512f, and only where the building CPU has AVX-512: the rest of the project stays on
// AVX2, where GCC 12 reports false warnings inside Eigen's AVX-512 code.
#include "solver/rotation_fit_avx512.h"

#include <cstring>

#include "solver/rotation_fit_newton.h"
#include "solver/simd_row.h"

#if !defined(__AVX512F__)
#error "rotation_fit_avx512.cpp needs AVX-512F (CMake adds -mavx512f where the CPU has it)"
#endif

namespace arapedit::rotation_fit_detail {

int newton_fit_x8(const double (&transposed)[3][3][8], double* q, double* R, double* trace_RS) {
  using V = Row8;
  V a[3][3];  // A = Sᵀ per lane: the layout S comes in
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) std::memcpy(&a[i][j], transposed[i][j], sizeof(V));
  // Only covariances in the range where Newton's products neither underflow nor overflow go
  // through the vector path (all of them in practice): every entry below the upper bound (NaN
  // is not) and one above the lower. Independent tests, where a running maximum is a chain.
  Mask8 below_max = ~Mask8{}, above_min{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const V x = abs_lanes(a[i][j]);
      below_max &= x < kUnscaledMax;
      above_min |= x > kUnscaledMin;
    }
  if (!all_lanes(below_max & above_min)) return -1;
  V quaternion[4];  // w, x, y, z
  for (int l = 0; l < 8; ++l) {
    const double* c = q + 4 * l;  // x, y, z, w
    quaternion[0][l] = c[3], quaternion[1][l] = c[0], quaternion[2][l] = c[1], quaternion[3][l] = c[2];
  }
  V r[3][3];
  const V settled = newton_lanes(a, quaternion, r);
  V trace{};  // tr(R S) = Σ R_ij S_ji = Σ r_ij a_ij
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) trace += r[i][j] * a[i][j];
  int mask = 0;
  for (int l = 0; l < 8; ++l) {
    if (settled[l] == 0.0) continue;
    mask |= 1 << l;
    double* c = q + 4 * l;
    c[0] = quaternion[1][l], c[1] = quaternion[2][l], c[2] = quaternion[3][l], c[3] = quaternion[0][l];
    double* m = R + 9 * l;  // column-major
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) m[i + 3 * j] = r[i][j][l];
    trace_RS[l] = trace[l];
  }
  return mask;
}

}  // namespace arapedit::rotation_fit_detail
