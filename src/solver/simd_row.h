#pragma once
// A 3-vector padded to four doubles, the unit of the solver's inner loops: one row of the
// three right-hand sides in the triangular solves, one vertex position in the local step. With
// AVX (ARAPEDIT_NATIVE_ARCH) each operation on it is a single instruction; elsewhere the
// compiler splits it into SSE2 halves. The fourth lane is padding and never read as a result.
// Thread-safety: a value type.
namespace arapedit {

typedef double Row4 __attribute__((vector_size(32)));

inline double lane_sum3(Row4 v) { return v[0] + v[1] + v[2]; }

}  // namespace arapedit
