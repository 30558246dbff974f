#include "bench/peer_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "bench/child_process.h"
#include "bench/peer_input.h"
#include "geometry/errors.h"

namespace arapedit::bench {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// CPU seconds of the whole process (all threads). Unlike wall time it does not grow when other
/// processes take the cores, so wall ≫ CPU for a single-threaded peer shows a busy machine.
double process_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Fills the fields every peer shares from the child's outcome.
void take_memory(const ChildOutcome& outcome, PeerRun& run) {
  run.ok = outcome.ok;
  run.error = outcome.error;
  run.peak_bytes = outcome.peer_peak_bytes();
  run.baseline_bytes = outcome.baseline_rss_bytes;
  run.peak_reset = outcome.peak_reset;
}

// The program that runs a peer: this one, through the hidden `bench peer-process ROLE`.
std::vector<std::string> peer_process_argv(const std::string& role) {
  return {"/proc/self/exe", "bench", "peer-process", role};
}

/// The CGAL child's measured part: build, constrain, iterate with the parent judging each
/// iterate, then a few uninterrupted iterations. Everything CGAL allocates dies with it.
void cgal_measured_run(const BenchScenario& scenario, const PeerRunOptions& options,
                       ChildChannel& channel, ByteWriter& w) {
  const double cpu0 = process_cpu_seconds();
  peer::CgalDeformer deformer(scenario.mesh.V, scenario.mesh.F, options.cgal_energy,
                              options.settings.sr_alpha);
  deformer.set_constrained_vertices(scenario.fixed, scenario.handles);
  deformer.set_handle_targets(scenario.handle_targets);
  const double precompute_cpu = process_cpu_seconds() - cpu0;  // includes the Surface_mesh build

  // The pose goes to the parent straight from the matrix's storage (no serialised copy).
  const auto judged_energy = [&](const Eigen::MatrixX3d& P) {
    ByteWriter header;
    header.put_i64(P.rows());
    const std::vector<char> reply = channel.request(
        header.bytes(), P.data(), static_cast<std::size_t>(P.size()) * sizeof(double));
    ByteReader r(reply);
    return r.get_f64();
  };
  std::vector<double> energies{judged_energy(deformer.initial_guess())}, seconds, cpu_seconds;
  std::string status = "iteration cap reached";
  Eigen::MatrixX3d P;
  int k = 0;
  while (k < options.cgal_max_iterations) {
    const double cpu = process_cpu_seconds();
    seconds.push_back(deformer.iterate(1));
    cpu_seconds.push_back(process_cpu_seconds() - cpu);
    ++k;
    deformer.positions(P);
    energies.push_back(judged_energy(P));
    const double previous = energies[energies.size() - 2], current = energies.back();
    if (options.tolerance > 0.0 && std::abs(previous - current) <= options.tolerance * previous) {
      status = "converged";
      break;
    }
  }
  if (k == 0) deformer.positions(P);

  w.put_f64(deformer.mesh_build_seconds());
  w.put_f64(deformer.precompute_seconds());
  w.put_doubles(energies);
  w.put_doubles(seconds);
  w.put_doubles(cpu_seconds);
  w.put_f64(precompute_cpu);
  w.put_i64(k);
  w.put_string(status);
  w.put_matrix(P);
  // Per-iteration time without the parent's energy evaluation in between (which evicts
  // CGAL's data from the caches): a few more iterations in one deform call.
  double back_to_back = 0.0;
  if (options.cgal_back_to_back > 0 && k > 0) {
    back_to_back = deformer.iterate(options.cgal_back_to_back) / options.cgal_back_to_back;
  }
  w.put_f64(back_to_back);
}

/// The scenario's constrained vertices as arapedit takes them: the fixed ones, then the handles.
std::vector<int> constrained_vertices(const BenchScenario& scenario) {
  std::vector<int> constrained = scenario.fixed;
  constrained.insert(constrained.end(), scenario.handles.begin(), scenario.handles.end());
  return constrained;
}

/// arapedit's precompute as the benchmark times it: the solver built, its constrained set factorized.
ArapSolver precomputed_solver(const BenchScenario& scenario, const PeerRunOptions& options) {
  ArapSolver solver(scenario.mesh, options.settings);
  solver.set_constrained_vertices(constrained_vertices(scenario));
  return solver;
}

/// The arapedit peer's measured run, in its own process.
std::vector<char> arapedit_measured_run(const BenchScenario& scenario, const PeerRunOptions& options) {
  const double cpu0 = process_cpu_seconds();
  const auto t0 = Clock::now();
  ArapSolver solver = precomputed_solver(scenario, options);
  const double precompute = seconds_between(t0, Clock::now());
  const double precompute_cpu = process_cpu_seconds() - cpu0;
  const std::vector<int> constrained = constrained_vertices(scenario);

  Eigen::MatrixX3d targets(static_cast<Eigen::Index>(constrained.size()), 3);
  Eigen::Index row = 0;
  for (const int v : scenario.fixed) targets.row(row++) = scenario.mesh.V.row(v);
  targets.bottomRows(scenario.handle_targets.rows()) = scenario.handle_targets;

  SolveOptions solve_options;
  solve_options.max_iterations = options.max_iterations;
  solve_options.relative_tolerance = options.tolerance;
  if (options.anderson_history >= 0) solve_options.anderson_history = options.anderson_history;
  std::vector<Clock::time_point> stamps;
  std::vector<double> cpu_stamps;
  stamps.reserve(static_cast<std::size_t>(options.max_iterations) + 1);
  cpu_stamps.reserve(static_cast<std::size_t>(options.max_iterations) + 1);
  solve_options.on_iteration = [&](const IterationReport&, const IteratePositions&) {
    stamps.push_back(Clock::now());
    cpu_stamps.push_back(process_cpu_seconds());
    return true;
  };
  const double cpu1 = process_cpu_seconds();
  const auto t1 = Clock::now();
  const SolveResult result = solver.solve(targets, nullptr, solve_options);

  const PrecomputeReport& report = solver.report();
  ByteWriter w;
  w.put_f64(precompute);
  w.put_f64(precompute_cpu);
  w.put_f64(report.reorder_seconds);
  w.put_f64(report.weights_seconds);
  w.put_f64(report.matrix_seconds);
  w.put_f64(report.factor_seconds);
  w.put_f64(report.analysis_seconds);
  w.put_i64(report.factor_nonzeros);
  w.put_i64(report.factor_bytes);
  w.put_string(report.factorization);
  w.put_i64(report.num_edges);
  w.put_i64(report.clamped_weights);
  w.put_i64(report.free_vertices);
  w.put_i64(solve_options.anderson_history);
  std::vector<double> energies{result.initial_energy}, wall, local, anderson, rhs, solve;
  for (const IterationReport& it : result.history) {
    energies.push_back(it.energy);
    local.push_back(it.local_seconds);
    anderson.push_back(it.anderson_seconds);
    rhs.push_back(it.rhs_seconds);
    solve.push_back(it.solve_seconds);
  }
  Clock::time_point previous = t1;
  for (const auto& stamp : stamps) {
    wall.push_back(seconds_between(previous, stamp));
    previous = stamp;
  }
  std::vector<double> cpu;
  double previous_cpu = cpu1;
  for (const double stamp : cpu_stamps) {
    cpu.push_back(stamp - previous_cpu);
    previous_cpu = stamp;
  }
  w.put_doubles(energies);
  w.put_doubles(wall);
  w.put_doubles(cpu);
  w.put_doubles(local);
  w.put_doubles(anderson);
  w.put_doubles(rhs);
  w.put_doubles(solve);
  w.put_i64(result.iterations);
  w.put_string(to_string(result.status));
  w.put_matrix(result.positions);
  return std::move(w.bytes());
}

/// The CGAL peer's run, in its own process: the measured part, then its global step timed
/// apart (not charged to its peak memory).
std::vector<char> cgal_run(const BenchScenario& scenario, const PeerRunOptions& options, ChildChannel& channel) {
  ByteWriter w;
  cgal_measured_run(scenario, options, channel, w);
  channel.mark_peak();  // CGAL's deformation object is gone: its memory peak is final
  double solve = 0.0;
  if (options.cgal_split) {
    std::vector<int> constrained = scenario.fixed;
    constrained.insert(constrained.end(), scenario.handles.begin(), scenario.handles.end());
    solve = peer::cgal_global_step_timing(scenario.mesh.V, scenario.mesh.F, constrained).solve_seconds;
  }
  w.put_f64(solve);
  return std::move(w.bytes());
}

/// A precompute-only run (role "<peer>-precompute"): the peer's precompute in a fresh process,
/// timed exactly as in its full run.
std::vector<char> precompute_only_run(const std::string& peer_name, const BenchScenario& scenario,
                                      const PeerRunOptions& options) {
  double seconds = 0.0;
  if (peer_name == "arapedit") {
    const auto t0 = Clock::now();
    const ArapSolver solver = precomputed_solver(scenario, options);
    seconds = seconds_between(t0, Clock::now());
  } else {
    peer::CgalDeformer deformer(scenario.mesh.V, scenario.mesh.F, options.cgal_energy,
                                options.settings.sr_alpha);
    deformer.set_constrained_vertices(scenario.fixed, scenario.handles);
    seconds = deformer.precompute_seconds();
  }
  ByteWriter w;
  w.put_f64(seconds);
  return std::move(w.bytes());
}

constexpr const char* kPrecomputeSuffix = "-precompute";

}  // namespace

peer::PeerEnergy cgal_energy_for(EnergyVariant variant) {
  switch (variant) {
    case EnergyVariant::spokes: return peer::PeerEnergy::original_arap;
    case EnergyVariant::spokes_rims: return peer::PeerEnergy::spokes_and_rims;
    case EnergyVariant::sr_arap: return peer::PeerEnergy::sr_arap;
    default: break;
  }
  throw InvalidInputError("bench: CGAL has no counterpart of the '" + to_string(variant) +
                          "' energy (use spokes, spokes-rims or sr-arap, or --no-peer)");
}

int run_peer_process(const std::string& role) {
  const bool precompute_only = role.ends_with(kPrecomputeSuffix);
  const std::string peer_name = precompute_only ? role.substr(0, role.size() - std::string(kPrecomputeSuffix).size()) : role;
  if (peer_name != "arapedit" && peer_name != "CGAL") {
    throw InvalidInputError("bench peer-process: unknown role '" + role +
                            "' (expected arapedit, CGAL, arapedit-precompute or CGAL-precompute)");
  }
  return run_as_new_process([&](std::vector<char>& bytes, ChildChannel& channel) {
    const PeerInput input = decode_peer_input(bytes);
    std::vector<char>().swap(bytes);  // the encoded copy is not the peer's input
    channel.start_measuring();
    if (precompute_only) return precompute_only_run(peer_name, input.scenario, input.options);
    return peer_name == "arapedit" ? arapedit_measured_run(input.scenario, input.options)
                                   : cgal_run(input.scenario, input.options, channel);
  });
}

double precompute_sample(const std::string& peer_name, const BenchScenario& scenario, const PeerRunOptions& options) {
  const ChildOutcome outcome = run_in_new_process(peer_process_argv(peer_name + kPrecomputeSuffix),
                                                  encode_peer_input(scenario, options));
  if (!outcome.ok) throw SolverError("bench: " + peer_name + "'s precompute-only run failed: " + outcome.error);
  ByteReader r(outcome.result);
  return r.get_f64();
}

PeerRun run_arapedit_peer(const BenchScenario& scenario, const PeerRunOptions& options) {
  PeerRun run;
  run.peer = "arapedit";
  run.threads = options.settings.threads;
  const ChildOutcome outcome =
      run_in_new_process(peer_process_argv("arapedit"), encode_peer_input(scenario, options));
  take_memory(outcome, run);
  if (!outcome.ok) return run;
  ByteReader r(outcome.result);
  run.precompute_seconds = r.get_f64();
  run.precompute_cpu_seconds = r.get_f64();
  run.reorder_seconds = r.get_f64();
  run.weights_seconds = r.get_f64();
  run.matrix_seconds = r.get_f64();
  run.factor_seconds = r.get_f64();
  run.analysis_seconds = r.get_f64();
  run.factor_nonzeros = r.get_i64();
  run.factor_bytes = r.get_i64();
  run.factorization = r.get_string();
  run.num_edges = static_cast<int>(r.get_i64());
  run.clamped_weights = static_cast<int>(r.get_i64());
  run.free_vertices = static_cast<int>(r.get_i64());
  run.anderson_history = static_cast<int>(r.get_i64());
  run.energies = r.get_doubles();
  run.iteration_seconds = r.get_doubles();
  run.iteration_cpu_seconds = r.get_doubles();
  run.local_seconds = r.get_doubles();
  run.anderson_seconds = r.get_doubles();
  run.rhs_seconds = r.get_doubles();
  run.solve_seconds = r.get_doubles();
  run.iterations = static_cast<int>(r.get_i64());
  run.status = r.get_string();
  run.positions = r.get_matrix();
  return run;
}

PeerRun run_cgal_peer(const BenchScenario& scenario, const PeerRunOptions& options,
                      const ArapSolver& judge) {
  const auto serve = [&](const std::vector<char>& message, std::size_t header_size) {
    std::vector<char> header(message.begin(), message.begin() + static_cast<std::ptrdiff_t>(header_size));
    ByteReader r(header);
    const auto rows = static_cast<Eigen::Index>(r.get_i64());
    if (rows != scenario.mesh.V.rows() ||
        message.size() != header_size + static_cast<std::size_t>(rows) * 3 * sizeof(double)) {
      throw std::runtime_error("CGAL peer sent a pose of the wrong size");
    }
    Eigen::MatrixX3d P(rows, 3);
    std::copy_n(message.data() + header_size, message.size() - header_size,
                reinterpret_cast<char*>(P.data()));
    ByteWriter reply;
    reply.put_f64(judge.energy(P));
    return std::move(reply.bytes());
  };

  PeerRun run;
  run.peer = "CGAL";
  const ChildOutcome outcome =
      run_in_new_process(peer_process_argv("CGAL"), encode_peer_input(scenario, options), serve);
  take_memory(outcome, run);
  if (!outcome.ok) return run;
  ByteReader r(outcome.result);
  run.mesh_build_seconds = r.get_f64();
  run.precompute_seconds = r.get_f64();
  run.energies = r.get_doubles();
  run.iteration_seconds = r.get_doubles();
  run.iteration_cpu_seconds = r.get_doubles();
  run.precompute_cpu_seconds = r.get_f64();
  run.iterations = static_cast<int>(r.get_i64());
  run.status = r.get_string();
  run.positions = r.get_matrix();
  run.back_to_back_seconds = r.get_f64();
  run.cgal_solve_seconds = r.get_f64();
  return run;
}

}  // namespace arapedit::bench
