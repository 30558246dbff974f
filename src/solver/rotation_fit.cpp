#include "solver/rotation_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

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
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) return Eigen::Matrix3d::Identity();
  // Maximise f(R) = tr(R S) = tr(Rᵀ A). With R → R exp([θ]×) and B = Rᵀ A:
  // f ≈ f(R) + gᵀθ − ½ θᵀ M θ, g = vee(B − Bᵀ), M = tr(B) I − sym(B); Newton: θ = M⁻¹ g.
  const Eigen::Matrix3d A = covariance.transpose() / scale;
  constexpr int kMaxSteps = 6;
  constexpr double kConverged = 1e-14;  // |θ|² of the last step: the next would be ~|θ|⁴
  Eigen::Quaterniond q = orientation;
  Eigen::Matrix3d R = q.toRotationMatrix();
  for (int step = 0; step < kMaxSteps; ++step) {
    const Eigen::Matrix3d B = R.transpose() * A;
    const double g0 = B(2, 1) - B(1, 2), g1 = B(0, 2) - B(2, 0), g2 = B(1, 0) - B(0, 1);
    const double t = B.trace();
    const double m00 = t - B(0, 0), m11 = t - B(1, 1), m22 = t - B(2, 2);
    const double m01 = -0.5 * (B(0, 1) + B(1, 0)), m02 = -0.5 * (B(0, 2) + B(2, 0)), m12 = -0.5 * (B(1, 2) + B(2, 1));
    // Cholesky of M; a pivot that is not clearly positive means no maximum within reach
    // (a rank-1 cell, or a start near a saddle): leave it to the robust fit.
    const double floor = 1e-9 * (std::abs(m00) + std::abs(m11) + std::abs(m22));
    const double l00 = m00;
    if (!(l00 > floor)) break;
    const double l10 = m01 / l00, l20 = m02 / l00;
    const double l11 = m11 - l10 * m01;
    if (!(l11 > floor)) break;
    const double l21 = (m12 - l10 * m02) / l11;
    const double l22 = m22 - l20 * m02 - l21 * (m12 - l10 * m02);
    if (!(l22 > floor)) break;
    // M = L D Lᵀ (unit lower L, D = diag(l00, l11, l22)): solve for θ.
    const double y0 = g0, y1 = g1 - l10 * y0, y2 = g2 - l20 * y0 - l21 * y1;
    const double th2 = y2 / l22;
    const double th1 = y1 / l11 - l21 * th2;
    const double th0 = y0 / l00 - l10 * th1 - l20 * th2;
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

Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& S) {
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  return fit_rotation(S, basis);
}

}  // namespace arapedit
