#include "solver/energies/sr_arap_local_step.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "geometry/errors.h"
#include "solver/rotation_fit.h"

namespace arapedit {

double total_surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

SrArapLocalStep::SrArapLocalStep(const Mesh& mesh, VertexAdjacency adjacency, double alpha,
                                 const std::vector<double>& stiffness)
    : adjacency_(std::move(adjacency)) {
  if (!(alpha >= 0.0) || !std::isfinite(alpha))
    throw InvalidInputError("sr_alpha must be a finite value >= 0, got " + std::to_string(alpha));
  const double area = total_surface_area(mesh);
  const int n = mesh.num_vertices();
  std::vector<double> beta(static_cast<std::size_t>(n), 0.0);
  for (int v = 0; v < n; ++v) {
    const int valence = adjacency_.valence(v);
    const double k = stiffness.empty() ? 1.0 : stiffness[static_cast<std::size_t>(v)];
    if (valence > 0) beta[static_cast<std::size_t>(v)] = alpha * area * k / valence;
  }
  gamma_.resize(adjacency_.neighbor.size());
  for (int v = 0; v < n; ++v)
    for (int s = adjacency_.begin[static_cast<std::size_t>(v)]; s < adjacency_.begin[static_cast<std::size_t>(v) + 1]; ++s)
      gamma_[static_cast<std::size_t>(s)] =
          0.5 * (beta[static_cast<std::size_t>(v)] + beta[static_cast<std::size_t>(adjacency_.neighbor[static_cast<std::size_t>(s)])]);
  coloring_ = greedy_vertex_coloring(adjacency_);
}

void SrArapLocalStep::sweep(std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool) {
  for (int color = 0; color < coloring_.num_colors(); ++color) {
    const int first = coloring_.class_begin[static_cast<std::size_t>(color)];
    const auto count = static_cast<std::size_t>(coloring_.class_begin[static_cast<std::size_t>(color) + 1] - first);
    // No two vertices of a class are adjacent: they read only rotations of other classes.
    pool.run(count, [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t k = begin; k < end; ++k) {
        const auto v = static_cast<std::size_t>(coloring_.vertices[static_cast<std::size_t>(first) + k]);
        Eigen::Matrix3d M = covariance_[v];
        for (int s = adjacency_.begin[v]; s < adjacency_.begin[v + 1]; ++s)
          M.noalias() += gamma_[static_cast<std::size_t>(s)] *
                         R[static_cast<std::size_t>(adjacency_.neighbor[static_cast<std::size_t>(s)])].transpose();
        R[v] = fit_rotation(M, basis[v]);
      }
    });
  }
}

double SrArapLocalStep::evaluate(const ArapCells& cells, const std::vector<Eigen::Matrix3d>& R, ParallelFor& pool,
                                 std::vector<double>* per_cell) {
  const auto n = static_cast<std::size_t>(cells.num_cells());
  std::vector<double> partial(static_cast<std::size_t>(pool.threads()), 0.0);
  pool.run(n, [&](std::size_t begin, std::size_t end, int chunk) {
    double sum = 0.0;
    for (std::size_t v = begin; v < end; ++v) {
      const Eigen::Matrix3d& Rv = R[v];
      double e = std::max(0.0, deformed_sq_[v] + cells.rest_energy[v] - 2.0 * Rv.cwiseProduct(covariance_[v].transpose()).sum());
      double coupling = 0.0;
      for (int s = adjacency_.begin[v]; s < adjacency_.begin[v + 1]; ++s)
        coupling += gamma_[static_cast<std::size_t>(s)] *
                    (Rv - R[static_cast<std::size_t>(adjacency_.neighbor[static_cast<std::size_t>(s)])]).squaredNorm();
      e += 0.5 * coupling;
      if (per_cell) (*per_cell)[v] = e;
      sum += e;
    }
    partial[static_cast<std::size_t>(chunk)] += sum;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

double SrArapLocalStep::run(const ArapCells& cells, const RowPositions& X, std::vector<Eigen::Matrix3d>& R,
                            std::vector<Eigen::Matrix3d>& basis, ParallelFor& pool, std::vector<double>* per_cell,
                            Start start) {
  const auto n = static_cast<std::size_t>(cells.num_cells());
  if (R.size() != n || basis.size() != n) {
    R.assign(n, Eigen::Matrix3d::Identity());
    basis.assign(n, Eigen::Matrix3d::Identity());
    if (start == Start::warm) start = Start::fresh;
  }
  covariance_.resize(n);
  deformed_sq_.resize(n);
  const bool fresh = start != Start::warm;
  pool.run(n, [&](std::size_t begin, std::size_t end, int) {
    const double* x = X.data();
    for (std::size_t c = begin; c < end; ++c) {
      deformed_sq_[c] = cell_covariance(cells, c, x, covariance_[c]);
      if (fresh) R[c] = fit_rotation(covariance_[c], basis[c]);
    }
  });
  sweep(R, basis, pool);
  double energy = evaluate(cells, R, pool, start == Start::relax ? nullptr : per_cell);
  if (start == Start::relax) {
    // Each sweep is a block-coordinate descent step: stop once it no longer pays.
    constexpr int kMaxSweeps = 20000;
    for (int sweeps = 1; sweeps < kMaxSweeps; ++sweeps) {
      sweep(R, basis, pool);
      const double next = evaluate(cells, R, pool, nullptr);
      const bool done = !(energy - next > 1e-13 * energy);
      energy = next;
      if (done) break;
    }
    if (per_cell) energy = evaluate(cells, R, pool, per_cell);
  }
  return energy;
}

}  // namespace arapedit
