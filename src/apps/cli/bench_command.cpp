// `arapedit bench`: arapedit against CGAL's Surface_mesh_deformation on the benchmark scenarios
// (bench/bench_runner.h). Builds without the benchmark (ARAPEDIT_BUILD_BENCH=OFF) register a
// command that says so.
#include "apps/cli/commands.h"
#include "apps/cli/option_checks.h"
#include "apps/cli/output_checks.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_names.h"
#include "geometry/mesh_io.h"

#ifdef ARAPEDIT_HAS_BENCH
#include "bench/bench_runner.h"
#include "bench/peer_run.h"
#include "live/live_benchmark.h"
#include "solver/solver_settings.h"
#endif

namespace arapedit::cli {

#ifdef ARAPEDIT_HAS_BENCH

namespace {

// `arapedit bench live`: the recorded drag through a LiveSession (src/live/live_benchmark.h).
CLI::App* add_bench_live_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "live",
      "Replay a recorded drag (target updates at 60 Hz along an arc) through the live solve session on "
      "the armadillo and its subdivisions: update-to-frame latency p50/p95, iterations/s during the "
      "drag, time to settle after it, idle CPU, stop() mid-factorization");
  auto options = std::make_shared<LiveBenchmarkOptions>();
  auto meshes = std::make_shared<std::filesystem::path>(bench::default_meshes_dir());
  cmd->add_option("--mesh", options->mesh, "mesh to drag (default: armadillo.obj in --meshes)");
  cmd->add_option("--meshes", *meshes, "folder with armadillo.obj (default: " + meshes->string() + ")");
  cmd->add_option("--levels", options->subdivision_levels,
                  "also drag the mesh subdivided 1..N times (default 1: the ≈173k-vertex armadillo)")
      ->check(integer_in(0, 3));
  // Bounded so the replay's period and its record of updates stay within their types (a rate
  // of 1e-300 Hz had overflowed the period and printed figures of nothing).
  cmd->add_option("--updates", options->updates, "target updates in the drag (default 300, at most 100000)")
      ->check(integer_in(1, 100000));
  cmd->add_option("--rate", options->rate_hz, "update rate in Hz, 1 to 1000 (default 60)")
      ->check(finite_number_in(1.0, false, 1000.0));
  cmd->add_option("--iterations", options->max_iterations, "iteration cap per solve (default 1000)")
      ->check(integer_in(1));
  cmd->add_option("--tolerance", options->relative_tolerance, "relative energy change to stop at (default 1e-4)")
      ->check(finite_number_above(0.0, false));
  cmd->add_option("--anderson", options->anderson_history, "Anderson history (default 0)")
      ->check(integer_in(0, kMaxAndersonHistory));
  cmd->add_option("--threads", options->settings.threads, "solver threads (default 2)")->check(integer_in(1, 1024));
  auto no_stop = std::make_shared<bool>(false);
  cmd->add_flag("--no-stop", *no_stop, "skip the stop-mid-factorization measurement");
  cmd->callback([options, meshes, no_stop] {
    if (*no_stop) options->measure_stop = false;
    if (options->mesh.empty()) options->mesh = *meshes / "armadillo.obj";
    const int code = run_live_benchmark(*options);
    if (code != 0) throw SolverError("bench live: the benchmark failed (see above)");
  });
  return cmd;
}

// `arapedit bench peer-process ROLE`: not for users (hidden from --help). The benchmark starts
// the program so to run one peer in a fresh process (bench/peer_run.h).
void add_bench_peer_process_command(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("peer-process", "one benchmark peer in a fresh process (internal)");
  cmd->group("");
  auto role = std::make_shared<std::string>();
  cmd->add_option("role", *role, "arapedit or CGAL, or either with -precompute")->required();
  cmd->callback([role] {
    // The failure went to the benchmark through the pipe already: only the exit code is left.
    if (const int code = bench::run_peer_process(*role); code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Benchmark arapedit against CGAL's Surface_mesh_deformation (same scenario, same run): "
      "precompute, per-iteration split, iterations and time to converge, energy, edge strain, "
      "peak memory, and the memory-bandwidth limit");
  auto options = std::make_shared<bench::BenchOptions>();
  auto scenario = std::make_shared<std::string>("armadillo");
  auto energy = std::make_shared<std::string>(to_string(options->energy));
  auto no_peer = std::make_shared<bool>(false);
  cmd->add_option("--scenario", *scenario,
                  "armadillo (43k vertices), armadillo4 (subdivided once, 173k), armadillo16 "
                  "(twice, 692k) or all")
      ->check(CLI::IsMember({"armadillo", "armadillo4", "armadillo16", "all"}));
  cmd->add_option("--mesh", options->mesh_path, "a custom scenario's mesh (with --constraints)");
  cmd->add_option("--constraints", options->constraints_path,
                  "its constraints file (`arapedit deform` format: K, then K lines 'index x y z')");
  cmd->add_option("--meshes", options->meshes_dir,
                  "folder with armadillo.obj (default: $ARAPEDIT_MESHES or " +
                      bench::default_meshes_dir().string() + ")");
  auto* iterations = cmd->add_option("--iterations", options->max_iterations,
                                     "arapedit's iteration cap (default 1000; 10 with --smoke)")
                         ->check(integer_in(1));
  cmd->add_option("--cgal-iterations", options->cgal_iterations,
                  "CGAL's iteration cap (default: 600 up to 100k vertices, 200 up to 400k, else 50; "
                  "never above --iterations)")
      ->check(integer_in(0));
  cmd->add_option("--tolerance", options->tolerance,
                  "convergence: relative energy change |E_prev - E| / E_prev (default 1e-4)")
      ->check(finite_number_above(0.0, false));
  cmd->add_option("--energy", *energy,
                  "spokes (CGAL ORIGINAL_ARAP), spokes-rims (SPOKES_AND_RIMS), sr-arap (SRE_ARAP); "
                  "with --no-peer also r-ring and material");
  cmd->add_option("--threads", options->threads, "arapedit's solver threads")->check(integer_in(1, 1024));
  cmd->add_option("--anderson", options->anderson_history,
                  "arapedit's Anderson history (default: the solver's default)")
      ->check(integer_in(0, kMaxAndersonHistory));
  cmd->add_option("--precompute-samples", options->precompute_samples,
                  "fresh processes timing each peer's precompute; the table shows the median "
                  "(default 3; 2 with --smoke)")
      ->check(integer_in(1, 100));
  cmd->add_flag("--no-peer", *no_peer, "run arapedit only");
  cmd->add_flag("--smoke", options->smoke,
                "CI mode: the generated bar, 10 iterations, small bandwidth arrays (seconds)");
  cmd->add_option("--json", options->json_path, "also write every figure as JSON");
  auto* live = add_bench_live_command(*cmd);
  add_bench_peer_process_command(*cmd);
  cmd->callback([cmd, options, scenario, energy, no_peer, iterations, live] {
    if (live->parsed() || cmd->get_subcommand("peer-process")->parsed()) return;  // ran in its own callback
    const bool scenario_given = cmd->count("--scenario") > 0;
    if (options->smoke && (scenario_given || !options->mesh_path.empty() || !options->constraints_path.empty()))
      throw UsageError("bench", "bench: --smoke runs the generated bar; it takes no --scenario, --mesh or --constraints");
    if (!options->mesh_path.empty() && scenario_given)
      throw UsageError("bench", "bench: --scenario and --mesh exclude each other (a standard scenario, or your mesh)");
    if (options->mesh_path.empty() != options->constraints_path.empty())
      throw UsageError("bench", "bench: --mesh and --constraints go together");
    try {
      options->energy = energy_variant_from_string(*energy);
      if (!*no_peer) (void)bench::cgal_energy_for(options->energy);
    } catch (const InvalidInputError& e) {
      std::string message = e.what();
      if (message.starts_with("bench: ")) message.erase(0, 7);
      throw UsageError("bench", "bench: --energy: " + message);
    }
    if (cmd->count("--json") > 0) {
      // Checked before minutes of benchmark: where the JSON goes, and that it replaces no input.
      const std::string json = options->json_path.string();
      if (json.empty()) throw UsageError("bench", "bench: --json needs a file name");
      const std::filesystem::path meshes = options->meshes_dir.empty() ? bench::default_meshes_dir() : options->meshes_dir;
      refuse_overwriting_inputs("bench", json,
                                {options->mesh_path.string(), options->constraints_path.string(),
                                 (meshes / "armadillo.obj").string()},
                                "--json");
      const std::string ext = lower_case_extension(json);
      for (const auto& mesh_ext : supported_mesh_extensions())
        if (ext == mesh_ext)
          throw UsageError("bench", "bench: --json " + json + " has a mesh's extension; this writes JSON");
      check_atomic_write_target(json);
    }
    if (*scenario == "all") {
      options->scenarios = {"armadillo", "armadillo4", "armadillo16"};
    } else {
      options->scenarios = {*scenario};
    }
    if (options->smoke && iterations->count() == 0) options->max_iterations = 10;
    if (options->smoke && cmd->get_option("--precompute-samples")->count() == 0) options->precompute_samples = 2;
    options->run_peer = !*no_peer;
    const int code = bench::run_bench(*options, stdout);
    if (code != 0) throw SolverError("bench: a peer failed (see the table above)");
  });
}

#else

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "(not in this build: configure with -DARAPEDIT_BUILD_BENCH=ON)");
  cmd->allow_extras();
  cmd->callback([] {
    throw InvalidInputError("this build has no benchmark (configured with ARAPEDIT_BUILD_BENCH=OFF)");
  });
}

#endif

}  // namespace arapedit::cli
