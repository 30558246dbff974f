#pragma once
// One peer (arapedit's ArapSolver or CGAL's Surface_mesh_deformation) run on one scenario, each
// in a new process of its own (bench/child_process.h) so peak memory and page faults are per
// peer: the running program (/proc/self/exe) started again as `bench peer-process ROLE`, with
// the scenario sent through a pipe (bench/peer_input.h). So run_*_peer work only in a program
// that routes that command line to run_peer_process: the arapedit executable. The CGAL process asks the parent for
// the energy of every iterate — the parent holds the common energy function (an
// arapedit::ArapSolver used only for ArapSolver::energy) — so both peers are judged by the same
// function and the CGAL process's memory holds nothing but CGAL and its input.
// Thread-safety: call from one thread at a time.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "bench/bench_scenario.h"
#include "bench/peer_cgal.h"
#include "solver/arap_solver.h"

namespace arapedit::bench {

/// What one peer did on one scenario. Times in seconds.
struct PeerRun {
  std::string peer;          ///< "arapedit" or "CGAL"
  bool ok = false;
  std::string error;         ///< why the run failed (exception text, signal)

  double precompute_seconds = 0.0;  ///< arapedit: constructor + set_constrained_vertices;
                                    ///< CGAL: weights + ROI + assembly + SparseLU (preprocess);
                                    ///< the median of precompute_samples once the runner has them
  std::vector<double> precompute_samples;  ///< each cold process's precompute, the full run's first
  double mesh_build_seconds = 0.0;  ///< CGAL only: V/F → Surface_mesh, not in precompute
  double reorder_seconds = 0.0, weights_seconds = 0.0, matrix_seconds = 0.0, factor_seconds = 0.0;  ///< arapedit split
  double analysis_seconds = 0.0;  ///< arapedit's mesh analysis, on a second thread beside the weights

  /// energies[0]: initial guess; energies[k]: after iteration k. arapedit: the solver's own
  /// history; CGAL: the parent's common energy function on each iterate.
  std::vector<double> energies;
  std::vector<double> iteration_seconds;  ///< wall time of each iteration
  /// Process CPU time (all threads) of each iteration and of the precompute; CGAL's precompute
  /// CPU includes its Surface_mesh build.
  std::vector<double> iteration_cpu_seconds;
  double precompute_cpu_seconds = 0.0;
  std::vector<double> local_seconds, anderson_seconds, rhs_seconds, solve_seconds;  ///< arapedit, per iteration
  double back_to_back_seconds = 0.0;  ///< CGAL: per-iteration time of 3 uninterrupted iterations
  /// CGAL: its three back-substitutions timed apart (cgal_global_step_timing, after the run and
  /// not charged to its peak memory); 0 when not measured.
  double cgal_solve_seconds = 0.0;
  int iterations = 0;
  std::string status;                 ///< how the run ended
  Eigen::MatrixX3d positions;         ///< #V×3 final pose

  // arapedit's precompute report.
  long long factor_nonzeros = 0;
  long long factor_bytes = 0;    ///< PrecomputeReport::factor_bytes: what one triangular solve streams
  std::string factorization;
  int num_edges = 0, clamped_weights = 0, free_vertices = 0, threads = 1, anderson_history = 0;

  long long peak_bytes = 0;      ///< the peer process's peak RSS above its baseline
  long long baseline_bytes = 0;  ///< its RSS with the program and the decoded input loaded
  bool peak_reset = false;       ///< whether the kernel let the child reset VmHWM
};

struct PeerRunOptions {
  int max_iterations = 1000;
  double tolerance = 1e-4;
  SolverSettings settings;            ///< arapedit's (energy variant, weights, threads)
  int anderson_history = -1;          ///< -1: SolveOptions' default
  peer::PeerEnergy cgal_energy = peer::PeerEnergy::original_arap;
  int cgal_max_iterations = 1000;
  int cgal_back_to_back = 3;          ///< extra uninterrupted iterations timed after the run
  bool cgal_split = true;             ///< time CGAL's global step apart (for the split row)

  bool operator==(const PeerRunOptions&) const = default;
};

/// arapedit's solver, from the rest pose with the handles at their targets.
PeerRun run_arapedit_peer(const BenchScenario& scenario, const PeerRunOptions& options);

/// CGAL, stopped by |E_{k-1} − E_k| ≤ tolerance · E_{k-1} on `judge`'s energy (the same rule
/// and the same function that score arapedit) or at options.cgal_max_iterations.
PeerRun run_cgal_peer(const BenchScenario& scenario, const PeerRunOptions& options,
                      const ArapSolver& judge);

/// The started peer's side (`arapedit bench peer-process ROLE`, ROLE arapedit or CGAL, or
/// either with "-precompute" for its precompute alone): reads the scenario from the parent,
/// runs the peer, sends its figures. Returns the exit code.
/// \throw InvalidInputError for an unknown role.
int run_peer_process(const std::string& role);

/// One more sample of a peer's precompute ("arapedit" or "CGAL"), in a fresh process of its own
/// and timed as in its full run: a single cold run moves by a third between runs on a shared
/// machine, so the benchmark reports the median of several.
/// \throw SolverError when the run fails.
double precompute_sample(const std::string& peer_name, const BenchScenario& scenario, const PeerRunOptions& options);

/// The CGAL variant that minimises the same energy as arapedit's `variant`.
/// \throw InvalidInputError for variants CGAL does not implement.
peer::PeerEnergy cgal_energy_for(EnergyVariant variant);

}  // namespace arapedit::bench
