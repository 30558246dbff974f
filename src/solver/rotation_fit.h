#pragma once
// The local step's rotation fit: the rotation R maximising tr(R·S) for a 3×3 covariance
// S = Σ w e eᵀ' (rest edges times deformed edges), i.e. R = V·diag(1, 1, det(VUᵀ))·Uᵀ for
// the SVD S = UΣVᵀ. The det fix keeps R a rotation when the best orthogonal fit is a reflection.
// Thread-safety: pure functions, reentrant.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace arapedit {

/// Reference implementation with Eigen's JacobiSVD (slow, for tests and comparison).
Eigen::Matrix3d fit_rotation_svd(const Eigen::Matrix3d& S);

/// Fast robust fit: Jacobi eigen-decomposition of SᵀS, U built by Gram-Schmidt with
/// u₃ = u₁ × u₂ (so rank-deficient S — planar one-rings — are handled), same result as
/// fit_rotation_svd to ~1e-12 on well-conditioned input.
Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& S);

/// The same fit, warm-started: `basis` holds the right singular vectors found last time for
/// this cell (identity at first) and is updated. Between ARAP iterations a cell's covariance
/// changes little, so one Jacobi sweep usually suffices instead of four or five.
Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& S, Eigen::Matrix3d& basis);

/// The solver's inner-loop fit: Newton's method on SO(3) from the cell's previous rotation
/// `orientation` (updated in place). Between ARAP iterations that rotation is already close,
/// so one or two steps — each a 3×3 symmetric solve, no square roots but one normalisation —
/// reach the optimum to ~1e-14 rad. When the start is outside Newton's reach (the model is not
/// concave there, or it has not converged in a few steps) it falls back to fit_rotation, so the
/// result is the same optimum either way.
Eigen::Matrix3d fit_rotation_from(const Eigen::Matrix3d& S, Eigen::Quaterniond& orientation);

/// Four cells' fit_rotation_from at once, one per SIMD lane: the Newton steps of the four run
/// side by side without branches, so their divisions and square roots overlap instead of
/// queueing. Lanes that Newton cannot settle take the scalar path. Same results as four calls.
void fit_rotations_from_x4(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R);

/// Eight cells' fit_rotation_from at once: one AVX-512 vector per quantity where the build
/// has it (rotation_fit_x8_uses_avx512; 1.6× the four-lane fit's throughput on Zen 5), else two
/// four-lane fits. Same results as eight calls, to rounding.
void fit_rotations_from_x8(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R);

/// Eight cells' covariances in the layout the eight-lane fit works in: transposed[i][j][l] =
/// S_l(j, i), so one entry of the eight cells is one vector load (gathering them from 3×3
/// matrices cost the fit ~30% more).
struct CovarianceLanes8 {
  alignas(64) double transposed[3][3][8];
  [[nodiscard]] Eigen::Matrix3d cell(int lane) const;
};

/// The same fit for eight consecutive cells whose covariances come in lane form: orientation[l]
/// and R[l], l < 8, are the cells' warm starts and results, and trace_RS[l] receives tr(R_l S_l),
/// the part of the cell's energy that depends on the fit.
void fit_rotations_from_x8(const CovarianceLanes8& S, Eigen::Quaterniond* orientation, Eigen::Matrix3d* R,
                           double* trace_RS);

/// Whether this build's eight-cell fits run on AVX-512 (CMake's check of the building CPU).
bool rotation_fit_x8_uses_avx512();

}  // namespace arapedit
