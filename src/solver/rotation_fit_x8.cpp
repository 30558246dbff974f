// The eight-lane rotation fit. CMake compiles this file alone with AVX-512 when the building
// machine has it (ARAPEDIT_NATIVE_HAS_AVX512): the rest of the project stays on AVX2, where
// GCC 12 reports false warnings inside Eigen's AVX-512 code.
#include "solver/rotation_fit.h"
#include "solver/rotation_fit_lanes.h"

namespace arapedit {

void fit_rotations_from_x8(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
#if defined(__AVX512F__)
  rotation_fit_detail::fit_rotations_from_lanes<Row8>(S, orientation, R);
#else
  fit_rotations_from_x4(S, orientation, R);
  fit_rotations_from_x4(S + 4, orientation + 4, R + 4);
#endif
}

}  // namespace arapedit
