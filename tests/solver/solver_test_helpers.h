#pragma once
// Scenes and measurements shared by the solver tests (arap_solver_test, the energy variants,
// the degenerate inputs, the factorizations).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/procedural_shapes.h"
#include "solver/arap_solver.h"

namespace arapedit::test {

/// An n×3 right-hand side of uniform values in [-1, 1], reproducible from `seed`.
inline Eigen::MatrixX3d random_rhs(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d B(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) B(i, c) = u(rng);
  return B;
}

inline SolverSettings settings_for(EnergyVariant energy) {
  SolverSettings s;
  s.energy = energy;
  return s;
}

inline const std::vector<EnergyVariant>& all_variants() {
  static const std::vector<EnergyVariant> v = {EnergyVariant::spokes, EnergyVariant::spokes_rims, EnergyVariant::sr_arap,
                                               EnergyVariant::r_ring, EnergyVariant::material};
  return v;
}

/// Vertices whose rest position satisfies `pred`.
template <class Pred>
std::vector<int> vertices_where(const Mesh& mesh, Pred pred) {
  std::vector<int> out;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (pred(Eigen::Vector3d(mesh.V.row(v).transpose()))) out.push_back(v);
  return out;
}

/// Constraints moving `indices` by one rigid motion p ↦ R p + t.
inline Constraints rigid_constraints(const Mesh& mesh, const std::vector<int>& indices, const Eigen::Matrix3d& R,
                                     const Eigen::Vector3d& t) {
  Constraints c;
  c.indices = indices;
  c.targets.resize(static_cast<Eigen::Index>(indices.size()), 3);
  for (std::size_t k = 0; k < indices.size(); ++k)
    c.targets.row(static_cast<Eigen::Index>(k)) = (R * mesh.V.row(indices[k]).transpose() + t).transpose();
  return c;
}

inline Constraints concat(const Constraints& a, const Constraints& b) {
  Constraints c = a;
  c.indices.insert(c.indices.end(), b.indices.begin(), b.indices.end());
  c.targets.resize(a.targets.rows() + b.targets.rows(), 3);
  c.targets << a.targets, b.targets;
  return c;
}

/// The bar of arap_solver_test: make_bar({}) (10×1×1, 40×4×4 cells); left end fixed, right end
/// rotated 60° about z and moved (−3, 3, 0).
inline Constraints bend_bar(const Mesh& bar, double length = 10.0) {
  const auto left = vertices_where(bar, [](const Eigen::Vector3d& p) { return p.x() < 1e-9; });
  const auto right = vertices_where(bar, [&](const Eigen::Vector3d& p) { return p.x() > length - 1e-9; });
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return concat(rigid_constraints(bar, left, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()),
                rigid_constraints(bar, right, R, Eigen::Vector3d(-3.0, 3.0, 0.0)));
}

/// A rigid pose of the whole mesh reached from handles at both ends plus scattered vertices
/// (ARAP converges linearly: isolated handles on a long bar would need thousands of steps).
inline Constraints rigid_scene(const Mesh& mesh, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  t = Eigen::Vector3d(1.5, -2.0, 0.25);
  const double xmax = mesh.V.col(0).maxCoeff(), xmin = mesh.V.col(0).minCoeff();
  std::vector<int> handles;
  for (int v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.V(v, 0) < xmin + 1e-9 || mesh.V(v, 0) > xmax - 1e-9 || v % 37 == 0) handles.push_back(v);
  return rigid_constraints(mesh, handles, R, t);
}

/// Every iteration's energy is at most the previous one (relative slack for rounding); from
/// the first iteration's when the initial energy was not evaluated (NaN).
inline void check_monotone(const SolveResult& result, double slack = 1e-12) {
  double previous = std::isnan(result.initial_energy) && !result.history.empty() ? result.history.front().energy
                                                                                 : result.initial_energy;
  int violations = 0;
  for (const IterationReport& it : result.history) {
    if (!(it.energy <= previous * (1.0 + slack) + 1e-300)) ++violations;
    previous = it.energy;
  }
  CHECK(violations == 0);
}

/// Centroids of the bar's cross-sections: vertices grouped by rest x (stations of make_bar).
inline std::vector<Eigen::Vector3d> bar_centerline(const Mesh& bar, const Eigen::MatrixX3d& X) {
  std::map<long long, std::pair<Eigen::Vector3d, int>> stations;
  for (int v = 0; v < bar.num_vertices(); ++v) {
    auto& s = stations[std::llround(bar.V(v, 0) * 1e6)];
    if (s.second == 0) s.first.setZero();
    s.first += X.row(v).transpose();
    ++s.second;
  }
  std::vector<Eigen::Vector3d> out;
  for (const auto& [key, s] : stations) out.push_back(s.first / s.second);
  return out;
}

/// Turning angle (radians) of the centreline at station k, divided by the mean segment length.
inline double centerline_curvature(const std::vector<Eigen::Vector3d>& c, std::size_t k) {
  const Eigen::Vector3d a = c[k] - c[k - 1], b = c[k + 1] - c[k];
  const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
  return angle / (0.5 * (a.norm() + b.norm()));
}

/// For every interior edge (two triangles), the change of its dihedral angle between `rest`
/// and `X`; edges with both endpoints within `radius` of `center` (at rest) only.
inline double max_dihedral_change(const Mesh& mesh, const Eigen::MatrixX3d& X, const Eigen::Vector3d& center,
                                  double radius) {
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  auto normal = [&](const Eigen::MatrixX3d& P, int f) {
    const Eigen::Vector3d p0 = P.row(mesh.F(f, 0)), p1 = P.row(mesh.F(f, 1)), p2 = P.row(mesh.F(f, 2));
    return Eigen::Vector3d((p1 - p0).cross(p2 - p0).normalized());
  };
  double worst = 0.0;
  for (const auto& [edge, faces] : edge_faces) {
    if (faces.size() != 2) continue;
    if ((mesh.V.row(edge.first).transpose() - center).norm() > radius ||
        (mesh.V.row(edge.second).transpose() - center).norm() > radius)
      continue;
    auto angle = [&](const Eigen::MatrixX3d& P) {
      const Eigen::Vector3d n0 = normal(P, faces[0]), n1 = normal(P, faces[1]);
      return std::atan2(n0.cross(n1).norm(), n0.dot(n1));
    };
    worst = std::max(worst, std::abs(angle(X) - angle(mesh.V)));
  }
  return worst;
}

}  // namespace arapedit::test
