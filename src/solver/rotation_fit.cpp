#include "solver/rotation_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "solver/rotation_fit_newton.h"
#include "solver/simd_row.h"

namespace arapedit {

Eigen::Matrix3d fit_rotation_svd(const Eigen::Matrix3d& S) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d U = svd.matrixU();
  const Eigen::Matrix3d V = svd.matrixV();
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (V * U.transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  return V * D * U.transpose();
}

namespace {

// One Jacobi rotation zeroing A(p, q) of the symmetric 3×3 matrix A (upper triangle kept in
// full storage), accumulated into V.
template <int p, int q>
inline void jacobi_rotate(Eigen::Matrix3d& A, Eigen::Matrix3d& V) {
  constexpr int r = 3 - p - q;  // the third index
  const double apq = A(p, q);
  if (apq == 0.0) return;
  const double theta = (A(q, q) - A(p, p)) / (2.0 * apq);
  const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
  const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
  const double arp = A(r, p), arq = A(r, q);
  A(p, p) -= t * apq;
  A(q, q) += t * apq;
  A(p, q) = A(q, p) = 0.0;
  A(r, p) = A(p, r) = c * arp - s * arq;
  A(r, q) = A(q, r) = s * arp + c * arq;
  for (int k = 0; k < 3; ++k) {
    const double vkp = V(k, p), vkq = V(k, q);
    V(k, p) = c * vkp - s * vkq;
    V(k, q) = s * vkp + c * vkq;
  }
}

// Cyclic Jacobi on a symmetric 3×3 matrix: A → diag, V accumulates the eigenvectors.
// Converges quadratically; from a warm start one sweep usually reaches the tolerance
// (off-diagonal below 1e-12 of the diagonal, far below what the fit's accuracy needs).
void jacobi_eigen_symmetric(Eigen::Matrix3d& A, Eigen::Matrix3d& V) {
  for (int sweep = 0; sweep < 12; ++sweep) {
    const double off = A(0, 1) * A(0, 1) + A(0, 2) * A(0, 2) + A(1, 2) * A(1, 2);
    const double diag = A(0, 0) * A(0, 0) + A(1, 1) * A(1, 1) + A(2, 2) * A(2, 2);
    if (off <= 1e-24 * diag) return;
    jacobi_rotate<0, 1>(A, V);
    jacobi_rotate<0, 2>(A, V);
    jacobi_rotate<1, 2>(A, V);
  }
}

Eigen::Vector3d any_orthogonal_unit(const Eigen::Vector3d& u) {
  const Eigen::Vector3d axis = std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return u.cross(axis).normalized();
}

}  // namespace

Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& covariance, Eigen::Matrix3d& basis) {
  // R is invariant to scaling S; normalising keeps SᵀS and the convergence test far from
  // underflow for tiny one-rings.
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d S = covariance / scale;
  // Work in the previous eigenbasis: there SᵀS is already nearly diagonal.
  Eigen::Matrix3d A = basis.transpose() * (S.transpose() * S) * basis;
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();
  jacobi_eigen_symmetric(A, W);
  Eigen::Matrix3d V = basis * W;
  // The two largest eigenpairs (the third follows from them).
  const double l0 = A(0, 0), l1 = A(1, 1), l2 = A(2, 2);
  int first, second;
  if (l0 >= l1 && l0 >= l2) {
    first = 0;
    second = l1 >= l2 ? 1 : 2;
  } else if (l1 >= l2) {
    first = 1;
    second = l0 >= l2 ? 0 : 2;
  } else {
    first = 2;
    second = l0 >= l1 ? 0 : 1;
  }
  // Re-orthonormalise so rounding never accumulates across warm starts.
  const Eigen::Vector3d v1 = V.col(first).normalized();
  const Eigen::Vector3d v2 = (V.col(second) - v1.dot(V.col(second)) * v1).normalized();
  const Eigen::Vector3d v3 = v1.cross(v2);  // proper V: det = +1
  basis.col(0) = v1;
  basis.col(1) = v2;
  basis.col(2) = v3;

  Eigen::Vector3d u1 = S * v1;
  const double n1 = u1.norm();
  if (!(n1 > 1e-150)) return Eigen::Matrix3d::Identity();  // S ≈ 0: any rotation is optimal
  u1 /= n1;
  Eigen::Vector3d u2 = S * v2;
  u2 -= u1.dot(u2) * u1;
  const double n2 = u2.norm();
  u2 = n2 > 1e-13 * n1 ? Eigen::Vector3d(u2 / n2) : any_orthogonal_unit(u1);
  const Eigen::Vector3d u3 = u1.cross(u2);
  // S = U diag(σ1, σ2, ±σ3) Vᵀ with both U, V rotations, so R = V Uᵀ is the det-fixed optimum.
  return v1 * u1.transpose() + v2 * u2.transpose() + v3 * u3.transpose();
}

Eigen::Matrix3d fit_rotation_from(const Eigen::Matrix3d& covariance, Eigen::Quaterniond& orientation) {
  // Maximise f(R) = tr(R S) = tr(Rᵀ A), A = Sᵀ. With R → R exp([θ]×) and B = Rᵀ A:
  // f ≈ f(R) + gᵀθ − ½ θᵀ M θ, g = vee(B − Bᵀ), M = tr(B) I − sym(B); Newton: θ = M⁻¹ g
  // (newton_step, shared with the 4-lane fit).
  // Newton's step is invariant to scaling S, so S is rescaled only where M's products could
  // underflow or overflow.
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return Eigen::Matrix3d::Identity();
  const bool unscaled = scale > rotation_fit_detail::kUnscaledMin && scale < rotation_fit_detail::kUnscaledMax;
  const Eigen::Matrix3d A = unscaled ? Eigen::Matrix3d(covariance.transpose())
                                     : Eigen::Matrix3d(covariance.transpose() / scale);
  constexpr int kMaxSteps = 6;
  // Newton converges quadratically: after a step of |θ| < 1e-5 rad the rotation is within
  // ~1e-10 rad of the optimum, and the energy (second order in that error) within ~1e-20.
  constexpr double kConverged = 1e-10;  // on |θ|²
  Eigen::Quaterniond q = orientation;
  Eigen::Matrix3d R = q.toRotationMatrix();
  for (int step = 0; step < kMaxSteps; ++step) {
    const Eigen::Matrix3d B = R.transpose() * A;
    const double b[3][3] = {{B(0, 0), B(0, 1), B(0, 2)}, {B(1, 0), B(1, 1), B(1, 2)}, {B(2, 0), B(2, 1), B(2, 2)}};
    const rotation_fit_detail::NewtonStep<double> newton = rotation_fit_detail::newton_step(b);
    if (newton.ok == 0.0) break;  // leave it to the robust fit
    const double th0 = newton.th0, th1 = newton.th1, th2 = newton.th2;
    // Apply exp([θ]×) to second order through the unit quaternion (1, θ/2)/‖·‖: a rotation exactly.
    q = (q * Eigen::Quaterniond(1.0, 0.5 * th0, 0.5 * th1, 0.5 * th2)).normalized();
    R = q.toRotationMatrix();
    if (th0 * th0 + th1 * th1 + th2 * th2 < kConverged) {
      orientation = q;
      return R;
    }
  }
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  R = fit_rotation(covariance, basis);
  orientation = Eigen::Quaterniond(R);
  return R;
}

namespace {

/// `kLanes` cells' fit_rotation_from side by side, one per lane of V (newton_lanes); lanes that
/// Newton cannot settle take the scalar robust fit. Same results as kLanes calls of
/// fit_rotation_from, to rounding (a settled lane may take the group's extra steps).
template <class V>
void fit_rotations_from_lanes(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
  constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(double));
  // Only covariances in the range where no rescaling is needed go through the vector path
  // (all of them in practice); any other group is done lane by lane.
  for (int l = 0; l < kLanes; ++l) {
    const double scale = S[l].cwiseAbs().maxCoeff();
    if (!(scale > rotation_fit_detail::kUnscaledMin && scale < rotation_fit_detail::kUnscaledMax)) {
      for (int k = 0; k < kLanes; ++k) R[k] = fit_rotation_from(S[k], *orientation[k]);
      return;
    }
  }
  V a[3][3];  // A = Sᵀ per lane
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int l = 0; l < kLanes; ++l) a[i][j][l] = S[l](j, i);
  V q[4];
  for (int l = 0; l < kLanes; ++l) {
    q[0][l] = orientation[l]->w(), q[1][l] = orientation[l]->x(), q[2][l] = orientation[l]->y(), q[3][l] = orientation[l]->z();
  }
  V r[3][3];
  const V settled = rotation_fit_detail::newton_lanes(a, q, r);
  for (int l = 0; l < kLanes; ++l) {
    if (settled[l] != 0.0) {
      *orientation[l] = Eigen::Quaterniond(q[0][l], q[1][l], q[2][l], q[3][l]);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R[l](i, j) = r[i][j][l];
    } else {
      // Newton could not settle this lane from its start: the robust fit (as fit_rotation_from).
      Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
      R[l] = fit_rotation(S[l], basis);
      *orientation[l] = Eigen::Quaterniond(R[l]);
    }
  }
}

}  // namespace

void fit_rotations_from_x4(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
  fit_rotations_from_lanes<Row4>(S, orientation, R);
}

Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& S) {
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  return fit_rotation(S, basis);
}

}  // namespace arapedit
