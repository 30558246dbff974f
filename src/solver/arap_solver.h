#pragma once
// The ARAP solver (Sorkine & Alexa 2007) with its precompute/solve split: the system matrix on
// the free vertices is factorized once per constrained set and every solve only
// back-substitutes. No GL, no threads of its own beyond an optional fork-join pool for the
// local step (SolverSettings::threads). SolverSettings::energy picks the cells and the local
// step (src/solver/energies/: spokes, spokes-and-rims, r-ring cells; SR-ARAP's coupled
// rotations; the material energy's per-cell linear maps); the global step is shared.
//
// Thread-safety: an ArapSolver is not thread-safe; use one instance per thread. That holds for
// its const queries too (energy, cell_energies, vertex_distortion): they run on the solver's
// pool and SR-ARAP's scratch. Distinct instances share at most their read-only precompute (see
// SharedPrecompute).
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"
#include "solver/solver_settings.h"

namespace arapedit {

enum class SolveStatus {
  converged,       ///< relative energy change fell below the tolerance
  iteration_cap,   ///< max_iterations reached first
  cancelled,       ///< SolveOptions::cancel or on_iteration stopped it
  no_free_vertices ///< every vertex is constrained or held: positions are the targets
};
const char* to_string(SolveStatus status);

struct SolveResult {
  Eigen::MatrixX3d positions;  ///< #V×3
  SolveStatus status = SolveStatus::iteration_cap;
  int iterations = 0;
  /// Energy of `positions`; NaN only when a solve with SolveOptions::continue_rotations was
  /// cancelled before its first iteration (nothing evaluated it).
  double energy = 0.0;
  /// Energy of the initial guess (handles at their targets); NaN when not evaluated
  /// (SolveOptions::continue_rotations). Targets that are one rigid motion of their vertices'
  /// rest positions replace the guess by that motion of the mesh: then this is its energy, ~0.
  double initial_energy = 0.0;
  std::vector<IterationReport> history;
  double local_seconds = 0.0, anderson_seconds = 0.0, rhs_seconds = 0.0, solve_seconds = 0.0;
};

/// What the precompute found and how long it took.
struct PrecomputeReport {
  int num_vertices = 0;
  int num_edges = 0;
  int clamped_weights = 0;          ///< edges whose negative cotan weight was set to 0 (spokes-rims: triangle corners)
  int degenerate_triangles = 0;     ///< zero-area or needle triangles whose cotans were bounded
  int unreferenced_vertices = 0;    ///< in no triangle: they stay where they are
  int unconstrained_components = 0; ///< components without a constrained vertex: held rigid at rest
  int held_vertices = 0;            ///< vertices held in place for the two reasons above
  int free_vertices = 0;            ///< size of the factorized system
  long long factor_nonzeros = 0;
  long long factor_bytes = 0;       ///< what one triangular solve streams (values + row indices)
  double weights_seconds = 0.0, matrix_seconds = 0.0, factor_seconds = 0.0;
  /// Renumbering the vertices for locality (before the weights; see vertex_locality_order.h).
  double reorder_seconds = 0.0;
  /// The mesh's ordering and factor structure, once per mesh, beside the weights (second thread).
  double analysis_seconds = 0.0;
  std::string factorization;        ///< e.g. "supernodal LLT (AMD)"
  std::string energy;               ///< the variant's name, e.g. "spokes-rims"
  long long cell_edges = 0;         ///< edges summed over all cells (the local step's work)
};

class ArapSolver {
 public:
  /// What a solver computes from the mesh and its settings alone (weights, cells, the system
  /// matrix, the factorization's ordering and structure): immutable, shared between solvers.
  struct SharedPrecompute;

  /// Precomputes weights and cells for `rest`. No constrained set yet: call
  /// set_constrained_vertices before solve.
  /// \throw InvalidInputError for an invalid mesh (bad indices, non-finite positions) or settings.
  explicit ArapSolver(const Mesh& rest, SolverSettings settings = {});
  /// A solver on another's precompute (same mesh and settings), with no constrained set: its
  /// set_constrained_vertices only restricts the shared analysis and factorizes. The two may
  /// then run on different threads: they share only what neither writes.
  /// \throw InvalidInputError for a null precompute.
  explicit ArapSolver(std::shared_ptr<const SharedPrecompute> precompute);
  /// This solver's precompute, for further solvers of the same mesh and settings.
  [[nodiscard]] std::shared_ptr<const SharedPrecompute> shared_precompute() const;
  ~ArapSolver();
  ArapSolver(ArapSolver&&) noexcept;
  ArapSolver& operator=(ArapSolver&&) noexcept;
  ArapSolver(const ArapSolver&) = delete;
  ArapSolver& operator=(const ArapSolver&) = delete;

  /// Chooses the constrained vertices (distinct, in range; order defines the row order of
  /// `targets` in solve) and factorizes the reduced system.
  /// \throw InvalidInputError for duplicates or out-of-range indices; SolverError if the
  ///        factorization fails (e.g. raw weights making the matrix indefinite).
  void set_constrained_vertices(const std::vector<int>& indices);

  /// Runs local/global iterations. `targets` is K×3 (one row per constrained vertex).
  /// `initial_guess` (#V×3) warm-starts; when null, the rest pose with the constrained vertices
  /// moved to their targets is used (the paper's Algorithm 1). For sr-arap and material, whose
  /// per-cell maps carry state between iterations, a warm start also continues from the maps
  /// the last solve ended with; a null guess rebuilds them from the pose. Every variant's
  /// energy never increases from one iteration to the next.
  /// \throw InvalidInputError for a wrong target count or non-finite targets.
  SolveResult solve(const Eigen::MatrixX3d& targets, const Eigen::MatrixX3d* initial_guess,
                    const SolveOptions& options = {});

  /// How the global step answers a move of the constrained vertices. For K×m constraint
  /// values W it returns the #V×m matrix G whose constrained rows are W (row k on vertex
  /// constrained[k]), whose held rows are 0 and whose free rows solve L_ff·G_f = −L_fc·W. The
  /// global step is linear in the targets, so for unchanged rotations its result for targets
  /// t + W·D (D m×3) is its result for t plus G·D: a dragged handle's next pose without a
  /// solve (the live session's preview). Costs ⌈m/3⌉ back-substitutions.
  /// \throw InvalidInputError before set_constrained_vertices, for a row count other than K or
  ///        non-finite values.
  [[nodiscard]] Eigen::MatrixXd constrained_response(const Eigen::MatrixXd& values);

  /// The energy of `positions` (#V×3) with optimal rotations (what solve minimises). For
  /// sr-arap the coupled rotations are relaxed by sweeps until E stops decreasing (so this can
  /// be below SolveResult::energy, which is measured with the solver's current rotations); for
  /// material each cell's T is minimised by Newton from the best rotation and from the
  /// least-squares map, the lower kept (a local minimum: f is not convex in T, so this can
  /// differ from the solver's warm-started figure by a little either way).
  /// \throw InvalidInputError for a wrong row count or non-finite positions.
  [[nodiscard]] double energy(const Eigen::MatrixX3d& positions) const;
  /// Energies at or below this are zero to the solver (1e-14 × the cells' summed rest
  /// energies): a rigid motion of the rest pose, up to rounding.
  [[nodiscard]] double zero_energy() const;
  /// Per-vertex (per-cell: every variant has one cell per vertex) energy contributions; they
  /// sum to energy(positions). sr-arap gives each vertex half of each rotation-coupling term it
  /// is in. \throw as energy.
  [[nodiscard]] Eigen::VectorXd cell_energies(const Eigen::MatrixX3d& positions) const;
  /// The distortion view's per-vertex value: cell_energies divided by the cell's rest energy
  /// Σ w ‖rest edge‖² (dimensionless, comparable across the mesh; ≈ the squared relative
  /// stretch of the cell's edges). 0 for vertices with no cell edges. \throw as energy.
  [[nodiscard]] Eigen::VectorXd vertex_distortion(const Eigen::MatrixX3d& positions) const;

  [[nodiscard]] const PrecomputeReport& report() const;
  [[nodiscard]] const SolverSettings& settings() const;
  [[nodiscard]] const std::vector<int>& constrained_vertices() const;
  [[nodiscard]] const Eigen::MatrixX3d& rest_positions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Constrained vertices and where they go.
struct Constraints {
  std::vector<int> indices;   ///< distinct vertex indices
  Eigen::MatrixX3d targets;   ///< one row per index
};

/// One call: precompute, factorize, solve from the rest pose (or from `initial_guess`, #V×3).
SolveResult deform(const Mesh& mesh, const Constraints& constraints,
                   const SolverSettings& settings = {}, const SolveOptions& options = {},
                   PrecomputeReport* report = nullptr, const Eigen::MatrixX3d* initial_guess = nullptr);

}  // namespace arapedit
