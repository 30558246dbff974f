#pragma once
// `arapedit bench`: runs arapedit and the CGAL peer on each scenario in the same run, each in
// its own child process, and prints the side-by-side table (bench_report.h), the machine facts
// and the limit estimate; optionally writes everything as JSON.
// Thread-safety: call from one thread (it starts the peers as processes of their own).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/solver_settings.h"

namespace arapedit::bench {

struct BenchOptions {
  /// Standard scenarios to run ("armadillo", "armadillo4", "armadillo16"); ignored when
  /// mesh_path is set or smoke is true.
  std::vector<std::string> scenarios = {"armadillo"};
  std::filesystem::path mesh_path, constraints_path;  ///< a custom scenario (both or neither)
  /// Folder holding armadillo.obj; empty: $ARAPEDIT_MESHES, else the build's ../shared/meshes.
  std::filesystem::path meshes_dir;
  bool smoke = false;         ///< the generated bar, few iterations, small bandwidth arrays
  int max_iterations = 1000;  ///< arapedit's cap
  int cgal_iterations = 0;    ///< CGAL's cap; 0: the scenario's default, at most max_iterations
  double tolerance = 1e-4;    ///< on the relative energy change, for both peers
  bool run_peer = true;       ///< false: arapedit only (--no-peer)
  EnergyVariant energy = EnergyVariant::spokes;
  int threads = SolverSettings{}.threads;  ///< arapedit's threads
  int anderson_history = -1;  ///< -1: the solver's default
  int precompute_samples = 3; ///< cold processes timing each peer's precompute (median shown)
  std::filesystem::path json_path;  ///< empty: no JSON
};

/// Runs the benchmark, printing to `out`. Returns 0 when every peer ran, 1 when one failed
/// (its error is printed in the table). \throw InvalidInputError for bad options or
/// unreadable scenario files; IOError when the JSON cannot be written.
int run_bench(const BenchOptions& options, std::FILE* out);

/// The folder run_bench looks in for armadillo.obj when options.meshes_dir is empty.
std::filesystem::path default_meshes_dir();

}  // namespace arapedit::bench
