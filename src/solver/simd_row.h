#pragma once
// A 3-vector padded to four doubles, the unit of the solver's inner loops: one row of the
// three right-hand sides in the triangular solves, one vertex position in the local step. With
// AVX (ARAPEDIT_NATIVE_ARCH) each operation on it is a single instruction; elsewhere the
// compiler splits it into SSE2 halves. The fourth lane is padding and never read as a result.
// Thread-safety: a value type.
#include <cmath>
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace arapedit {

typedef double Row4 __attribute__((vector_size(32)));
/// A lane-wise comparison's result: all bits set where it holds, else 0.
typedef long long Mask4 __attribute__((vector_size(32)));

inline double lane_sum3(Row4 v) { return v[0] + v[1] + v[2]; }

/// Lane-wise √ (IEEE-exact, as std::sqrt): one instruction with AVX, where a loop over the
/// lanes would be four scalar square roots.
inline Row4 sqrt_lanes(Row4 v) {
#if defined(__AVX__)
  return reinterpret_cast<Row4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v)));
#else
  for (int l = 0; l < 4; ++l) v[l] = std::sqrt(v[l]);
  return v;
#endif
}

/// The three columns of a column-major 3×3 matrix `m` as rows of four lanes (the fourth lane
/// holds a neighbouring entry: lane-wise arithmetic on it is ignored). Reads only m's nine
/// doubles: the last column is loaded one entry early and shifted down.
inline void matrix3_columns(const double* m, Row4& c0, Row4& c1, Row4& c2) {
  Row4 shifted;
  __builtin_memcpy(&c0, m, sizeof(Row4));
  __builtin_memcpy(&c1, m + 3, sizeof(Row4));
  __builtin_memcpy(&shifted, m + 5, sizeof(Row4));
#if defined(__clang__)
  c2 = __builtin_shufflevector(shifted, shifted, 1, 2, 3, 3);
#else
  c2 = __builtin_shuffle(shifted, Mask4{1, 2, 3, 3});
#endif
}

/// Whether the comparison held in every lane.
inline bool all_lanes(Mask4 m) {
#if defined(__AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) == 0xf;
#else
  return m[0] && m[1] && m[2] && m[3];
#endif
}

#if defined(__AVX512F__)
// Eight lanes, one AVX-512 register: only in translation units built with AVX-512 (passing
// them by value elsewhere would change the ABI), today the 8-cell rotation fit's kernel.
typedef double Row8 __attribute__((vector_size(64)));
typedef long long Mask8 __attribute__((vector_size(64)));

// The masked form with every lane selected: _mm512_sqrt_pd's undefined pass-through operand
// trips GCC 12's maybe-uninitialized warning.
inline Row8 sqrt_lanes(Row8 v) {
  const __m512d x = reinterpret_cast<__m512d>(v);
  return reinterpret_cast<Row8>(_mm512_mask_sqrt_pd(x, 0xff, x));
}

inline bool all_lanes(Mask8 m) {
  const __m512i bits = reinterpret_cast<__m512i>(m);
  return _mm512_test_epi64_mask(bits, bits) == 0xff;
}
#endif

}  // namespace arapedit
