// The eight-lane rotation fit. CMake compiles this file alone with AVX-512 when the building
// machine has it (ARAPEDIT_NATIVE_HAS_AVX512): the rest of the project stays on AVX2, where
// GCC 12 reports false warnings inside Eigen's AVX-512 code.
#include <cstring>

#include "solver/rotation_fit.h"
#include "solver/rotation_fit_lanes.h"

namespace arapedit {

Eigen::Matrix3d CovarianceLanes8::cell(int lane) const {
  Eigen::Matrix3d S;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S(j, i) = transposed[i][j][lane];
  return S;
}

void fit_rotations_from_x8(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
#if defined(__AVX512F__)
  rotation_fit_detail::fit_rotations_from_lanes<Row8>(S, orientation, R);
#else
  fit_rotations_from_x4(S, orientation, R);
  fit_rotations_from_x4(S + 4, orientation + 4, R + 4);
#endif
}

#if defined(__AVX512F__)
namespace {
// Lane by lane, as fit_rotation_from: groups whose scale the vector path cannot take.
void fit_lanes_one_by_one(const CovarianceLanes8& S, Eigen::Quaterniond* orientation, Eigen::Matrix3d* R,
                          double* trace_RS) {
  for (int l = 0; l < 8; ++l) {
    const Eigen::Matrix3d covariance = S.cell(l);
    R[l] = fit_rotation_from(covariance, orientation[l]);
    trace_RS[l] = (R[l] * covariance).trace();
  }
}
}  // namespace
#endif

void fit_rotations_from_x8(const CovarianceLanes8& S, Eigen::Quaterniond* orientation, Eigen::Matrix3d* R,
                           double* trace_RS) {
#if defined(__AVX512F__)
  using V = Row8;
  V a[3][3];  // A = Sᵀ per lane: the layout S comes in
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) std::memcpy(&a[i][j], S.transposed[i][j], sizeof(V));
  // Only covariances in the range where Newton's products neither underflow nor overflow go
  // through the vector path (all of them in practice); NaN sticks in the running maximum.
  V scale{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const V x = rotation_fit_detail::abs_lanes(a[i][j]);
      scale = ((x > scale) | (x != x)) ? x : scale;
    }
  if (!all_lanes((scale > 1e-100) & (scale < 1e100))) return fit_lanes_one_by_one(S, orientation, R, trace_RS);
  V q[4];
  for (int l = 0; l < 8; ++l) {
    const double* c = orientation[l].coeffs().data();  // x, y, z, w
    q[0][l] = c[3], q[1][l] = c[0], q[2][l] = c[1], q[3][l] = c[2];
  }
  V r[3][3];
  const V settled = rotation_fit_detail::newton_lanes(a, q, r);
  V trace{};  // tr(R S) = Σ R_ij S_ji = Σ r_ij a_ij
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) trace += r[i][j] * a[i][j];
  for (int l = 0; l < 8; ++l) {
    if (settled[l] != 0.0) {
      double* c = orientation[l].coeffs().data();
      c[0] = q[1][l], c[1] = q[2][l], c[2] = q[3][l], c[3] = q[0][l];
      double* m = R[l].data();  // column-major
      for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) m[i + 3 * j] = r[i][j][l];
      trace_RS[l] = trace[l];
    } else {
      // Newton could not settle this lane from its start: the robust fit (as fit_rotation_from).
      const Eigen::Matrix3d covariance = S.cell(l);
      Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
      R[l] = fit_rotation(covariance, basis);
      orientation[l] = Eigen::Quaterniond(R[l]);
      trace_RS[l] = (R[l] * covariance).trace();
    }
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

}  // namespace arapedit
