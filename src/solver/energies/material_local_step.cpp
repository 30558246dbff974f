#include "solver/energies/material_local_step.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "geometry/errors.h"
#include "solver/rotation_fit.h"

namespace arapedit {
namespace {

using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Vector9d = Eigen::Matrix<double, 9, 1>;

}  // namespace

double material_objective(const Eigen::Matrix3d& A, const Eigen::Matrix3d& S, double deformed_sq, double mu,
                          const Eigen::Matrix3d& T) {
  const Eigen::Matrix3d strain = T.transpose() * T - Eigen::Matrix3d::Identity();
  return deformed_sq + (T * A).cwiseProduct(T).sum() - 2.0 * T.cwiseProduct(S.transpose()).sum() +
         mu * strain.squaredNorm();
}

double minimise_material_cell(const Eigen::Matrix3d& A, const Eigen::Matrix3d& S, double deformed_sq, double mu,
                              Eigen::Matrix3d& T, int* steps) {
  double f = material_objective(A, S, deformed_sq, mu, T);
  // What "no further progress" is measured against: the cell's own energy scale.
  const double scale = std::abs(deformed_sq) + std::abs(A.trace()) + 1e-300;
  constexpr int kMaxNewtonSteps = 40;
  // T stays orientation preserving: a nearly planar cell could otherwise flip through its
  // tangent plane (a reflection costs the penalty nothing and the data term little) and fold.
  const bool keep_orientation = T.determinant() > 0.0;
  int step = 0;
  for (; step < kMaxNewtonSteps; ++step) {
    const Eigen::Matrix3d strain = T.transpose() * T - Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d G = 2.0 * T * A - 2.0 * S.transpose() + 4.0 * mu * T * strain;
    const Eigen::Map<const Vector9d> g(G.data());
    if (!(g.squaredNorm() > 0.0)) break;
    // Hessian of f on vec(T) (column-major, index r + 3c), from the directional derivative
    // H[D] = 2 D A + 4μ (D P + T Dᵀ T + T Tᵀ D), P = TᵀT − I, written entry by entry:
    // H_(r,c),(r',c') = 2 A_cc' δ_rr' + 4μ (P_cc' δ_rr' + δ_cc' (TTᵀ)_rr' + T_rc' T_r'c).
    const Eigen::Matrix3d M = T * T.transpose();
    Matrix9d H;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        for (int c2 = 0; c2 < 3; ++c2)
          for (int r2 = 0; r2 < 3; ++r2) {
            double h = 4.0 * mu * T(r, c2) * T(r2, c);
            if (r == r2) h += 2.0 * A(c, c2) + 4.0 * mu * strain(c, c2);
            if (c == c2) h += 4.0 * mu * M(r, r2);
            H(r + 3 * c, r2 + 3 * c2) = h;
          }
    // Away from the orthogonal group the penalty's Hessian can be indefinite: shift it until
    // the Cholesky factor exists, which makes the step a descent direction.
    Eigen::LLT<Matrix9d> llt(H);
    const double diagonal = std::max(H.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    for (double shift = 1e-12 * diagonal; llt.info() != Eigen::Success && shift < 1e12 * diagonal; shift *= 10.0)
      llt.compute(H + shift * Matrix9d::Identity());
    if (llt.info() != Eigen::Success) break;
    const Vector9d delta = -llt.solve(g);
    const double slope = g.dot(delta);
    if (!(slope < 0.0) || !delta.allFinite()) break;
    const Eigen::Map<const Eigen::Matrix3d> D(delta.data());
    double t = 1.0, f_new = f;
    Eigen::Matrix3d T_new;
    bool accepted = false;
    for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
      T_new = T + t * D;
      if (keep_orientation && !(T_new.determinant() > 0.0)) continue;
      f_new = material_objective(A, S, deformed_sq, mu, T_new);
      if (f_new <= f + 1e-4 * t * slope) {
        accepted = true;
        break;
      }
    }
    if (!accepted || !std::isfinite(f_new)) break;
    const double decrease = f - f_new;
    T = T_new;
    f = f_new;
    if (decrease <= 1e-15 * scale) break;
  }
  if (steps) *steps = step;
  return std::max(0.0, f);
}

MaterialLocalStep::MaterialLocalStep(const ArapCells& cells, double lambda) : lambda_(lambda) {
  if (!(lambda > 0.0) || !std::isfinite(lambda))
    throw InvalidInputError("material_lambda must be a finite value > 0, got " + std::to_string(lambda));
  const auto n = static_cast<std::size_t>(cells.num_cells());
  rest_covariance_.assign(n, Eigen::Matrix3d::Zero());
  mu_.assign(n, 0.0);
  for (std::size_t c = 0; c < n; ++c) {
    double magnitude = 0.0;
    for (int k = cells.cell_begin[c]; k < cells.cell_begin[c + 1]; ++k) {
      const CellEdge& e = cells.edges[static_cast<std::size_t>(k)];
      const Eigen::Vector3d we = cells.weighted_rest_edge(e);
      // we = w·e, so w·e·eᵀ = we·weᵀ / w and |w|‖e‖² = ‖we‖² / |w| (zero weights were dropped).
      rest_covariance_[c].noalias() += we * we.transpose() / e.w;
      magnitude += we.squaredNorm() / std::abs(e.w);
    }
    mu_[c] = lambda * magnitude;
  }
}

double MaterialLocalStep::run(const ArapCells& cells, const RowPositions& X, std::vector<Eigen::Matrix3d>& T,
                              std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool, std::vector<double>* per_cell,
                              Start start) const {
  const auto n = static_cast<std::size_t>(cells.num_cells());
  if (T.size() != n || basis.size() != n) {
    T.assign(n, Eigen::Matrix3d::Identity());
    basis.assign(n, Eigen::Matrix3d::Identity());
    if (start == Start::warm) start = Start::fresh;
  }
  std::vector<double> partial(static_cast<std::size_t>(pool.threads()), 0.0);
  pool.run(n, [&](std::size_t begin, std::size_t end, int chunk) {
    double sum = 0.0;
    const double* x = X.data();
    Eigen::Matrix3d S;
    for (std::size_t c = begin; c < end; ++c) {
      const double deformed_sq = cell_covariance(cells, c, x, S);
      // Start from the better of the previous map and ARAP's best rotation: the rotation is
      // nearly optimal when λ is large (there Newton from a slightly-off T crawls), the previous
      // map when λ is small. Either way the start is no worse than the previous map.
      const Eigen::Matrix3d& A = rest_covariance_[c];
      const Eigen::Matrix3d R = fit_rotation(S, basis[c]);
      double e;
      if (start == Start::fresh) {
        T[c] = R;
        e = minimise_material_cell(A, S, deformed_sq, mu_[c], T[c]);
      } else if (start == Start::best) {
        // f is not convex in T: descend from the rotation and from the least-squares linear map
        // (exact as λ → 0), keep the lower minimum (the rotation's on a tie).
        T[c] = R;
        e = minimise_material_cell(A, S, deformed_sq, mu_[c], T[c]);
        const double ridge = 1e-9 * std::max(A.trace(), 1e-300);
        const Eigen::Matrix3d least_squares = (A + ridge * Eigen::Matrix3d::Identity()).ldlt().solve(S).transpose();
        // Written as R·P with P symmetric positive definite: a planar cell's least-squares map
        // is singular along the normal, and Newton from there could land on a reflection (as
        // cheap as a rotation to the penalty, and a wrong-way cell for its neighbours).
        const Eigen::Matrix3d P = 0.5 * (R.transpose() * least_squares + least_squares.transpose() * R);
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(P);
        const Eigen::Vector3d stretch = eig.eigenvalues().cwiseMax(1e-3);
        Eigen::Matrix3d L = R * eig.eigenvectors() * stretch.asDiagonal() * eig.eigenvectors().transpose();
        if (L.allFinite()) {
          const double e_l = minimise_material_cell(A, S, deformed_sq, mu_[c], L);
          if (e_l < e) {
            e = e_l;
            T[c] = L;
          }
        }
      } else {
        if (material_objective(A, S, deformed_sq, mu_[c], R) <= material_objective(A, S, deformed_sq, mu_[c], T[c]))
          T[c] = R;
        e = minimise_material_cell(A, S, deformed_sq, mu_[c], T[c]);
      }
      if (per_cell) (*per_cell)[c] = e;
      sum += e;
    }
    partial[static_cast<std::size_t>(chunk)] += sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

}  // namespace arapedit
