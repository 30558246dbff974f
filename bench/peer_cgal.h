#pragma once
// The CGAL peer: CGAL 5.5's Surface_mesh_deformation behind an interface of concrete Eigen
// types (no CGAL type leaks out of peer_cgal.cpp). The benchmark and the solver's agreement
// test run it on exactly the scenario arapedit solves.
//
// What CGAL does (read from /usr/include/CGAL/Surface_mesh_deformation.h, CGAL 5.5.1), so that
// comparisons are made knowingly:
//  - Weights. ORIGINAL_ARAP and SRE_ARAP use CGAL::Weights::Cotangent_weight (default, not its
//    "clamped cosine" variant): each half-edge gets ½·max(0, cot α) + ½·max(0, cot β), i.e.
//    every *angle's* cotangent is clamped at 0 before the two are summed (a degenerate angle,
//    |cross| = 0, contributes 0). This is a per-angle clamp, not "clamp the summed weight": for
//    cot α = 2, cot β = −0.5 CGAL uses 1.0 where a summed clamp gives 0.75. SPOKES_AND_RIMS by
//    default uses Single_cotangent_weight, the raw cotangent of the angle opposite the
//    half-edge, *unclamped*; this peer substitutes max(0, that cotangent) so that all three
//    variants minimise a clamped energy (the only deviation from CGAL's defaults).
//  - Linear solver. The default (and what this peer uses) is Eigen::SparseLU with
//    COLAMDOrdering on the ROI system in which constrained vertices keep identity rows; that
//    matrix is not symmetric, so a Cholesky/LDLᵀ solver cannot be substituted. The factorization
//    happens once in preprocess(); every iteration back-substitutes three right-hand sides one
//    after the other.
//  - Iteration order. deform() runs "global step, then local step" starting from identity
//    rotations: iteration 1 solves with R = I (the rest pose's rotations), unlike the paper's
//    Algorithm 1, which first fits rotations to the initial guess.
//  - Convergence. deform(iterations, tolerance) stops after iteration i (never after the first)
//    when |E_{i-1} − E_i| / E_i < tolerance, E being CGAL's own energy
//    Σ_i Σ_{j∈N(i)} w_ij ‖(q_i−q_j) − R_i (p_i−p_j)‖² with the rotations just fitted; tolerance 0
//    disables the check. CGAL does not report how many iterations it ran, so this peer calls
//    deform(1, 0) repeatedly (state — positions and rotations — persists between calls, so this
//    is the same sequence of iterates) and applies its own criterion:
//    |E_{k-1} − E_k| ≤ tolerance · E_{k-1}, with E_0 the energy of the initial guess.
//  - Region of interest. Every vertex in a connected component that holds a constrained vertex;
//    vertices in no triangle and components without a constrained vertex stay at rest (CGAL
//    would otherwise factorize a singular matrix).
//
// Thread-safety: CgalDeformer is not thread-safe (one instance per thread); the free functions
// are reentrant. CGAL runs single-threaded here.
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace arapedit::peer {

/// Which CGAL deformation algorithm runs (Deformation_algorithm_tag).
enum class PeerEnergy {
  original_arap,    ///< CGAL::ORIGINAL_ARAP: Sorkine & Alexa 2007 spokes energy
  spokes_and_rims,  ///< CGAL::SPOKES_AND_RIMS: Chao et al. 2010
  sr_arap,          ///< CGAL::SRE_ARAP: Levi & Gotsman 2014 smoothed rotations
};
/// "original_arap", "spokes_and_rims", "sr_arap".
const char* to_string(PeerEnergy energy);

/// An energy of a #V×3 pose (e.g. arapedit::ArapSolver::energy), used for convergence.
using PeerEnergyFunction = std::function<double(const Eigen::MatrixX3d&)>;

/// Called after each iteration with its 1-based number, its time and the #V×3 pose.
/// Returning false stops the run.
using PeerIterationCallback =
    std::function<bool(int iteration, double seconds, const Eigen::MatrixX3d& positions)>;

/// Extra knobs of cgal_deform.
struct PeerSolveOptions {
  /// The energy that decides convergence and fills PeerSolveResult::energies. Empty: cgal_energy
  /// (CGAL's weights and rotation fit). Its evaluation time is not counted in any timing.
  PeerEnergyFunction energy;
  PeerIterationCallback on_iteration;
  double sre_alpha = 0.02;        ///< SRE_ARAP rotation-smoothness weight (CGAL's default)
  bool record_energies = true;    ///< evaluate the energy every iteration even when tolerance ≤ 0
};

/// The outcome of cgal_deform. Times in seconds (steady clock).
struct PeerSolveResult {
  Eigen::MatrixX3d positions;          ///< #V×3 final pose; row i is vertex i
  int iterations = 0;                  ///< local/global iterations run
  bool converged = false;              ///< stopped by the tolerance (else the cap or the callback)
  double mesh_build_seconds = 0.0;     ///< V/F → CGAL::Surface_mesh (kept out of precompute)
  double precompute_seconds = 0.0;     ///< half-edge weights + ROI + Laplacian + SparseLU factor
  double per_iteration_seconds = 0.0;  ///< median of iterations 2..N (warm); iteration 1 if N = 1
  double iterate_seconds = 0.0;        ///< sum of all iteration times
  std::vector<double> iteration_seconds;  ///< one entry per iteration
  /// energies[0] is the initial guess (rest pose, handles at their targets), energies[k] the
  /// pose after iteration k. Empty when no energy was evaluated.
  std::vector<double> energies;
  int roi_vertices = 0;                ///< vertices CGAL solves for (incl. constrained ones)
  int held_vertices = 0;               ///< left at rest: isolated or in an unconstrained component
};

/// Stateful wrapper: build once, choose constraints (factorizes), set targets, iterate.
class CgalDeformer {
 public:
  /// Builds the CGAL::Surface_mesh with vertex i ↔ row i of V and the deformation object
  /// (which computes all half-edge weights).
  /// V: #V×3 finite positions; F: #F×3 indices in [0, #V).
  /// \throw InvalidInputError for non-finite positions, out-of-range or repeated face indices,
  ///        or a face CGAL::Surface_mesh rejects (non-manifold or inconsistently oriented).
  CgalDeformer(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, PeerEnergy energy,
               double sre_alpha = 0.02);
  ~CgalDeformer();
  CgalDeformer(const CgalDeformer&) = delete;
  CgalDeformer& operator=(const CgalDeformer&) = delete;

  /// Fixed vertices stay at rest; handles go to the targets of set_handle_targets. Inserts the
  /// ROI and control vertices and runs preprocess() (assembly and SparseLU factorization).
  /// Resets the pose and rotations to rest. Both lists together must be distinct and in range.
  /// \throw InvalidInputError for bad indices; SolverError if CGAL's factorization fails.
  void set_constrained_vertices(const std::vector<int>& fixed, const std::vector<int>& handles);

  /// handles.size()×3 finite targets, one row per handle in set_constrained_vertices order.
  /// \throw InvalidInputError for a wrong row count or non-finite values.
  void set_handle_targets(const Eigen::MatrixX3d& targets);

  /// Runs n iterations as one deform(n, 0) call; returns its wall time in seconds.
  /// \throw SolverError if the pose becomes non-finite.
  double iterate(int n = 1);

  /// The current pose (#V×3).
  void positions(Eigen::MatrixX3d& out) const;
  [[nodiscard]] Eigen::MatrixX3d positions() const;
  /// Rest pose with the handles at their targets: the initial guess of the first iteration.
  [[nodiscard]] Eigen::MatrixX3d initial_guess() const;

  /// CGAL-style energy of `positions` (see cgal_energy) on this deformer's mesh and weights.
  [[nodiscard]] double energy(const Eigen::MatrixX3d& positions) const;

  [[nodiscard]] double mesh_build_seconds() const;
  [[nodiscard]] double precompute_seconds() const;  ///< constructor's weights + last preprocess
  [[nodiscard]] int roi_vertices() const;
  [[nodiscard]] int held_vertices() const;
  [[nodiscard]] int num_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One call: build, constrain, set targets, iterate until |E_{k-1} − E_k| ≤ tolerance·E_{k-1}
/// (tolerance ≤ 0: exactly max_iterations) or max_iterations.
/// fixed: vertices held at rest; handles with handle_targets (handles.size()×3).
/// \throw InvalidInputError for bad input (see CgalDeformer); SolverError if CGAL fails.
PeerSolveResult cgal_deform(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                            const std::vector<int>& fixed, const std::vector<int>& handles,
                            const Eigen::MatrixX3d& handle_targets, PeerEnergy energy,
                            int max_iterations, double tolerance,
                            const PeerSolveOptions& options = {});

/// CGAL's global step timed apart from its local step, which deform() does not allow: the
/// ORIGINAL_ARAP system of Surface_mesh_deformation (constrained rows = identity, free rows =
/// clamped cotan Laplacian over the ROI) assembled with the same CGAL matrix and solver-traits
/// types, factorized, then three right-hand sides solved one after another as deform() does.
struct CgalGlobalStepTiming {
  int system_size = 0;          ///< ROI vertices (the matrix is system_size²)
  double factor_seconds = 0.0;  ///< SparseLU (COLAMD) factorization
  double solve_seconds = 0.0;   ///< three back-substitutions, best of `repeats`
};
/// V: #V×3, F: #F×3; constrained: distinct indices. \throw InvalidInputError as CgalDeformer;
/// SolverError if the factorization fails.
CgalGlobalStepTiming cgal_global_step_timing(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                             const std::vector<int>& constrained, int repeats = 3);

/// CGAL's energy, recomputed outside CGAL with CGAL's own weight functor and closest-rotation
/// traits (Surface_mesh_deformation's energy() is private): for original_arap and sr_arap
/// Σ_i Σ_{j∈N(i)} w_ij ‖(q_i−q_j) − R_i(p_i−p_j)‖², for spokes_and_rims the sum over each
/// vertex's incident triangles' edges; R_i is the best rotation for the pose (for sr_arap this
/// is the plain ARAP energy, without the smoothness term). rest, positions: #V×3; F: #F×3.
/// \throw InvalidInputError as CgalDeformer, or for mismatched sizes.
double cgal_energy(const Eigen::MatrixX3d& rest, const Eigen::MatrixX3i& F,
                   const Eigen::MatrixX3d& positions, PeerEnergy energy);

}  // namespace arapedit::peer
