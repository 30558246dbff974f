#pragma once
// The knobs of an ARAP solve, split into what changes the system matrix (SolverSettings:
// changing them means a new factorization) and what does not (SolveOptions).
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace arapedit {

/// How negative cotan weights (obtuse triangles) are treated.
/// clamped: w < 0 → 0, as CGAL does (default; keeps the energy non-negative).
/// raw: the paper's formula as is, as libigl does (can stretch edges far: see README).
enum class WeightPolicy { clamped, raw };

/// Which rigidity energy is minimised. All share the local/global machinery.
enum class EnergyVariant {
  spokes,       ///< Sorkine & Alexa 2007: cell = a vertex's one-ring spokes
  spokes_rims,  ///< Chao et al. 2010: cell = all edges of the incident triangles
  sr_arap,      ///< Levi & Gotsman 2014: spokes + smoothness of neighbouring rotations
  r_ring,       ///< Chen et al. 2017: cell = the r-ring neighbourhood
  material,     ///< cells take affine maps T with penalty λ‖TᵀT − I‖²
};

/// "spokes", "spokes-rims", "sr-arap", "r-ring", "material" (the CLI and session spelling).
std::string to_string(EnergyVariant variant);
/// \throw InvalidInputError listing the accepted names.
EnergyVariant energy_variant_from_string(const std::string& name);
std::string to_string(WeightPolicy policy);
WeightPolicy weight_policy_from_string(const std::string& name);

/// Largest r-ring radius (ring_radius, vertex_ring_radius, the estimate's maximum): a cell
/// grows with r², and beyond this a mistyped radius would make every cell most of the mesh.
inline constexpr int kMaxRingRadius = 32;
/// Largest material penalty λ: far beyond the λ at which the cells are rigid to the solver's
/// precision (1e8 matches ARAP), and below the scale at which λ‖TᵀT − I‖² swamps the cell's own
/// energy in double precision (from ~1e24 the solve ends at wrong poses, "converged").
inline constexpr double kMaxMaterialLambda = 1e12;
/// Largest SR-ARAP smoothness weight α: at 1e6 the rotations are already one rigid rotation to
/// within the solve's tolerance; far larger ones overflow the coupling terms.
inline constexpr double kMaxSrAlpha = 1e6;
/// Painted rigidity's range: a cell's weights are scaled by its vertex's stiffness. The editor's
/// brush paints 0.1 to 10; files may go further, but not so far that one cell's scale decides
/// the solve's notion of zero energy (at a ratio of 1e18 a solve stopped at once, "converged",
/// torn) or the factorization's pivots lose their precision.
inline constexpr double kMinVertexStiffness = 1e-6;
inline constexpr double kMaxVertexStiffness = 1e6;
/// Largest Anderson history: each entry keeps two vectors of 3 × #free doubles, and past a
/// few dozen the least-squares fit only adds noise.
inline constexpr int kMaxAndersonHistory = 50;

/// Whether a solve of `energy` uses SolveOptions::anderson_history. SR-ARAP's does not: its
/// rotations carry state between iterations (one coupled sweep each), and extrapolating the
/// positions alone raised the energy in nearly every step, so the safeguard rejected them and
/// paid a second local step each time: the same iterations for 1.6× the time on the cactus,
/// bunny and armadillo (e.g. 1,116 against 1,115 iterations, 14.8 against 9.1 s).
[[nodiscard]] constexpr bool anderson_applies_to(EnergyVariant energy) { return energy != EnergyVariant::sr_arap; }

/// Settings that determine the system matrix: changing any of them needs a new factorization.
struct SolverSettings {
  EnergyVariant energy = EnergyVariant::spokes;
  WeightPolicy weights = WeightPolicy::clamped;
  /// SR-ARAP rotation-smoothness weight α ≥ 0: vertex i's coupling to each neighbour is
  /// α·A/valence_i (A = total area), as CGAL's SRE_ARAP (energies/sr_arap_local_step.h).
  double sr_alpha = 0.02;
  /// r-ring cell radius r ≥ 1 (r_ring variant) where no per-vertex r: cell i holds the spokes
  /// of every vertex within r − 1 rings of i, so r = 1 is the spokes energy
  /// (energies/r_ring_cells.h). At most kMaxRingRadius, as every vertex_ring_radius.
  int ring_radius = 2;
  std::vector<int> vertex_ring_radius;  ///< optional per-vertex r in [1, kMaxRingRadius] (empty = ring_radius)
  /// Material variant penalty λ > 0 on ‖TᵀT − I‖², relative to each cell's rest energy
  /// (energies/material_local_step.h): large = ARAP, small = stretchy.
  double material_lambda = 10.0;
  /// Optional per-vertex cell scale k > 0 (empty = all 1): painted rigidity. Every variant
  /// multiplies cell i's energy (and SR-ARAP's coupling of i) by k_i.
  std::vector<double> vertex_stiffness;
  int threads = 2;               ///< worker threads for the local step and RHS (≥ 1)

  bool operator==(const SolverSettings&) const = default;
};

/// Per-iteration figures. Times in seconds.
struct IterationReport {
  int iteration = 0;         ///< 1-based count of global steps taken
  double energy = 0.0;       ///< energy of the pose after this iteration (rotations refitted)
  double local_seconds = 0.0;     ///< the local step (twice when an Anderson step is rejected)
  /// Anderson's extrapolation and the copies around it (0 without Anderson): part of the
  /// iteration's cost, timed apart so the local step's figure is the local step's.
  double anderson_seconds = 0.0;
  double rhs_seconds = 0.0;
  double solve_seconds = 0.0;
  bool accelerated = false;  ///< the Anderson step was accepted
};

/// The pose after an iteration for SolveOptions::on_iteration, in the caller's vertex order:
/// converted from the solver's own order on first use only (an O(#V) gather, skipped by
/// callbacks that watch the energy alone). Valid during the callback.
class IteratePositions {
 public:
  explicit IteratePositions(std::function<Eigen::MatrixX3d()> convert) : convert_(std::move(convert)) {}
  [[nodiscard]] const Eigen::MatrixX3d& get() const {
    if (!converted_) converted_ = convert_();
    return *converted_;
  }

 private:
  std::function<Eigen::MatrixX3d()> convert_;
  mutable std::optional<Eigen::MatrixX3d> converted_;
};

/// Options that change per solve and never need a new factorization.
struct SolveOptions {
  int max_iterations = 200;
  /// Stop when |E_prev − E| ≤ relative_tolerance × E_prev (or E is ~0 against the mesh scale).
  double relative_tolerance = 1e-4;
  /// Anderson acceleration of the local/global fixed point with an energy safeguard
  /// (history size, at most kMaxAndersonHistory; 0 = plain local/global iterations exactly as
  /// in the paper). Not used by sr-arap (anderson_applies_to): the same iterations, 1.6× the time.
  int anderson_history = 0;
  /// Checked between iterations; when it becomes true the solve returns status cancelled.
  const std::atomic<bool>* cancel = nullptr;
  /// Called after every iteration with the report and the current #V×3 positions.
  /// Returning false stops the solve (status cancelled).
  std::function<bool(const IterationReport&, const IteratePositions&)> on_iteration;
  /// Live dragging, where each solve continues from the last one's pose: the first global
  /// step uses the rotations the previous solve on this solver ended with instead of fitting
  /// them to the initial guess first, which saves one local step per solve. The result's
  /// initial_energy is then NaN (not evaluated). Ignored on a solver's first solve and when
  /// max_iterations is 0.
  bool continue_rotations = false;
  /// Called once, after the first iteration's global step, with its #V×3 pose: the new
  /// targets' first effect, one local step sooner than on_iteration sees it (with Anderson
  /// acceleration the first step is plain, so on_iteration's first pose is the same one).
  std::function<void(const Eigen::MatrixX3d&)> on_first_global_step;
};

}  // namespace arapedit
