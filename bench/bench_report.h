#pragma once
// Scores both peers' runs on a scenario with the same functions, estimates arapedit's limit
// (issue 7: 2 × factor bytes / bandwidth + the local step's floor), and prints the side-by-side
// table and the JSON record.
// Thread-safety: reentrant.
#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "bench/bench_scenario.h"
#include "bench/machine_facts.h"
#include "bench/peer_run.h"

namespace arapedit::bench {

/// One peer's derived figures (all from its PeerRun plus the common energy function).
struct PeerScore {
  double energy = 0.0;               ///< common energy function (ArapSolver::energy), final pose
  double energy_cgal_weights = 0.0;  ///< peer::cgal_energy (CGAL's weights), final pose
  double max_edge_strain = 0.0;
  double per_iteration_seconds = 0.0;  ///< warm; arapedit: local + Anderson + RHS + solve; CGAL: deform(1)
  /// arapedit: the same without Anderson's extrapolation (the local + RHS + solve).
  double per_iteration_without_anderson_seconds = 0.0;
  double per_iteration_wall_seconds = 0.0;  ///< warm wall time per iteration (all included)
  double local_seconds = 0.0, anderson_seconds = 0.0, rhs_seconds = 0.0, solve_seconds = 0.0;  ///< arapedit, warm medians
  int iterations_to_tolerance = -1;  ///< -1: not within the run
  double time_to_tolerance = 0.0;    ///< or the whole run's time when not reached
  int iterations_to_best = -1;       ///< to within 0.1% of the best energy of both peers
  double time_to_best = 0.0;
};

/// arapedit's distance from the memory-bandwidth limit.
struct LimitEstimate {
  long long factor_nonzeros = 0;
  double factor_bytes = 0.0;          ///< one triangular solve's stream
  std::string factor_bytes_source;    ///< how factor_bytes was obtained
  double bandwidth = 0.0;             ///< bytes/s used: the faster of the two below
  double bandwidth_at_start = 0.0;    ///< STREAM copy on all cores at the run's start
  double bandwidth_beside = 0.0;      ///< the same, measured beside this scenario's run
  double solve_floor_seconds = 0.0;   ///< 2 × factor_bytes / bandwidth
  double local_bytes = 0.0;           ///< minimal local-step stream (see bench_report.cpp)
  double local_floor_seconds = 0.0;   ///< measured read pass over local_bytes
  double limit_seconds = 0.0;
  double multiple = 0.0;              ///< arapedit per-iteration / limit
  double multiple_without_anderson = 0.0;  ///< the same without Anderson's extrapolation
  /// The same multiple with a simplicial factor's stream (nnz × 12 B) in place of the solver's
  /// storage: the figure benchmark runs before 2026-12-23 22:29 UTC printed as the multiple.
  double simplicial_multiple = 0.0;
};

struct ScenarioResult {
  std::string name, description;
  int num_vertices = 0, num_faces = 0, num_fixed = 0, num_handles = 0;
  double tolerance = 1e-4;
  std::string energy;                 ///< arapedit's variant name
  std::string cgal_energy;            ///< CGAL's tag
  peer::PeerEnergy cgal_variant = peer::PeerEnergy::original_arap;
  int cgal_cap = 0;
  PeerRun arapedit;
  std::optional<PeerRun> cgal;        ///< empty with --no-peer
  PeerScore arapedit_score, cgal_score;
  double best_energy = 0.0;           ///< min of both peers' final energies (common function)
  std::optional<LimitEstimate> limit;
  double load_before = -1.0, load_after = -1.0;  ///< 1-minute load averages around the runs
};

/// Computes the scores (needs the scenario's mesh and the common energy function) and the
/// limit estimate (bandwidth: bytes/s for the factor stream; threads: for the local floor).
void score_scenario(ScenarioResult& result, const BenchScenario& scenario, const ArapSolver& judge,
                    double bandwidth, int local_threads, bool measure_floor);

void print_machine(std::FILE* out, const MachineFacts& facts, const Bandwidth& one,
                   const Bandwidth& all);
void print_scenario(std::FILE* out, const ScenarioResult& result);

nlohmann::json machine_json(const MachineFacts& facts, const Bandwidth& one, const Bandwidth& all);
nlohmann::json scenario_json(const ScenarioResult& result);

}  // namespace arapedit::bench
