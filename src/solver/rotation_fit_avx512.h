#pragma once
// Internal to the rotation fit: the eight-lane Newton fit on AVX-512 vectors, in the one
// translation unit compiled with AVX-512 (rotation_fit_avx512.cpp, built only where the CPU
// has it; CMake then defines ARAPEDIT_AVX512_FIT for rotation_fit_x8.cpp, its one caller).
// Plain arrays cross the boundary, no Eigen types: nothing compiled with AVX-512 is an inline
// function the rest of the program could pick up.
// Thread-safety: a pure function, reentrant.

namespace arapedit::rotation_fit_detail {

/// fit_rotation_from for eight cells at once. transposed[i][j][l] = S_l(j, i); q holds eight
/// quaternions of four doubles each (x, y, z, w: Eigen's storage), the warm starts; R receives
/// eight column-major 3×3 matrices and trace_RS eight values tr(R_l S_l). Returns −1, writing
/// nothing, when a lane's covariance is outside the range Newton's products take without
/// rescaling (the caller fits that group lane by lane); else the bit mask of the lanes that
/// settled, whose q, R and trace_RS are written (the others' are left for the robust fit).
int newton_fit_x8(const double (&transposed)[3][3][8], double* q, double* R, double* trace_RS);

}  // namespace arapedit::rotation_fit_detail
