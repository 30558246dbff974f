#include "solver/arap_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

#include "geometry/disjoint_sets.h"
#include "geometry/errors.h"
#include "geometry/mesh_validation.h"
#include "geometry/number_parsing.h"
#include "solver/anderson_acceleration.h"
#include "solver/arap_cells.h"
#include "solver/cotan_weights.h"
#include "solver/rigid_motion_fit.h"
#include "solver/energies/cell_covariance.h"
#include "solver/energies/material_local_step.h"
#include "solver/energies/r_ring_cells.h"
#include "solver/energies/spokes_cells.h"
#include "solver/energies/spokes_rims_cells.h"
#include "solver/energies/sr_arap_local_step.h"
#include "solver/energies/vertex_adjacency.h"
#include "solver/mesh_edge_pattern.h"
#include "solver/parallel_for.h"
#include "solver/prefetch.h"
#include "solver/rotation_fit.h"
#include "solver/simd_row.h"
#include "solver/sparse_cholesky.h"
#include "solver/supernodal_cholesky.h"
#include "solver/vertex_locality_order.h"

namespace arapedit {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Components of the vertices joined by cell edges of non-zero weight.
std::vector<int> weighted_components(const ArapCells& cells, int& count) {
  DisjointSets sets(cells.num_vertices);
  for (const CellEdge& e : cells.edges) sets.unite(e.a, e.b);
  return sets.labels(count);
}

}  // namespace

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::converged: return "converged";
    case SolveStatus::iteration_cap: return "iteration cap reached";
    case SolveStatus::cancelled: return "cancelled";
    case SolveStatus::no_free_vertices: return "nothing to solve (every vertex constrained or held rigid)";
  }
  return "unknown";
}

// What depends on the mesh and the settings alone: built once, then shared read-only by every
// solver made from it (ArapSolver::shared_precompute), whatever their constrained sets.
//
// Inside, vertices are numbered in a locality order (vertex_locality_order.h): `mesh` and
// everything built from it use that numbering; the interface converts at the boundary.
struct ArapSolver::SharedPrecompute {
  VertexOrder order;
  Mesh mesh;                      // in the internal order
  Eigen::MatrixX3d rest_external; // the caller's rest positions, in the caller's order
  SolverSettings settings;        // as the caller gave them
  PrecomputeReport report;        // the mesh's part: weights, cells, analysis
  ArapCells cells;
  Eigen::SparseMatrix<double> L;  // full #V×#V system matrix
  std::vector<int> component;     // weighted component per vertex
  int num_components = 0;
  double energy_scale = 0.0;      // Σ rest energies: "zero" energy is judged against it
  SupernodalCholesky mesh_analysis;  // ordering and structure of the whole mesh's system
  // Variants whose local step is not "fit each cell's rotation to X alone". SR-ARAP's keeps
  // scratch, so each solver runs a copy; the material one is read-only.
  std::optional<SrArapLocalStep> sr_arap;
  std::optional<MaterialLocalStep> material;

  SharedPrecompute(const Mesh& rest, SolverSettings s) : rest_external(rest.V), settings(std::move(s)) {}

  void reorder(const Mesh& rest) {
    const auto start = Clock::now();
    order = morton_vertex_order(rest.V);
    mesh = reordered_mesh(rest, order);
    report.reorder_seconds = seconds_since(start);
  }

  [[nodiscard]] int to_internal(int v) const { return order.internal_of[static_cast<std::size_t>(v)]; }
  template <typename T>
  [[nodiscard]] std::vector<T> values_to_internal(const std::vector<T>& external) const {
    if (external.empty()) return {};
    std::vector<T> internal(external.size());
    for (std::size_t i = 0; i < internal.size(); ++i) internal[i] = external[static_cast<std::size_t>(order.external_of[i])];
    return internal;
  }

  // Weights, cells and the whole mesh's system matrix (the first of the precompute's tasks).
  void build_cells_and_matrix() {
    auto start = Clock::now();
    const EdgeWeights weights = cotan_edge_weights(mesh.V, mesh.F, settings.weights);
    report.num_edges = static_cast<int>(weights.w.size());
    report.clamped_weights = weights.clamped;
    report.degenerate_triangles = weights.degenerate_triangles;
    const std::vector<char> referenced = vertices_in_triangles(mesh.num_vertices(), mesh.F);
    report.unreferenced_vertices = static_cast<int>(std::count(referenced.begin(), referenced.end(), 0));
    const std::vector<double> stiffness = values_to_internal(settings.vertex_stiffness);
    switch (settings.energy) {
      case EnergyVariant::spokes:
        cells = build_spokes_cells(mesh, weights, stiffness);
        break;
      case EnergyVariant::spokes_rims:
        cells = build_spokes_rims_cells(mesh, settings.weights, stiffness, &report.clamped_weights);
        break;
      case EnergyVariant::r_ring:
        cells = build_r_ring_cells(mesh, weights, settings.ring_radius, values_to_internal(settings.vertex_ring_radius),
                                   stiffness);
        break;
      case EnergyVariant::sr_arap:
        cells = build_spokes_cells(mesh, weights, stiffness);
        sr_arap.emplace(mesh, vertex_adjacency(mesh.num_vertices(), weights), settings.sr_alpha, stiffness);
        break;
      case EnergyVariant::material:
        cells = build_spokes_cells(mesh, weights, stiffness);
        material.emplace(cells, settings.material_lambda);
        break;
    }
    // The interface maps cells to the caller's vertices one to one (ArapSolver::cell_energies).
    if (cells.num_cells() != mesh.num_vertices())
      throw SolverError("internal: " + std::to_string(cells.num_cells()) + " cells for " +
                        std::to_string(mesh.num_vertices()) + " vertices");
    report.energy = to_string(settings.energy);
    report.cell_edges = static_cast<long long>(cells.edges.size());
    report.weights_seconds = seconds_since(start);

    start = Clock::now();
    L = cells.system_matrix();
    component = weighted_components(cells, num_components);
    energy_scale = std::accumulate(cells.rest_energy.begin(), cells.rest_energy.end(), 0.0);
    report.matrix_seconds = seconds_since(start);
  }
};

struct ArapSolver::Impl {
  ParallelFor pool;  // first: the precompute runs on it while the members below are bound
  std::shared_ptr<const SharedPrecompute> shared;
  const VertexOrder& order;
  const Mesh& mesh;  // internal order, as everything below but `constrained`
  const SolverSettings& settings;
  const ArapCells& cells;
  const Eigen::SparseMatrix<double>& L;
  const std::vector<int>& component;
  const int num_components;
  const double energy_scale;
  const SupernodalCholesky& mesh_analysis;
  const MaterialLocalStep* material;  // null unless the material energy
  PrecomputeReport report;

  // Per constrained set.
  std::vector<int> constrained;           // the caller's indices, in the caller's order
  std::vector<int> constrained_internal;  // the same vertices, internal indices
  bool factorized = false;
  std::vector<int> free_of_vertex;   // reduced row, or -1 for constrained/held
  std::vector<int> vertex_of_free;   // reduced row → vertex
  std::vector<char> held;            // held at the initial guess (component without constraint)
  // The components with free vertices (the others are held, or constrained throughout: a
  // vertex in no triangle is a component of its own).
  std::vector<int> moving_components;
  Eigen::SparseMatrix<double, Eigen::RowMajor> L_free_fixed;  // free rows × all columns (fixed ones only)
  SparseCholesky cholesky;
  // The global step works in the solve's row order: the RHS is written there and the solution
  // read from there, so the solve needs no permutation of its own.
  std::vector<int> vertex_of_solve_row;  // solve row → vertex
  std::vector<Row4> solve_rows;          // RHS, then solution, in that order

  std::optional<SrArapLocalStep> sr_arap;  // this solver's copy of the shared one
  std::vector<Eigen::Matrix3d> rotations;  // per cell: R_c (T_c for the material energy)
  std::vector<Eigen::Matrix3d> bases;      // per-cell warm start of SR-ARAP's and the material energy's fits
  std::vector<Eigen::Quaterniond> orientations;  // per-cell warm start of the plain variants' fit
  // Local-step scratch (see local_step): a vertex's deformed and rest positions in one cache
  // line, so an edge's far end costs one line for both positions.
  struct alignas(64) PositionPair {
    Row4 deformed, rest;
  };
  std::vector<PositionPair> position_pairs;
  // Set by solve() while position_pairs' deformed halves are its iterate (the plain variants
  // write the iterates there, not in X): the local step then skips loading them from X.
  bool positions_loaded = false;

  // Reads `pre` only, after building it from `rest` through `to_build` (the same object, or
  // null when it is built already).
  Impl(std::shared_ptr<const SharedPrecompute> pre, SharedPrecompute* to_build, const Mesh* rest)
      : pool(std::max(1, pre->settings.threads)),
        shared(to_build ? built(std::move(pre), *to_build, *rest) : std::move(pre)),
        order(shared->order),
        mesh(shared->mesh),
        settings(shared->settings),
        cells(shared->cells),
        L(shared->L),
        component(shared->component),
        num_components(shared->num_components),
        energy_scale(shared->energy_scale),
        mesh_analysis(shared->mesh_analysis),
        material(shared->material ? &*shared->material : nullptr),
        report(shared->report),
        sr_arap(shared->sr_arap) {}

  // The factorization's ordering and structure depend on the topology only: they are computed
  // once per mesh, on the pool's second thread while this one computes weights and cells (with
  // one thread, after them). Each constrained set then restricts it. The analysis reads the
  // renumbered triangles: AMD takes 20% less time on a pattern in that spatial order than in a
  // subdivision's (×4: 140 against 176 ms), more than the renumbering it waits for (~10 ms).
  std::shared_ptr<const SharedPrecompute> built(std::shared_ptr<const SharedPrecompute> ptr, SharedPrecompute& pre,
                                                const Mesh& rest) {
    pre.report.num_vertices = rest.num_vertices();
    pre.reorder(rest);
    pool.run_beside([&] { pre.build_cells_and_matrix(); },
                    [&] {
                      const auto start = Clock::now();
                      const SparsityPattern pattern = mesh_edge_pattern(pre.mesh.num_vertices(), pre.mesh.F);
                      pre.mesh_analysis.analyze(pattern.n, pattern.column_start.data(), pattern.row.data());
                      pre.report.analysis_seconds = seconds_since(start);
                    });
    return ptr;
  }

  // How a local step treats the per-cell state in R when the cells' maps depend on more than X
  // (SR-ARAP's coupled rotations, the material energy's Newton iterate); the plain rotation
  // variants ignore it: their local step is a function of X alone.
  enum class Start {
    fresh,  // start of a solve from the rest-based guess: state rebuilt from X
    warm,   // every later iteration: continue from the state in R
    relax,  // energy queries: the best state for X (SR-ARAP: sweeps to convergence; material: two starts)
  };
  [[nodiscard]] bool stateful() const { return sr_arap.has_value() || material != nullptr; }

  // Local step: fits every cell's map to `X`, returns the total energy of X.
  double local_step(const RowPositions& X, std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Matrix3d>& basis,
                    std::vector<double>* per_cell, Start start) {
    if (sr_arap) {  // branch once per local step: the spokes loop below stays as it was
      const auto mode = start == Start::warm    ? SrArapLocalStep::Start::warm
                        : start == Start::relax ? SrArapLocalStep::Start::relax
                                                : SrArapLocalStep::Start::fresh;
      return sr_arap->run(cells, X, R, basis, pool, per_cell, mode);
    }
    if (material)
      return material->run(cells, X, R, basis, pool, per_cell,
                           start == Start::warm    ? MaterialLocalStep::Start::warm
                           : start == Start::relax ? MaterialLocalStep::Start::best
                                                   : MaterialLocalStep::Start::fresh);
    const int num_cells = cells.num_cells();
    R.resize(static_cast<std::size_t>(num_cells));
    // The solver's own iterations warm-start each cell's fit from its last rotation (Newton on
    // SO(3), one or two steps); energy queries fit from scratch and leave that state alone.
    std::vector<Eigen::Quaterniond>* warm = start == Start::relax ? nullptr : &orientations;
    if (warm && (start == Start::fresh || warm->size() != static_cast<std::size_t>(num_cells)))
      warm->assign(static_cast<std::size_t>(num_cells), Eigen::Quaterniond::Identity());
    // Positions padded to four lanes: an edge's difference and its three covariance rows are
    // then one vector operation each. The solver's iterations keep theirs and write the rest
    // halves once; energy queries fill a fresh copy.
    std::vector<PositionPair> relax_positions;
    std::vector<PositionPair>& P = warm ? position_pairs : relax_positions;
    if (!(warm && positions_loaded)) load_positions(X, P);
    std::vector<double> partial(static_cast<std::size_t>(pool.threads()), 0.0);
    pool.run(static_cast<std::size_t>(num_cells), [&](std::size_t begin, std::size_t end, int chunk) {
      double sum = 0.0;
      const PositionPair* p = P.data();
      const CellEdge* edge = cells.edges.data();
      // Cells go eight at a time: their covariances first, written in the lanes of the eight
      // fits that follow side by side (energy queries and a chunk's last few cells fit one by
      // one from the same lanes).
      constexpr std::size_t kGroup = 8;
      // Positions are read at the edges' far ends, addresses the hardware prefetcher cannot
      // guess: asking for them 64 edges ahead took the ×4 local step from 5.2–5.6 to 4.9–5.0 ms
      // (32 ahead gained less, 160 as much).
      constexpr int kPositionPrefetchAhead = 64;
      const int last_edge = static_cast<int>(cells.edges.size()) - 1;
      CovarianceLanes8 S;
      double deformed_sq[kGroup], trace_RS[kGroup];
      for (std::size_t first = begin; first < end; first += kGroup) {
        const std::size_t count = std::min(kGroup, end - first);
        for (std::size_t g = 0; g < count; ++g) {
          const std::size_t c = first + g;
          // S = Σ w e e'ᵀ: row r accumulates (w e)_r · e'; q accumulates w e'∘e'.
          Row4 s[3]{}, q{};
          for (int k = cells.cell_begin[c], k_end = cells.cell_begin[c + 1]; k < k_end; ++k) {
            const CellEdge& e = edge[k];
            prefetch_line(&p[edge[std::min(k + kPositionPrefetchAhead, last_edge)].b]);
            const Row4 d = p[e.a].deformed - p[e.b].deformed;
            const Row4 we = e.w * (p[e.a].rest - p[e.b].rest);
            s[0] += we[0] * d;
            s[1] += we[1] * d;
            s[2] += we[2] * d;
            q += e.w * (d * d);
          }
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) S.transposed[i][j][g] = s[j][i];
          deformed_sq[g] = lane_sum3(q);
        }
        if (warm && count == kGroup) {
          fit_rotations_from_x8(S, &(*warm)[first], &R[first], trace_RS);
        } else {
          for (std::size_t g = 0; g < count; ++g) {
            const Eigen::Matrix3d covariance = S.cell(static_cast<int>(g));
            R[first + g] = warm ? fit_rotation_from(covariance, (*warm)[first + g]) : fit_rotation(covariance);
            trace_RS[g] = (R[first + g] * covariance).trace();
          }
        }
        for (std::size_t g = 0; g < count; ++g) {
          const std::size_t c = first + g;
          const double e_c = std::max(0.0, deformed_sq[g] + cells.rest_energy[c] - 2.0 * trace_RS[g]);
          if (per_cell) (*per_cell)[c] = e_c;
          sum += e_c;
        }
      }
      partial[static_cast<std::size_t>(chunk)] += sum;
    });
    return std::accumulate(partial.begin(), partial.end(), 0.0);
  }

  // X into the deformed halves of P (and the rest halves where P is new).
  void load_positions(const RowPositions& X, std::vector<PositionPair>& P) {
    const bool rest_missing = P.size() != static_cast<std::size_t>(X.rows());
    if (rest_missing) P.resize(static_cast<std::size_t>(X.rows()));
    pool.run_rows(static_cast<std::size_t>(X.rows()), [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t v = begin; v < end; ++v) {
        const auto row = static_cast<Eigen::Index>(v);
        P[v].deformed = Row4{X(row, 0), X(row, 1), X(row, 2), 0.0};
        if (rest_missing) P[v].rest = Row4{cells.rest(row, 0), cells.rest(row, 1), cells.rest(row, 2), 0.0};
      }
    });
  }

  // Right-hand side of the reduced global step, b = Σ R_c (w e) over each free vertex's
  // incidences, into solve_rows in the solve's order (rows taken in the free order, whose
  // incidences and rotations are near one another in memory). The rotations come from memory
  // on large meshes (the solve's stream evicts them), at addresses the incidences name: asking
  // for them 64 incidences ahead took the ×4 pass from 2.7–2.9 to 1.75–1.97 ms (48–192 ahead
  // did alike; computing the RHS in the local step instead, by scattering each cell's terms,
  // cost the local step more than it saved).
  static constexpr std::size_t kRotationPrefetchAhead = 64;
  void assemble_rhs(const std::vector<Eigen::Matrix3d>& R, const Eigen::MatrixX3d& fixed_term) {
    const auto n_free = static_cast<std::size_t>(vertex_of_free.size());
    solve_rows.resize(n_free);
    const std::vector<int>& position = cholesky.solve_position();
    pool.run(n_free, [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t r = begin; r < end; ++r) {
        const int v = vertex_of_free[r];
        const auto row = static_cast<Eigen::Index>(r);
        // R_c v as three lane-wise multiply-adds of R's columns (Eigen's fixed 3×3 product
        // is nine scalar ones): the RHS pass 10–15% faster on ×4.
        Row4 b{fixed_term(row, 0), fixed_term(row, 1), fixed_term(row, 2), 0.0};
        for (int k = cells.rhs_begin[static_cast<std::size_t>(v)]; k < cells.rhs_begin[static_cast<std::size_t>(v) + 1]; ++k) {
          const RhsIncidence& inc = cells.rhs[static_cast<std::size_t>(k)];
          if (static_cast<std::size_t>(k) + kRotationPrefetchAhead < cells.rhs.size()) {
            const auto* ahead = reinterpret_cast<const char*>(
                R[static_cast<std::size_t>(cells.rhs[static_cast<std::size_t>(k) + kRotationPrefetchAhead].cell)].data());
            prefetch_line(ahead);
            prefetch_line(ahead + 64);  // a 72 B rotation spans two lines at most
          }
          Row4 c0, c1, c2;
          matrix3_columns(R[static_cast<std::size_t>(inc.cell)].data(), c0, c1, c2);
          b += c0 * inc.v[0] + c1 * inc.v[1] + c2 * inc.v[2];
        }
        solve_rows[static_cast<std::size_t>(position[r])] = b;
      }
    });
  }
};

ArapSolver::ArapSolver(const Mesh& rest, SolverSettings settings) {
  validate_mesh(rest, "mesh");
  if (rest.V.rows() == 0) throw InvalidInputError("mesh has no vertices");
  {
    // The weights multiply up to four coordinates: beyond these scales their products leave
    // double's range and whole regions lose their weights (they would stay at rest, torn off).
    // Over the vertices a triangle uses (the others only stay where they are); a mesh of
    // coincident vertices is degenerate, not out of scale, and goes on to be held rigid.
    Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), high = -low;
    for (Eigen::Index f = 0; f < rest.F.rows(); ++f)
      for (int c = 0; c < 3; ++c) {
        low = low.cwiseMin(rest.V.row(rest.F(f, c)).transpose());
        high = high.cwiseMax(rest.V.row(rest.F(f, c)).transpose());
      }
    const double diagonal = rest.F.rows() > 0 ? diagonal_length(high - low) : 0.0;
    if (diagonal > 0.0 && (!(diagonal >= 1e-60) || !(diagonal <= 1e60))) {
      const std::string size = std::isfinite(diagonal) ? number_text(diagonal) : "beyond double's range";
      throw InvalidInputError("mesh: its bounding box's diagonal (" + size +
                              ") is outside [1e-60, 1e60], the scales the solver computes in; rescale the mesh");
    }
  }
  if (settings.threads < 1) throw InvalidInputError("solver threads must be >= 1");
  if (!settings.vertex_stiffness.empty()) {
    if (static_cast<int>(settings.vertex_stiffness.size()) != rest.num_vertices())
      throw InvalidInputError("vertex_stiffness has " + std::to_string(settings.vertex_stiffness.size()) +
                              " values for " + std::to_string(rest.num_vertices()) + " vertices");
    for (std::size_t i = 0; i < settings.vertex_stiffness.size(); ++i)
      if (!(settings.vertex_stiffness[i] >= kMinVertexStiffness && settings.vertex_stiffness[i] <= kMaxVertexStiffness))
        throw InvalidInputError("vertex_stiffness[" + std::to_string(i) + "] must be in [" +
                                number_text(kMinVertexStiffness) + ", " + number_text(kMaxVertexStiffness) + "], got " +
                                number_text(settings.vertex_stiffness[i]));
  }
  // The parameters of the chosen variant (the others' are ignored, so a session may carry them).
  // Per-vertex values are checked here, where the indices are still the caller's.
  if (settings.energy == EnergyVariant::r_ring && !settings.vertex_ring_radius.empty()) {
    if (static_cast<int>(settings.vertex_ring_radius.size()) != rest.num_vertices())
      throw InvalidInputError("vertex_ring_radius has " + std::to_string(settings.vertex_ring_radius.size()) +
                              " values for " + std::to_string(rest.num_vertices()) + " vertices");
    for (std::size_t v = 0; v < settings.vertex_ring_radius.size(); ++v)
      if (settings.vertex_ring_radius[v] < 1 || settings.vertex_ring_radius[v] > kMaxRingRadius)
        throw InvalidInputError("vertex_ring_radius[" + std::to_string(v) + "] must be in [1, " +
                                std::to_string(kMaxRingRadius) + "], got " +
                                std::to_string(settings.vertex_ring_radius[v]));
  }
  if (settings.energy == EnergyVariant::sr_arap && !(settings.sr_alpha >= 0.0 && settings.sr_alpha <= kMaxSrAlpha))
    throw InvalidInputError("sr_alpha must be in [0, " + number_text(kMaxSrAlpha) + "], got " +
                            exact_number_text(settings.sr_alpha));
  if (settings.energy == EnergyVariant::material &&
      !(settings.material_lambda > 0.0 && settings.material_lambda <= kMaxMaterialLambda))
    throw InvalidInputError("material_lambda must be in (0, " + number_text(kMaxMaterialLambda) + "], got " +
                            exact_number_text(settings.material_lambda));

  auto pre = std::make_shared<SharedPrecompute>(rest, std::move(settings));
  SharedPrecompute* to_build = pre.get();
  impl_ = std::make_unique<Impl>(std::move(pre), to_build, &rest);
}

ArapSolver::ArapSolver(std::shared_ptr<const SharedPrecompute> precompute) {
  if (!precompute) throw InvalidInputError("no precompute given");
  impl_ = std::make_unique<Impl>(std::move(precompute), nullptr, nullptr);
  // Nothing was computed for this solver: its precompute figures are those of none.
  PrecomputeReport& report = impl_->report;
  report.reorder_seconds = report.weights_seconds = report.matrix_seconds = report.analysis_seconds = 0.0;
}

std::shared_ptr<const ArapSolver::SharedPrecompute> ArapSolver::shared_precompute() const { return impl_->shared; }

ArapSolver::~ArapSolver() = default;
ArapSolver::ArapSolver(ArapSolver&&) noexcept = default;
ArapSolver& ArapSolver::operator=(ArapSolver&&) noexcept = default;

void ArapSolver::set_constrained_vertices(const std::vector<int>& indices) {
  Impl& s = *impl_;
  const int n = s.mesh.num_vertices();
  std::vector<char> is_constrained(static_cast<std::size_t>(n), 0);  // by internal index
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const int v = indices[k];
    if (v < 0 || v >= n)
      throw InvalidInputError("constrained vertex " + std::to_string(v) + " (entry " + std::to_string(k) +
                              ") is outside [0, " + std::to_string(n) + ")");
    const int internal = s.shared->to_internal(v);
    if (is_constrained[static_cast<std::size_t>(internal)])
      throw InvalidInputError("vertex " + std::to_string(v) + " is constrained twice");
    is_constrained[static_cast<std::size_t>(internal)] = 1;
  }
  s.factorized = false;
  s.constrained = indices;
  s.constrained_internal.resize(indices.size());
  for (std::size_t k = 0; k < indices.size(); ++k) s.constrained_internal[k] = s.shared->to_internal(indices[k]);

  // A component without a constrained vertex would make the system singular: hold it rigid.
  std::vector<char> component_anchored(static_cast<std::size_t>(s.num_components), 0);
  for (int v : s.constrained_internal) component_anchored[static_cast<std::size_t>(s.component[static_cast<std::size_t>(v)])] = 1;
  s.held.assign(static_cast<std::size_t>(n), 0);
  s.free_of_vertex.assign(static_cast<std::size_t>(n), -1);
  s.vertex_of_free.clear();
  int held_count = 0;
  for (int v = 0; v < n; ++v) {
    if (is_constrained[static_cast<std::size_t>(v)]) continue;
    if (!component_anchored[static_cast<std::size_t>(s.component[static_cast<std::size_t>(v)])]) {
      s.held[static_cast<std::size_t>(v)] = 1;
      ++held_count;
      continue;
    }
    s.free_of_vertex[static_cast<std::size_t>(v)] = static_cast<int>(s.vertex_of_free.size());
    s.vertex_of_free.push_back(v);
  }
  int unanchored = 0;
  for (char anchored : component_anchored) unanchored += anchored ? 0 : 1;
  std::vector<char> component_moves(static_cast<std::size_t>(s.num_components), 0);
  for (const int v : s.vertex_of_free) component_moves[static_cast<std::size_t>(s.component[static_cast<std::size_t>(v)])] = 1;
  s.moving_components.clear();
  for (std::size_t c = 0; c < component_moves.size(); ++c)
    if (component_moves[c]) s.moving_components.push_back(static_cast<int>(c));
  s.report.unconstrained_components = unanchored;
  s.report.held_vertices = held_count;
  s.report.free_vertices = static_cast<int>(s.vertex_of_free.size());

  auto start = Clock::now();
  const int n_free = static_cast<int>(s.vertex_of_free.size());
  // Split L's free rows into free and fixed columns. L is symmetric with sorted columns and the
  // free renumbering is monotone, so both parts come out sorted in one pass (no triplet sort):
  // column v of L restricted to free rows is column free(v) of L_ff, and restricted to fixed
  // rows it is row free(v) of L_free_fixed.
  Eigen::SparseMatrix<double> L_ff(n_free, n_free);
  L_ff.reserve(s.L.nonZeros());
  s.L_free_fixed.resize(n_free, n);
  s.L_free_fixed.reserve(s.L.nonZeros() / 4 + 1);
  for (int r = 0; r < n_free; ++r) {
    const int v = s.vertex_of_free[static_cast<std::size_t>(r)];
    L_ff.startVec(r);
    s.L_free_fixed.startVec(r);
    for (Eigen::SparseMatrix<double>::InnerIterator it(s.L, v); it; ++it) {
      const int row_free = s.free_of_vertex[static_cast<std::size_t>(it.row())];
      if (row_free >= 0)
        L_ff.insertBack(row_free, r) = it.value();
      else
        s.L_free_fixed.insertBack(r, static_cast<int>(it.row())) = it.value();
    }
  }
  L_ff.finalize();
  s.L_free_fixed.finalize();
  s.report.matrix_seconds += seconds_since(start);

  start = Clock::now();
  s.cholesky.factorize(L_ff, s.mesh_analysis.restricted(s.free_of_vertex), &s.pool);
  s.report.factor_seconds = seconds_since(start);
  s.report.factor_nonzeros = s.cholesky.factor_nonzeros();
  s.report.factor_bytes = s.cholesky.factor_bytes();
  s.report.factorization = s.cholesky.method();
  const std::vector<int>& position = s.cholesky.solve_position();
  s.vertex_of_solve_row.assign(static_cast<std::size_t>(n_free), -1);
  for (int r = 0; r < n_free; ++r)
    s.vertex_of_solve_row[static_cast<std::size_t>(position[static_cast<std::size_t>(r)])] =
        s.vertex_of_free[static_cast<std::size_t>(r)];
  s.factorized = true;
}

Eigen::MatrixXd ArapSolver::constrained_response(const Eigen::MatrixXd& values) {
  Impl& s = *impl_;
  if (!s.factorized) throw InvalidInputError("constrained_response called before set_constrained_vertices");
  if (values.rows() != static_cast<Eigen::Index>(s.constrained.size()))
    throw InvalidInputError("expected " + std::to_string(s.constrained.size()) + " rows of constraint values, got " +
                            std::to_string(values.rows()));
  if (!values.allFinite()) throw InvalidInputError("constraint values must be finite");
  const Eigen::Index n = s.mesh.num_vertices(), m = values.cols();
  const auto n_free = static_cast<Eigen::Index>(s.vertex_of_free.size());
  std::vector<int> value_row(static_cast<std::size_t>(n), -1);  // internal vertex → row of `values`
  for (std::size_t k = 0; k < s.constrained_internal.size(); ++k)
    value_row[static_cast<std::size_t>(s.constrained_internal[k])] = static_cast<int>(k);

  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, m);
  for (std::size_t k = 0; k < s.constrained.size(); ++k) G.row(s.constrained[k]) = values.row(static_cast<Eigen::Index>(k));
  if (n_free == 0) return G;  // everything constrained or held: nothing responds
  Eigen::MatrixX3d B(n_free, 3);
  for (Eigen::Index c0 = 0; c0 < m; c0 += 3) {  // the solves take three columns at a time
    const Eigen::Index width = std::min<Eigen::Index>(3, m - c0);
    B.setZero();
    for (Eigen::Index r = 0; r < n_free; ++r)
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(s.L_free_fixed, r); it; ++it) {
        const int k = value_row[static_cast<std::size_t>(it.col())];
        if (k >= 0) B.row(r).head(width) -= it.value() * values.row(k).segment(c0, width);
      }
    s.cholesky.solve_in_place(B, &s.pool);
    for (Eigen::Index r = 0; r < n_free; ++r)
      G.row(s.order.external_of[static_cast<std::size_t>(s.vertex_of_free[static_cast<std::size_t>(r)])]).segment(c0, width) =
          B.row(r).head(width);
  }
  return G;
}

SolveResult ArapSolver::solve(const Eigen::MatrixX3d& targets, const Eigen::MatrixX3d* initial_guess,
                              const SolveOptions& options) {
  Impl& s = *impl_;
  if (!s.factorized) throw InvalidInputError("solve called before set_constrained_vertices");
  const int n = s.mesh.num_vertices();
  if (targets.rows() != static_cast<Eigen::Index>(s.constrained.size()))
    throw InvalidInputError("expected " + std::to_string(s.constrained.size()) + " target rows, got " +
                            std::to_string(targets.rows()));
  for (Eigen::Index k = 0; k < targets.rows(); ++k)
    if (!targets.row(k).allFinite())
      throw InvalidInputError("target for vertex " + std::to_string(s.constrained[static_cast<std::size_t>(k)]) +
                              " is not finite");
  if (initial_guess && (initial_guess->rows() != n || !initial_guess->allFinite()))
    throw InvalidInputError("initial guess must be a finite " + std::to_string(n) + "×3 matrix");
  if (options.max_iterations < 0) throw InvalidInputError("max_iterations must be >= 0");
  if (!(options.relative_tolerance >= 0.0) || !std::isfinite(options.relative_tolerance))
    throw InvalidInputError("relative_tolerance must be a finite number >= 0");
  if (options.anderson_history < 0 || options.anderson_history > kMaxAndersonHistory)
    throw InvalidInputError("anderson_history must be in [0, " + std::to_string(kMaxAndersonHistory) + "], got " +
                            std::to_string(options.anderson_history));

  RowPositions X = initial_guess ? rows_to_internal<RowPositions>(*initial_guess, s.order) : RowPositions(s.mesh.V);
  for (std::size_t k = 0; k < s.constrained_internal.size(); ++k)
    X.row(s.constrained_internal[k]) = targets.row(static_cast<Eigen::Index>(k));
  // Targets that one rigid motion per piece puts on its constrained vertices' rest positions
  // (all held at rest, or each piece moved as one): those motions are the minimum, E = 0, taken
  // at once. The iteration would only approach it (from a posed start for ever: a relative test
  // does not end a solve whose energy goes to zero; anchors alone had run to the cap). Each
  // piece with free vertices has its own constraints decide its motion (others, on pieces it is
  // not joined to, have no bearing on it); held pieces and lone vertices stay where they are,
  // as the iteration leaves them.
  const bool rigid = [&] {
    if (s.moving_components.empty()) return false;
    std::vector<int> slot(static_cast<std::size_t>(s.num_components), -1);
    for (std::size_t m = 0; m < s.moving_components.size(); ++m)
      slot[static_cast<std::size_t>(s.moving_components[m])] = static_cast<int>(m);
    std::vector<std::vector<int>> own(s.moving_components.size());
    std::vector<std::vector<Eigen::Index>> rows(s.moving_components.size());
    for (std::size_t k = 0; k < s.constrained_internal.size(); ++k) {
      const int m = slot[static_cast<std::size_t>(s.component[static_cast<std::size_t>(s.constrained_internal[k])])];
      if (m < 0) continue;
      own[static_cast<std::size_t>(m)].push_back(s.constrained_internal[k]);
      rows[static_cast<std::size_t>(m)].push_back(static_cast<Eigen::Index>(k));
    }
    std::vector<RigidTransform3d> motion;
    for (std::size_t m = 0; m < own.size(); ++m) {
      const auto fit = rigid_motion_of_targets(s.mesh.V, own[m], targets(rows[m], Eigen::all));
      if (!fit) return false;
      motion.push_back(*fit);
    }
    for (const int v : s.vertex_of_free) {
      const RigidTransform3d& t =
          motion[static_cast<std::size_t>(slot[static_cast<std::size_t>(s.component[static_cast<std::size_t>(v)])])];
      X.row(v) = (t.rotation * s.mesh.V.row(v).transpose() + t.translation).transpose();
    }
    return true;
  }();

  // The plain variants' iterates go straight into the local step's position pairs, not into
  // X (one pass over the positions fewer per iteration); X's free rows are then brought up to
  // date only where X is read.
  const bool iterates_in_pairs = !s.stateful();
  bool x_behind_pairs = false;
  s.positions_loaded = false;
  auto bring_x_up_to_date = [&] {
    if (!x_behind_pairs) return;
    s.pool.run_rows(s.vertex_of_solve_row.size(), [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t k = begin; k < end; ++k) {
        const int v = s.vertex_of_solve_row[k];
        const Row4& p = s.position_pairs[static_cast<std::size_t>(v)].deformed;
        for (int c = 0; c < 3; ++c) X(v, c) = p[c];
      }
    });
    x_behind_pairs = false;
  };
  SolveResult result;
  auto publish = [&](SolveStatus status, double energy) {
    bring_x_up_to_date();
    s.positions_loaded = false;
    result.status = status;
    result.energy = energy;
    result.positions = rows_to_external<Eigen::MatrixX3d>(X, s.order);
    return result;
  };

  // Constant part of the right-hand side: what the fixed (constrained and held) vertices pull.
  // L_free_fixed's columns are fixed vertices only, so it reads their rows of X directly.
  Eigen::MatrixX3d fixed_term(s.L_free_fixed.rows(), 3);
  for (Eigen::Index r = 0; r < s.L_free_fixed.outerSize(); ++r) {
    Eigen::RowVector3d pull = Eigen::RowVector3d::Zero();
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(s.L_free_fixed, r); it; ++it)
      pull -= it.value() * X.row(it.col());
    fixed_term.row(r) = pull;
  }

  auto start = Clock::now();
  // A caller's guess continues from the variant's state (live editing solves again and again
  // from the last pose); the rest-based guess starts it afresh, so equal calls give equal results.
  // The energy of the pose the next global step starts from; unknown (NaN) when that step
  // takes the last solve's rotations as they are.
  const bool rotations_from_last_solve = !rigid && options.continue_rotations && initial_guess && options.max_iterations > 0 &&
                                         !s.vertex_of_free.empty() &&
                                         s.rotations.size() == static_cast<std::size_t>(s.cells.num_cells());
  double energy = std::numeric_limits<double>::quiet_NaN();
  if (!rotations_from_last_solve) {
    // The rigid pose's state is built afresh: SR-ARAP's sweep from a previous solve's
    // rotations would leave them pulled toward stale neighbours, above zero energy.
    energy = s.local_step(X, s.rotations, s.bases, nullptr,
                          initial_guess && !rigid ? Impl::Start::warm : Impl::Start::fresh);
    result.local_seconds += seconds_since(start);
  }
  result.initial_energy = energy;
  if (s.vertex_of_free.empty()) return publish(SolveStatus::no_free_vertices, energy);
  if (!rotations_from_last_solve && !std::isfinite(energy))
    throw SolverError("the starting pose's energy is not finite: the targets are too far from the mesh to square "
                      "their distances in double precision");

  // Zero, as far as the energy's arithmetic can tell: rounding leaves ~1e-16 of the rest
  // energies' sum in a pose that is rigid (7e-17 on the armadillo, bunny and cactus at rest),
  // and iterating on that noise never passes a relative test (200 iterations at E = 5e-16).
  // 1e-14 of it is a relative strain of ~1e-7: nothing left to see.
  const double zero_energy = 1e-14 * std::max(s.energy_scale, 1e-300);
  const auto n_free = static_cast<Eigen::Index>(s.vertex_of_free.size());
  if (iterates_in_pairs) {  // the pairs hold the whole of X from here on
    if (rotations_from_last_solve) s.load_positions(X, s.position_pairs);  // else the local step above did
    s.positions_loaded = true;
  }
  // The iterate's free rows from the global step's rows (solve order), or from Anderson's
  // iterates, which keep the same order with x, y, z packed: into the position pairs or X.
  auto scatter = [&](auto value) {
    s.pool.run_rows(static_cast<std::size_t>(n_free), [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t k = begin; k < end; ++k) {
        const int v = s.vertex_of_solve_row[k];
        if (iterates_in_pairs)
          s.position_pairs[static_cast<std::size_t>(v)].deformed = Row4{value(k, 0), value(k, 1), value(k, 2), 0.0};
        else
          for (int c = 0; c < 3; ++c) X(v, c) = value(k, c);
      }
    });
    x_behind_pairs = iterates_in_pairs;
  };
  auto scatter_rows = [&](const Row4* rows) { scatter([rows](std::size_t k, int c) { return rows[k][c]; }); };
  auto scatter_packed = [&](const double* packed) {
    scatter([packed](std::size_t k, int c) { return packed[3 * k + static_cast<std::size_t>(c)]; });
  };
  std::optional<AndersonAccelerator> anderson;
  Eigen::VectorXd x_free, g_free, accelerated;
  if (options.anderson_history > 0 && anderson_applies_to(s.settings.energy)) {
    anderson.emplace(options.anderson_history, 3 * n_free);
    x_free.resize(3 * n_free);
    g_free.resize(3 * n_free);
    for (Eigen::Index k = 0; k < n_free; ++k)
      for (int c = 0; c < 3; ++c) x_free[3 * k + c] = X(s.vertex_of_solve_row[static_cast<std::size_t>(k)], c);
  }

  // Stateful variants: the state the plain step continues from if an Anderson step is rejected.
  std::vector<Eigen::Matrix3d> saved_rotations, saved_bases;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (energy <= zero_energy) return publish(SolveStatus::converged, energy);
    if (options.cancel && options.cancel->load(std::memory_order_relaxed))
      return publish(SolveStatus::cancelled, energy);

    IterationReport it;
    it.iteration = iteration;
    start = Clock::now();
    s.assemble_rhs(s.rotations, fixed_term);
    it.rhs_seconds = seconds_since(start);

    start = Clock::now();
    // solve_rows = G(x): the plain local/global step's result
    s.cholesky.solve_in_solve_order(s.solve_rows.data(), &s.pool);
    it.solve_seconds = seconds_since(start);
    const Row4* plain_step = s.solve_rows.data();
    if (iteration == 1 && options.on_first_global_step) {
      scatter_rows(plain_step);  // harmless early: the free rows are scattered again before any read
      bring_x_up_to_date();
      options.on_first_global_step(rows_to_external<Eigen::MatrixX3d>(X, s.order));
    }

    const double previous = energy;
    if (anderson) {
      start = Clock::now();
      s.pool.run_rows(static_cast<std::size_t>(n_free), [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t k = begin; k < end; ++k)
          for (int c = 0; c < 3; ++c) g_free[static_cast<Eigen::Index>(3 * k) + c] = plain_step[k][c];
      });
      it.accelerated = anderson->step(x_free, g_free, accelerated, &s.pool);
      const bool keep_state = it.accelerated && s.stateful();
      if (keep_state) {
        saved_rotations = s.rotations;
        saved_bases = s.bases;
      }
      it.anderson_seconds = seconds_since(start);
      start = Clock::now();  // the local step's time includes the scatter, as without Anderson
      scatter_packed(accelerated.data());
      energy = s.local_step(X, s.rotations, s.bases, nullptr, Impl::Start::warm);
      it.local_seconds = seconds_since(start);
      if (it.accelerated && !(energy < previous)) {
        // Safeguard: the accelerated pose did not lower the energy; take the plain step,
        // which never raises it, and start the history afresh.
        start = Clock::now();
        it.accelerated = false;
        anderson->reset();
        accelerated = anderson->newest_image();  // g_free went into the history
        if (keep_state) {  // the plain step's guarantee holds from the state it was built on
          s.rotations.swap(saved_rotations);
          s.bases.swap(saved_bases);
        }
        it.anderson_seconds += seconds_since(start);
        start = Clock::now();
        scatter_packed(accelerated.data());
        energy = s.local_step(X, s.rotations, s.bases, nullptr, Impl::Start::warm);
        it.local_seconds += seconds_since(start);
      }
      x_free.swap(accelerated);
    } else {
      start = Clock::now();
      scatter_rows(plain_step);
      energy = s.local_step(X, s.rotations, s.bases, nullptr, Impl::Start::warm);
      it.local_seconds = seconds_since(start);
    }
    it.energy = energy;

    result.iterations = iteration;
    result.local_seconds += it.local_seconds;
    result.anderson_seconds += it.anderson_seconds;
    result.rhs_seconds += it.rhs_seconds;
    result.solve_seconds += it.solve_seconds;
    result.history.push_back(it);
    if (options.on_iteration) {
      const IteratePositions current([&] {
        bring_x_up_to_date();
        return rows_to_external<Eigen::MatrixX3d>(X, s.order);
      });
      if (!options.on_iteration(it, current)) return publish(SolveStatus::cancelled, energy);
    }
    if (!std::isfinite(energy))  // targets so far away that the squared edge lengths overflow
      throw SolverError("the solve's energy is no longer finite after iteration " + std::to_string(iteration) +
                        ": the targets are too far from the mesh to square their distances in double precision");
    // |ΔE|: with the raw weights the plain step can raise the energy, and a rise is not
    // convergence (with the clamped ones the energy only falls, up to rounding).
    if (std::abs(previous - energy) <= options.relative_tolerance * previous) {  // false while `previous` is NaN
      if (!it.accelerated) return publish(SolveStatus::converged, energy);
      // An accelerated step that barely lowers E can be the extrapolation stalling far from
      // the minimum, not convergence: only a plain step's small decrease (the paper's test)
      // ends the solve, so the next step is plain (the history restarts).
      anderson->reset();
    }
  }
  return publish(energy <= zero_energy ? SolveStatus::converged : SolveStatus::iteration_cap, energy);
}

namespace {
void check_positions(const Eigen::MatrixX3d& positions, int n, const char* what) {
  if (positions.rows() != n || !positions.allFinite())
    throw InvalidInputError(std::string(what) + ": positions must be a finite " + std::to_string(n) + "×3 matrix, got " +
                            std::to_string(positions.rows()) + " rows");
}
}  // namespace

double ArapSolver::zero_energy() const { return 1e-14 * std::max(impl_->energy_scale, 1e-300); }

double ArapSolver::energy(const Eigen::MatrixX3d& positions) const {
  check_positions(positions, impl_->mesh.num_vertices(), "energy");
  std::vector<Eigen::Matrix3d> R, basis;
  return impl_->local_step(rows_to_internal<RowPositions>(positions, impl_->order), R, basis, nullptr,
                           Impl::Start::relax);
}

// Every variant has one cell per vertex, cell c at vertex c, so per-cell values come back to
// the caller's order as per-vertex ones do.
Eigen::VectorXd ArapSolver::cell_energies(const Eigen::MatrixX3d& positions) const {
  check_positions(positions, impl_->mesh.num_vertices(), "cell_energies");
  std::vector<Eigen::Matrix3d> R, basis;
  std::vector<double> per_cell(static_cast<std::size_t>(impl_->cells.num_cells()), 0.0);
  impl_->local_step(rows_to_internal<RowPositions>(positions, impl_->order), R, basis, &per_cell, Impl::Start::relax);
  Eigen::VectorXd external(static_cast<Eigen::Index>(per_cell.size()));
  for (std::size_t c = 0; c < per_cell.size(); ++c) external[impl_->order.external_of[c]] = per_cell[c];
  return external;
}

Eigen::VectorXd ArapSolver::vertex_distortion(const Eigen::MatrixX3d& positions) const {
  Eigen::VectorXd e = cell_energies(positions);
  const std::vector<double>& rest = impl_->cells.rest_energy;
  for (std::size_t c = 0; c < rest.size(); ++c) {
    const double r = rest[c];
    double& value = e[impl_->order.external_of[c]];
    value = r > 0.0 ? value / r : 0.0;
  }
  return e;
}

const PrecomputeReport& ArapSolver::report() const { return impl_->report; }
const SolverSettings& ArapSolver::settings() const { return impl_->settings; }
const std::vector<int>& ArapSolver::constrained_vertices() const { return impl_->constrained; }
const Eigen::MatrixX3d& ArapSolver::rest_positions() const { return impl_->shared->rest_external; }

SolveResult deform(const Mesh& mesh, const Constraints& constraints, const SolverSettings& settings,
                   const SolveOptions& options, PrecomputeReport* report, const Eigen::MatrixX3d* initial_guess) {
  ArapSolver solver(mesh, settings);
  solver.set_constrained_vertices(constraints.indices);
  SolveResult result = solver.solve(constraints.targets, initial_guess, options);
  if (report) *report = solver.report();
  return result;
}

}  // namespace arapedit
