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
namespace {

// The masked forms with every lane selected: the plain intrinsics' undefined pass-through
// operand trips GCC 12's maybe-uninitialized warning (as sqrt_lanes in simd_row.h).
__m512d pairs_low(__m512d a, __m512d b) { return _mm512_mask_unpacklo_pd(a, 0xff, a, b); }
__m512d pairs_high(__m512d a, __m512d b) { return _mm512_mask_unpackhi_pd(a, 0xff, a, b); }
// 128-bit lanes 0 and 2 (Odd false) or 1 and 3 of a, then the same of b.
template <bool Odd>
__m512d even_or_odd_quarters(__m512d a, __m512d b) {
  return _mm512_mask_shuffle_f64x2(a, 0xff, a, b, Odd ? 0xdd : 0x88);
}

// Eight quaternions stored x, y, z, w one after another ↔ one vector per component, by
// shuffles: lane by lane through memory had been a third of the fit's instructions.
void load_quaternions(const double* q, Row8 (&w_x_y_z)[4]) {
  __m512d part[4];
  for (int k = 0; k < 4; ++k) part[k] = _mm512_loadu_pd(q + 8 * k);  // cells 2k, 2k+1
  // Per 128-bit pair: even entries (x, z) and odd ones (y, w) of two parts side by side.
  const __m512d xz01 = pairs_low(part[0], part[1]), yw01 = pairs_high(part[0], part[1]);
  const __m512d xz23 = pairs_low(part[2], part[3]), yw23 = pairs_high(part[2], part[3]);
  // unpacklo(cells 0 1 | 2 3) = [x0 x2 z0 z2 x1 x3 z1 z3]: x0..x3 are its lanes 0 4 1 5.
  const __m512i first = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), second = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
  w_x_y_z[1] = reinterpret_cast<Row8>(_mm512_permutex2var_pd(xz01, first, xz23));
  w_x_y_z[3] = reinterpret_cast<Row8>(_mm512_permutex2var_pd(xz01, second, xz23));
  w_x_y_z[2] = reinterpret_cast<Row8>(_mm512_permutex2var_pd(yw01, first, yw23));
  w_x_y_z[0] = reinterpret_cast<Row8>(_mm512_permutex2var_pd(yw01, second, yw23));
}

void store_quaternions(const Row8 (&w_x_y_z)[4], double* q) {
  const __m512d x = reinterpret_cast<__m512d>(w_x_y_z[1]), y = reinterpret_cast<__m512d>(w_x_y_z[2]);
  const __m512d z = reinterpret_cast<__m512d>(w_x_y_z[3]), w = reinterpret_cast<__m512d>(w_x_y_z[0]);
  // [x0 x1 x2 x3 | z0 z1 z2 z3] etc., then pairs (x, y) and (z, w) interleaved per cell.
  const __m512i low = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), high = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
  const __m512d xy_low = _mm512_permutex2var_pd(x, low, y), xy_high = _mm512_permutex2var_pd(x, high, y);  // x0 y0 x1 y1 ..
  const __m512d zw_low = _mm512_permutex2var_pd(z, low, w), zw_high = _mm512_permutex2var_pd(z, high, w);
  // cell c's (x, y) and (z, w) as adjacent 128-bit pairs: two cells per vector
  const __m512i first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  _mm512_storeu_pd(q + 0, _mm512_permutex2var_pd(xy_low, first, zw_low));
  _mm512_storeu_pd(q + 8, _mm512_permutex2var_pd(xy_low, second, zw_low));
  _mm512_storeu_pd(q + 16, _mm512_permutex2var_pd(xy_high, first, zw_high));
  _mm512_storeu_pd(q + 24, _mm512_permutex2var_pd(xy_high, second, zw_high));
}

// Eight rotations, r[i][j] one vector over the cells, as eight column-major 3×3 matrices in a
// row (72 doubles): the first eight entries of each matrix by an 8×8 transpose, the ninth by a
// one-lane masked store.
void store_rotations(const Row8 (&r)[3][3], double* R) {
  __m512d m[8];  // entry i + 3j of column-major storage, lanes = cells
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (i + 3 * j < 8) m[i + 3 * j] = reinterpret_cast<__m512d>(r[i][j]);
  // 8×8 transpose: pairs, then quads, then halves.
  __m512d a[8], b[8];
  for (int k = 0; k < 4; ++k) {
    a[2 * k] = pairs_low(m[2 * k], m[2 * k + 1]);
    a[2 * k + 1] = pairs_high(m[2 * k], m[2 * k + 1]);
  }
  for (int k = 0; k < 2; ++k)
    for (int h = 0; h < 2; ++h) {
      b[4 * k + h] = even_or_odd_quarters<false>(a[4 * k + h], a[4 * k + h + 2]);
      b[4 * k + h + 2] = even_or_odd_quarters<true>(a[4 * k + h], a[4 * k + h + 2]);
    }
  // b[h + 2·odd + 4·k] holds, for rows 4k..4k+3, the cells of lanes {h + 2·odd} and +4.
  const __m512d last = reinterpret_cast<__m512d>(r[2][2]);
  for (int cell = 0; cell < 8; ++cell) {
    const int h = cell & 1, odd = (cell >> 1) & 1;
    const __m512d rows_low = b[h + 2 * odd], rows_high = b[h + 2 * odd + 4];
    const __m512d row = cell < 4 ? even_or_odd_quarters<false>(rows_low, rows_high)
                                 : even_or_odd_quarters<true>(rows_low, rows_high);
    _mm512_storeu_pd(R + 9 * cell, row);
    _mm512_mask_storeu_pd(R + 9 * cell + 8 - cell, static_cast<__mmask8>(1u << cell), last);
  }
}

}  // namespace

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
  load_quaternions(q, quaternion);
  V r[3][3];
  const V settled = newton_lanes(a, quaternion, r);
  V trace{};  // tr(R S) = Σ R_ij S_ji = Σ r_ij a_ij
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) trace += r[i][j] * a[i][j];
  if (all_lanes(settled != 0.0)) {  // the common case: every lane's results in vector form
    store_quaternions(quaternion, q);
    store_rotations(r, R);
    _mm512_storeu_pd(trace_RS, reinterpret_cast<__m512d>(trace));
    return 0xff;
  }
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
