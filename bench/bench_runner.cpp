#include "bench/bench_runner.h"

#include "bench/bench_metrics.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>

#include <nlohmann/json.hpp>

#include "bench/bench_report.h"
#include "bench/bench_scenario.h"
#include "bench/machine_facts.h"
#include "bench/peer_run.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"

namespace arapedit::bench {
namespace {

void check_options(const BenchOptions& o) {
  if (o.mesh_path.empty() != o.constraints_path.empty()) {
    throw InvalidInputError("bench: --mesh and --constraints go together");
  }
  if (o.max_iterations < 1) throw InvalidInputError("bench: --iterations must be >= 1");
  if (o.cgal_iterations < 0) throw InvalidInputError("bench: --cgal-iterations must be >= 0");
  if (!(o.tolerance >= 0.0)) throw InvalidInputError("bench: --tolerance must be >= 0");
  if (o.threads < 1) throw InvalidInputError("bench: --threads must be >= 1");
  if (o.precompute_samples < 1) throw InvalidInputError("bench: --precompute-samples must be >= 1");
  for (const auto& name : o.scenarios) {
    const auto& known = standard_scenario_names();
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      throw InvalidInputError("bench: unknown scenario '" + name +
                              "' (expected armadillo, armadillo4, armadillo16 or all)");
    }
  }
}

}  // namespace

std::filesystem::path default_meshes_dir() {
  if (const char* env = std::getenv("ARAPEDIT_MESHES"); env && *env) return env;
  return ARAPEDIT_DEFAULT_MESHES_DIR;
}

int run_bench(const BenchOptions& options, std::FILE* out) {
  check_options(options);
  const std::filesystem::path meshes = options.meshes_dir.empty() ? default_meshes_dir() : options.meshes_dir;
  const peer::PeerEnergy cgal_variant = options.run_peer ? cgal_energy_for(options.energy)
                                                         : peer::PeerEnergy::original_arap;

  // A custom scenario's files are read first: a mistake in them is said at once, not after the
  // seconds the bandwidth takes.
  std::optional<BenchScenario> file_scenario;
  if (!options.smoke && !options.mesh_path.empty())
    file_scenario = make_file_scenario(options.mesh_path, options.constraints_path);

  const MachineFacts facts = gather_machine_facts();
  // Three arrays of 256 MiB, far beyond any cache (64 MiB ones still showed cache effects on
  // this machine); the smoke run only needs the code path exercised.
  const double array_bytes = options.smoke ? 8.0 * 1024 * 1024 : 256.0 * 1024 * 1024;
  const int repeats = options.smoke ? 2 : 5;
  const Bandwidth one = measure_bandwidth(array_bytes, 1, repeats);
  const Bandwidth all = measure_bandwidth(array_bytes, std::max(1, facts.cores), repeats);
  print_machine(out, facts, one, all);

  std::vector<std::string> names;
  if (options.smoke) names = {"smoke"};
  else if (!options.mesh_path.empty()) names = {"file"};
  else names = options.scenarios;

  nlohmann::json json{{"machine", machine_json(facts, one, all)}, {"scenarios", nlohmann::json::array()}};
  bool all_ok = true;
  for (const std::string& name : names) {
    BenchScenario scenario = name == "smoke" ? make_smoke_scenario()
                             : name == "file" ? std::move(*file_scenario)
                                              : make_standard_scenario(name, meshes);
    PeerRunOptions run_options;
    run_options.max_iterations = options.smoke ? std::min(options.max_iterations, 10) : options.max_iterations;
    run_options.tolerance = options.tolerance;
    run_options.settings.energy = options.energy;
    run_options.settings.threads = options.threads;
    run_options.anderson_history = options.anderson_history;
    run_options.cgal_energy = cgal_variant;
    run_options.cgal_max_iterations =
        options.cgal_iterations > 0 ? options.cgal_iterations
                                    : std::min(run_options.max_iterations, scenario.cgal_iteration_cap);

    ScenarioResult result;
    result.name = scenario.name;
    result.description = scenario.description;
    result.num_vertices = scenario.mesh.num_vertices();
    result.num_faces = scenario.mesh.num_faces();
    result.num_fixed = static_cast<int>(scenario.fixed.size());
    result.num_handles = static_cast<int>(scenario.handles.size());
    result.tolerance = options.tolerance;
    result.energy = to_string(options.energy);
    result.cgal_energy = peer::to_string(cgal_variant);
    result.cgal_variant = cgal_variant;
    result.cgal_cap = run_options.cgal_max_iterations;

    result.load_before = load_average();
    result.arapedit = run_arapedit_peer(scenario, run_options);
    // Memory bandwidth moves by a third between minutes on a shared machine: measured again
    // beside each scenario's run, the limit takes the faster of the two (the stricter limit).
    const Bandwidth beside = measure_bandwidth(array_bytes, std::max(1, facts.cores), repeats);
    const double bandwidth = std::max(all.copy, beside.copy);
    // The common energy function, judging CGAL's iterates in this process. One thread: the
    // parent does nothing else meanwhile.
    SolverSettings judge_settings = run_options.settings;
    judge_settings.threads = 1;
    const ArapSolver judge(scenario.mesh, judge_settings);
    if (options.run_peer) result.cgal = run_cgal_peer(scenario, run_options, judge);

    // Further cold samples of both precomputes, each in a fresh process and the peers taking
    // turns: the table shows the median of each peer's samples.
    if (result.arapedit.ok) result.arapedit.precompute_samples = {result.arapedit.precompute_seconds};
    if (result.cgal && result.cgal->ok) result.cgal->precompute_samples = {result.cgal->precompute_seconds};
    // A sample that fails is reported and left out (the full runs' figures stand).
    const auto add_sample = [&](PeerRun& run, const char* peer_name) {
      try {
        run.precompute_samples.push_back(precompute_sample(peer_name, scenario, run_options));
      } catch (const std::exception& e) {
        std::fprintf(out, "   warning: %s\n", e.what());
      }
    };
    for (int k = 1; k < options.precompute_samples; ++k) {
      if (result.arapedit.ok) add_sample(result.arapedit, "arapedit");
      if (result.cgal && result.cgal->ok) add_sample(*result.cgal, "CGAL");
    }
    result.arapedit.precompute_seconds = median_of(result.arapedit.precompute_samples);
    if (result.cgal && result.cgal->ok) result.cgal->precompute_seconds = median_of(result.cgal->precompute_samples);

    result.load_after = load_average();
    score_scenario(result, scenario, judge, bandwidth, options.threads, /*measure_floor=*/true);
    if (result.limit) {
      result.limit->bandwidth_at_start = all.copy;
      result.limit->bandwidth_beside = beside.copy;
    }
    print_scenario(out, result);
    all_ok = all_ok && result.arapedit.ok && (!result.cgal || result.cgal->ok);
    json["scenarios"].push_back(scenario_json(result));
  }
  if (!options.json_path.empty()) {
    write_file_atomically(options.json_path, json.dump(2) + "\n");
    std::fprintf(out, "\nwrote %s\n", options.json_path.string().c_str());
  }
  return all_ok ? 0 : 1;
}

}  // namespace arapedit::bench
