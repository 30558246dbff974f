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

/// Whether the comparison held in every lane.
inline bool all_lanes(Mask4 m) {
#if defined(__AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) == 0xf;
#else
  return m[0] && m[1] && m[2] && m[3];
#endif
}

}  // namespace arapedit
