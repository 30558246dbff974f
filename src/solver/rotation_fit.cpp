#include "solver/rotation_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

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

double abs_lanes(double x) { return std::abs(x); }
Row4 abs_lanes(Row4 x) { return x < 0.0 ? -x : x; }
double all_above(double d0, double d1, double d2, double floor) {
  return d0 > floor && d1 > floor && d2 > floor ? 1.0 : 0.0;
}
Row4 all_above(Row4 d0, Row4 d1, Row4 d2, Row4 floor) {
  const Row4 one = Row4{} + 1.0, zero{};
  return ((d0 > floor) & (d1 > floor) & (d2 > floor)) ? one : zero;
}

// One Newton step of max f(R) = tr(Rᵀ A) on SO(3) (see fit_rotation_from), from B = Rᵀ A:
// gradient g = vee(B − Bᵀ), Hessian M = tr(B) I − sym(B), θ = M⁻¹ g by M = L D Lᵀ. T is one
// cell (double) or four (Row4, a lane per cell: fit_rotations_from_x4). `ok` is 1 where every
// pivot is clearly positive, else 0: no maximum within reach (a rank-1 cell, or a start near a
// saddle) and θ is meaningless (but finite: a failed pivot divides by 1).
template <class T>
struct NewtonStep {
  T th0, th1, th2, ok;
};

template <class T>
NewtonStep<T> newton_step(const T (&b)[3][3]) {
  const T g0 = b[2][1] - b[1][2], g1 = b[0][2] - b[2][0], g2 = b[1][0] - b[0][1];
  const T t = b[0][0] + b[1][1] + b[2][2];
  const T m00 = t - b[0][0], m11 = t - b[1][1], m22 = t - b[2][2];
  const T m01 = -0.5 * (b[0][1] + b[1][0]), m02 = -0.5 * (b[0][2] + b[2][0]), m12 = -0.5 * (b[1][2] + b[2][1]);
  const T floor = 1e-9 * (abs_lanes(m00) + abs_lanes(m11) + abs_lanes(m22));
  const T one = T{} + 1.0;
  const T d0 = m00;
  const T inv0 = 1.0 / (d0 > floor ? d0 : one);
  const T l10 = m01 * inv0, l20 = m02 * inv0;
  const T d1 = m11 - l10 * m01;
  const T inv1 = 1.0 / (d1 > floor ? d1 : one);
  const T m12_reduced = m12 - l10 * m02;
  const T l21 = m12_reduced * inv1;
  const T d2 = m22 - l20 * m02 - l21 * m12_reduced;
  const T inv2 = 1.0 / (d2 > floor ? d2 : one);
  const T y0 = g0, y1 = g1 - l10 * y0, y2 = g2 - l20 * y0 - l21 * y1;
  const T th2 = y2 * inv2;
  const T th1 = y1 * inv1 - l21 * th2;
  const T th0 = y0 * inv0 - l10 * th1 - l20 * th2;
  return {th0, th1, th2, all_above(d0, d1, d2, floor)};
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
  const Eigen::Matrix3d A = scale > 1e-100 && scale < 1e100 ? Eigen::Matrix3d(covariance.transpose())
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
    const NewtonStep<double> newton = newton_step(b);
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

void fit_rotations_from_x4(const Eigen::Matrix3d* S, Eigen::Quaterniond* const* orientation, Eigen::Matrix3d* R) {
  // Lanes = cells. Only covariances in the range where no rescaling is needed go through the
  // vector path (all of them in practice); any other group is done lane by lane.
  for (int l = 0; l < 4; ++l) {
    const double scale = S[l].cwiseAbs().maxCoeff();
    if (!(scale > 1e-100 && scale < 1e100)) {
      for (int k = 0; k < 4; ++k) R[k] = fit_rotation_from(S[k], *orientation[k]);
      return;
    }
  }
  Row4 a[3][3];  // A = Sᵀ per lane
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = Row4{S[0](j, i), S[1](j, i), S[2](j, i), S[3](j, i)};
  Row4 qw, qx, qy, qz;
  for (int l = 0; l < 4; ++l) {
    qw[l] = orientation[l]->w(), qx[l] = orientation[l]->x(), qy[l] = orientation[l]->y(), qz[l] = orientation[l]->z();
  }
  constexpr int kMaxSteps = 6;
  constexpr double kConverged = 1e-10;  // as fit_rotation_from
  Row4 r[3][3];
  auto rotation_of_q = [&] {
    const Row4 xx = qx * qx, yy = qy * qy, zz = qz * qz, xy = qx * qy, xz = qx * qz, yz = qy * qz;
    const Row4 wx = qw * qx, wy = qw * qy, wz = qw * qz;
    r[0][0] = 1.0 - 2.0 * (yy + zz), r[0][1] = 2.0 * (xy - wz), r[0][2] = 2.0 * (xz + wy);
    r[1][0] = 2.0 * (xy + wz), r[1][1] = 1.0 - 2.0 * (xx + zz), r[1][2] = 2.0 * (yz - wx);
    r[2][0] = 2.0 * (xz - wy), r[2][1] = 2.0 * (yz + wx), r[2][2] = 1.0 - 2.0 * (xx + yy);
  };
  rotation_of_q();
  Row4 usable = Row4{} + 1.0;  // 1 while every pivot so far was positive, else 0
  Row4 last_step{};
  for (int step = 0; step < kMaxSteps; ++step) {
    Row4 b[3][3];  // B = Rᵀ A
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) b[i][j] = r[0][i] * a[0][j] + r[1][i] * a[1][j] + r[2][i] * a[2][j];
    // A lane whose pivot is not clearly positive is marked unusable for good and its step
    // replaced by zero, so the other lanes go on undisturbed.
    const NewtonStep<Row4> newton = newton_step(b);
    usable *= newton.ok;
    const Row4 th0 = newton.th0 * usable, th1 = newton.th1 * usable, th2 = newton.th2 * usable;
    // q ← normalise(q ⊗ (1, θ/2))
    const Row4 hx = 0.5 * th0, hy = 0.5 * th1, hz = 0.5 * th2;
    const Row4 nw = qw - qx * hx - qy * hy - qz * hz;
    const Row4 nx = qx + qw * hx + qy * hz - qz * hy;
    const Row4 ny = qy + qw * hy + qz * hx - qx * hz;
    const Row4 nz = qz + qw * hz + qx * hy - qy * hx;
    const Row4 inv_norm = 1.0 / sqrt_lanes(nw * nw + nx * nx + ny * ny + nz * nz);
    qw = nw * inv_norm, qx = nx * inv_norm, qy = ny * inv_norm, qz = nz * inv_norm;
    rotation_of_q();
    last_step = th0 * th0 + th1 * th1 + th2 * th2;
    if (all_lanes((usable == 0.0) | (last_step < kConverged))) break;
  }
  for (int l = 0; l < 4; ++l) {
    if (usable[l] != 0.0 && last_step[l] < kConverged) {
      *orientation[l] = Eigen::Quaterniond(qw[l], qx[l], qy[l], qz[l]);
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

Eigen::Matrix3d fit_rotation(const Eigen::Matrix3d& S) {
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();
  return fit_rotation(S, basis);
}

}  // namespace arapedit
