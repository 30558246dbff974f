// The eight-cell rotation fits (rotation_fit.h). Where the build has the AVX-512 kernel
// (ARAPEDIT_AVX512_FIT, rotation_fit_avx512.cpp) the Newton steps of the eight run in one
// vector each; elsewhere two four-lane fits do the work.
#include "solver/rotation_fit.h"

#include "solver/rotation_fit_avx512.h"

namespace arapedit {

#if defined(ARAPEDIT_AVX512_FIT)
// The kernel reads and writes the cells' states through their storage.
static_assert(sizeof(Eigen::Quaterniond) == 4 * sizeof(double), "Quaterniond is x, y, z, w");
static_assert(sizeof(Eigen::Matrix3d) == 9 * sizeof(double), "Matrix3d is nine column-major doubles");
#endif

bool rotation_fit_x8_uses_avx512() {
#if defined(ARAPEDIT_AVX512_FIT)
  return true;
#else
  return false;
#endif
}

Eigen::Matrix3d CovarianceLanes8::cell(int lane) const {
  Eigen::Matrix3d S;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S(j, i) = transposed[i][j][lane];
  return S;
}

void fit_rotations_from_x8(const CovarianceLanes8& S, Eigen::Quaterniond* orientation, Eigen::Matrix3d* R,
                           double* trace_RS) {
#if defined(ARAPEDIT_AVX512_FIT)
  const int settled = rotation_fit_detail::newton_fit_x8(S.transposed, orientation[0].coeffs().data(), R[0].data(),
                                                         trace_RS);
  for (int l = 0; l < 8; ++l) {
    if (settled >= 0 && (settled >> l & 1)) continue;
    const Eigen::Matrix3d covariance = S.cell(l);
    if (settled < 0) {
      // A scale Newton's products cannot take unscaled: this lane as fit_rotation_from does it.
      R[l] = fit_rotation_from(covariance, orientation[l]);
    } else {
      // Newton could not settle this lane from its start: the robust fit (as fit_rotation_from).
      Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
      R[l] = fit_rotation(covariance, basis);
      orientation[l] = Eigen::Quaterniond(R[l]);
    }
    trace_RS[l] = (R[l] * covariance).trace();
  }
#else
  Eigen::Matrix3d covariance[8];
  Eigen::Quaterniond* start[8];
  for (int l = 0; l < 8; ++l) covariance[l] = S.cell(l), start[l] = &orientation[l];
  fit_rotations_from_x4(covariance, start, R);
  fit_rotations_from_x4(covariance + 4, start + 4, R + 4);
  for (int l = 0; l < 8; ++l) trace_RS[l] = (R[l] * covariance[l]).trace();
#endif
}

void fit_rotations_from_x8(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
#if defined(ARAPEDIT_AVX512_FIT)
  CovarianceLanes8 lanes;
  Eigen::Quaterniond q[8];
  for (int l = 0; l < 8; ++l) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) lanes.transposed[i][j][l] = S[l](j, i);
    q[l] = *orientation[l];
  }
  double trace[8];
  fit_rotations_from_x8(lanes, q, R, trace);
  for (int l = 0; l < 8; ++l) *orientation[l] = q[l];
#else
  fit_rotations_from_x4(S, orientation, R);
  fit_rotations_from_x4(S + 4, orientation + 4, R + 4);
#endif
}

}  // namespace arapedit
