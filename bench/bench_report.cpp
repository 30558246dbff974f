#include "bench/bench_report.h"

#include <cmath>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "bench/bench_metrics.h"
#include "bench/peer_cgal.h"
#include "bench/text_format.h"

namespace arapedit::bench {
namespace {

// ---- formatting ------------------------------------------------------------------------

std::string format(const char* fmt, double v) { return format_double(fmt, v); }

// NaN where an energy has no meaning (CGAL's weights on a mesh of collinear triangles).
std::string energy_text(double e) { return std::isfinite(e) ? format("%.6g", e) : "n/a"; }

// Both zero (a rigid answer) or either not finite: no ratio to print, not "-nan".
std::string energy_ratio_text(double a, double c) {
  const double q = a / c;
  return std::isfinite(q) ? format("%.4f", q) : "";
}

/// "123" or, when the run ended before meeting the criterion, "> N".
std::string iterations_text(int reached, int ran) {
  return reached >= 0 ? std::to_string(reached) : "> " + std::to_string(ran);
}

void row(std::FILE* out, const std::string& label, const std::string& a, const std::string& c,
         const std::string& ratio = "", const std::string& target = "") {
  std::fprintf(out, "  %-38s %24s %22s %14s  %s\n", label.c_str(), a.c_str(), c.c_str(),
               ratio.c_str(), target.c_str());
}

/// The ratio a / c with the target (ratio ≤ limit) judged; bounds when either side is
/// only a bound ("> x" for a run that did not reach the criterion).
struct Ratio {
  std::string text, verdict;
};
Ratio ratio_of(double a, bool a_exact, double c, bool c_exact, double target) {
  Ratio r;
  if (!(c > 0.0) || !(a >= 0.0)) return r;
  const double q = a / c;
  if (!std::isfinite(q)) return r;
  const std::string goal = target > 0.0 ? "target <= " + format("%.3g", target) : "";
  if (a_exact && c_exact) {
    r.text = format("%.3g", q);
    if (target > 0.0) r.verdict = goal + (q <= target ? "  met" : "  MISSED");
  } else if (a_exact) {
    r.text = "< " + format("%.3g", q);  // CGAL did not get there: its true time is longer
    if (target > 0.0) r.verdict = goal + (q <= target ? "  met" : "  (CGAL capped: bound only)");
  } else if (c_exact) {
    r.text = "> " + format("%.3g", q);  // arapedit did not get there
    if (target > 0.0) r.verdict = goal + (q > target ? "  MISSED" : "  (arapedit capped: bound only)");
  } else {
    r.text = "?";
    if (target > 0.0) r.verdict = goal + "  (neither converged)";
  }
  return r;
}

// The local step must at least read, for every directed spoke, the neighbour's index (4 B) and
// the weighted rest edge w·e (24 B), and per cell the vertex's position (24 B) and write its
// rotation (72 B). Independent of how arapedit lays its data out, so the floor cannot move
// when the implementation does.
double local_floor_bytes(long long vertices, long long undirected_edges) {
  return 2.0 * static_cast<double>(undirected_edges) * (4.0 + 24.0) +
         static_cast<double>(vertices) * (24.0 + 72.0);
}

PeerScore score_peer(const PeerRun& run, const BenchScenario& scenario, const ArapSolver& judge,
                     double tolerance, peer::PeerEnergy cgal_variant, bool is_arapedit) {
  PeerScore s;
  if (!run.ok) return s;
  s.energy = judge.energy(run.positions);
  try {
    s.energy_cgal_weights = peer::cgal_energy(scenario.mesh.V, scenario.mesh.F, run.positions, cgal_variant);
  } catch (const std::exception&) {
    s.energy_cgal_weights = std::numeric_limits<double>::quiet_NaN();  // CGAL cannot take the mesh
  }
  s.max_edge_strain = max_edge_strain(scenario.mesh.V, run.positions, scenario.mesh.F);
  s.per_iteration_wall_seconds = warm_median(run.iteration_seconds);
  if (is_arapedit) {
    s.local_seconds = warm_median(run.local_seconds);
    s.anderson_seconds = warm_median(run.anderson_seconds);
    s.rhs_seconds = warm_median(run.rhs_seconds);
    s.solve_seconds = warm_median(run.solve_seconds);
    s.per_iteration_seconds =
        warm_median(sum_of({run.local_seconds, run.anderson_seconds, run.rhs_seconds, run.solve_seconds}));
    s.per_iteration_without_anderson_seconds =
        warm_median(sum_of({run.local_seconds, run.rhs_seconds, run.solve_seconds}));
  } else {
    // The faster of the judged run and the uninterrupted iterations: never flatters arapedit.
    s.per_iteration_seconds = s.per_iteration_wall_seconds;
    if (run.back_to_back_seconds > 0.0) {
      s.per_iteration_seconds = std::min(s.per_iteration_seconds, run.back_to_back_seconds);
    }
  }
  // arapedit: where its solver stops (with Anderson, only a plain step's small change counts,
  // so an extrapolation that stalls is not taken for convergence); CGAL: the first crossing.
  s.iterations_to_tolerance = !is_arapedit               ? iterations_to_relative_change(run.energies, tolerance)
                              : run.status == "converged" ? run.iterations
                                                          : -1;
  s.time_to_tolerance = time_of_first(run.iteration_seconds,
                                      s.iterations_to_tolerance >= 0 ? s.iterations_to_tolerance : run.iterations);
  return s;
}

}  // namespace

void score_scenario(ScenarioResult& result, const BenchScenario& scenario, const ArapSolver& judge,
                    double bandwidth, int local_threads, bool measure_floor) {
  const bool cgal_ok = result.cgal && result.cgal->ok;
  result.arapedit_score = score_peer(result.arapedit, scenario, judge, result.tolerance, result.cgal_variant, true);
  if (cgal_ok) result.cgal_score = score_peer(*result.cgal, scenario, judge, result.tolerance, result.cgal_variant, false);

  result.best_energy = result.arapedit.ok ? result.arapedit_score.energy : 0.0;
  if (cgal_ok && (!result.arapedit.ok || result.cgal_score.energy < result.best_energy)) {
    result.best_energy = result.cgal_score.energy;
  }
  const auto to_best = [&](const PeerRun& run, PeerScore& s) {
    if (!run.ok) return;
    s.iterations_to_best = iterations_to_within(run.energies, result.best_energy, 1e-3);
    s.time_to_best = time_of_first(run.iteration_seconds, s.iterations_to_best >= 0 ? s.iterations_to_best : run.iterations);
  };
  to_best(result.arapedit, result.arapedit_score);
  if (cgal_ok) to_best(*result.cgal, result.cgal_score);

  if (result.arapedit.ok && result.arapedit.factor_nonzeros > 0 && bandwidth > 0.0) {
    LimitEstimate L;
    L.factor_nonzeros = result.arapedit.factor_nonzeros;
    // The solver's own storage (supernodal: one double per value, one index per block row);
    // a simplicial factor's nnz × (8 B value + 4 B row index) only if it reports none.
    const double simplicial_bytes = static_cast<double>(L.factor_nonzeros) * 12.0;
    L.factor_bytes = simplicial_bytes;
    L.factor_bytes_source = "nnz × 12 B (8 B value + 4 B index)";
    if (result.arapedit.factor_bytes > 0) {
      L.factor_bytes = static_cast<double>(result.arapedit.factor_bytes);
      L.factor_bytes_source = "the solver's storage: 8 B per value + 4 B per block row";
    }
    L.bandwidth = bandwidth;
    L.solve_floor_seconds = 2.0 * L.factor_bytes / bandwidth;
    L.local_bytes = local_floor_bytes(result.num_vertices, result.arapedit.num_edges);
    L.local_floor_seconds = measure_floor ? measure_read_pass_seconds(L.local_bytes, local_threads)
                                          : L.local_bytes / bandwidth;
    L.limit_seconds = L.solve_floor_seconds + L.local_floor_seconds;
    L.multiple = result.arapedit_score.per_iteration_seconds / L.limit_seconds;
    L.multiple_without_anderson = result.arapedit_score.per_iteration_without_anderson_seconds / L.limit_seconds;
    L.simplicial_multiple =
        result.arapedit_score.per_iteration_seconds / (2.0 * simplicial_bytes / bandwidth + L.local_floor_seconds);
    result.limit = L;
  }
}

void print_machine(std::FILE* out, const MachineFacts& f, const Bandwidth& one, const Bandwidth& all) {
  std::fprintf(out, "arapedit bench  %s  (load average %.2f)\n", f.date_utc.c_str(), load_average());
  std::fprintf(out, "machine: %s, %d cores (nproc), cache %s, %s RAM, %s; built with %s\n",
               f.cpu_model.c_str(), f.cores, f.cache.c_str(), bytes_text(static_cast<double>(f.memory_bytes)).c_str(),
               f.kernel.c_str(), f.compiler.c_str());
  std::fprintf(out,
               "memory bandwidth (STREAM-like, 3 arrays of %s): 1 thread copy %.1f / triad %.1f / "
               "read %.1f GB/s; %d threads copy %.1f / triad %.1f / read %.1f GB/s\n",
               bytes_text(one.array_bytes).c_str(), one.copy / 1e9, one.triad / 1e9, one.read / 1e9,
               all.threads, all.copy / 1e9, all.triad / 1e9, all.read / 1e9);
}

void print_scenario(std::FILE* out, const ScenarioResult& r) {
  const PeerRun& a = r.arapedit;
  const bool has_c = r.cgal.has_value();
  const bool c_ok = has_c && r.cgal->ok;
  const PeerScore& sa = r.arapedit_score;
  const PeerScore& sc = r.cgal_score;
  std::fprintf(out, "\n== %s: %s\n", r.name.c_str(), r.description.c_str());
  std::fprintf(out, "   arapedit: %s energy, %d thread(s), Anderson m = %d, %s; CGAL: %s, Eigen SparseLU "
               "(COLAMD), 1 thread, cap %d iterations; tolerance %g on |ΔE|/E_prev; energies by "
               "arapedit's ArapSolver::energy for both\n",
               r.energy.c_str(), a.threads, a.anderson_history,
               a.factorization.empty() ? "?" : a.factorization.c_str(), r.cgal_energy.c_str(),
               r.cgal_cap, r.tolerance);
  if (!a.ok) std::fprintf(out, "   arapedit FAILED: %s\n", a.error.c_str());
  if (has_c && !c_ok) std::fprintf(out, "   CGAL FAILED: %s\n", r.cgal->error.c_str());
  const auto A = [&](const std::string& s) { return a.ok ? s : std::string("—"); };
  const auto C = [&](const std::string& s) { return c_ok ? s : std::string(has_c ? "—" : "(skipped)"); };
  const std::string tol_text = format("%g", r.tolerance);

  if (std::max(r.load_before, r.load_after) > 1.5) {
    std::fprintf(out, "   WARNING: the machine was busy (load average %.1f before, %.1f after the runs): "
                 "other processes shared the cores, timings are inflated and ratios unreliable\n",
                 r.load_before, r.load_after);
  }
  row(out, "", "arapedit", "CGAL", "arapedit/CGAL", "");
  Ratio q;
  if (a.ok && c_ok) q = ratio_of(a.precompute_seconds, true, r.cgal->precompute_seconds, true, 1.0 / 3.0);
  const std::size_t samples = std::max(a.precompute_samples.size(), c_ok ? r.cgal->precompute_samples.size() : 0);
  row(out, samples > 1 ? "precompute, median of " + std::to_string(samples) + " processes" : std::string("precompute"),
      A(seconds_text(a.precompute_seconds)), C(seconds_text(c_ok ? r.cgal->precompute_seconds : 0)), q.text, q.verdict);
  if (samples > 1) {
    const auto list = [](const std::vector<double>& values) {
      constexpr std::size_t kShown = 3;  // as many as the column holds
      std::string text;
      for (std::size_t k = 0; k < values.size() && k < kShown; ++k) {
        if (!text.empty()) text += ' ';
        text += seconds_text(values[k]);
      }
      if (values.size() > kShown) text += " +" + std::to_string(values.size() - kShown);
      return text;
    };
    row(out, "  each process (the full run's first)", A(list(a.precompute_samples)),
        C(c_ok ? list(r.cgal->precompute_samples) : std::string()));
  }
  row(out, "  CPU (all threads; CGAL incl. mesh)", A(seconds_text(a.precompute_cpu_seconds)),
      C(seconds_text(c_ok ? r.cgal->precompute_cpu_seconds : 0.0)));
  if (a.ok) {
    row(out, samples > 1 ? "  reorder/weights/matrix/factor (1st)" : "  reorder / weights / matrix / factor",
        seconds_text(a.reorder_seconds) + " / " + seconds_text(a.weights_seconds) + " / " +
            seconds_text(a.matrix_seconds) + " / " + seconds_text(a.factor_seconds),
        c_ok ? "+ mesh " + seconds_text(r.cgal->mesh_build_seconds) : "");
    row(out, "  analysis (beside weights + matrix)", seconds_text(a.analysis_seconds), "");
  }
  q = {};
  if (a.ok && c_ok) q = ratio_of(sa.per_iteration_seconds, true, sc.per_iteration_seconds, true, 0.2);
  row(out, "per iteration, warm", A(seconds_text(sa.per_iteration_seconds)), C(seconds_text(sc.per_iteration_seconds)),
      q.text, q.verdict);
  const bool c_split = c_ok && r.cgal->cgal_solve_seconds > 0.0;
  if (a.ok || c_split) {
    // CGAL's split: its three SparseLU back-substitutions timed apart, the rest of deform(1)
    // being its local step, right-hand side and copies.
    row(out, "  local / Anderson / RHS / solve",
        A(seconds_text(sa.local_seconds) + " / " + seconds_text(sa.anderson_seconds) + " / " +
          seconds_text(sa.rhs_seconds) + " / " + seconds_text(sa.solve_seconds)),
        c_split ? seconds_text(std::max(0.0, sc.per_iteration_seconds - r.cgal->cgal_solve_seconds)) + " + " +
                      seconds_text(r.cgal->cgal_solve_seconds)
                : "");
  }
  row(out, "  wall per iteration (all included)", A(seconds_text(sa.per_iteration_wall_seconds)),
      C(seconds_text(sc.per_iteration_wall_seconds)));
  row(out, "  CPU per iteration (all threads)", A(seconds_text(warm_median(a.iteration_cpu_seconds))),
      C(seconds_text(c_ok ? warm_median(r.cgal->iteration_cpu_seconds) : 0.0)));
  if (c_ok && r.cgal->back_to_back_seconds > 0.0) {
    row(out, "  CGAL uninterrupted (deform(3))", "", seconds_text(r.cgal->back_to_back_seconds));
  }
  const bool a_tol = sa.iterations_to_tolerance >= 0, c_tol = sc.iterations_to_tolerance >= 0;
  row(out, "iterations to " + tol_text + " rel. change", A(iterations_text(sa.iterations_to_tolerance, a.iterations)),
      C(iterations_text(sc.iterations_to_tolerance, c_ok ? r.cgal->iterations : 0)));
  q = {};
  if (a.ok && c_ok) q = ratio_of(sa.time_to_tolerance, a_tol, sc.time_to_tolerance, c_tol, 0.05);
  row(out, "time to " + tol_text + " rel. change", A((a_tol ? "" : "> ") + seconds_text(sa.time_to_tolerance)),
      C((c_tol ? "" : "> ") + seconds_text(sc.time_to_tolerance)), q.text, q.verdict);
  const bool a_best = sa.iterations_to_best >= 0, c_best = sc.iterations_to_best >= 0;
  row(out, "iterations to within 0.1% of best E", A(iterations_text(sa.iterations_to_best, a.iterations)),
      C(iterations_text(sc.iterations_to_best, c_ok ? r.cgal->iterations : 0)));
  q = {};
  if (a.ok && c_ok) q = ratio_of(sa.time_to_best, a_best, sc.time_to_best, c_best, 0.0);
  row(out, "time to within 0.1% of best E", A((a_best ? "" : "> ") + seconds_text(sa.time_to_best)),
      C((c_best ? "" : "> ") + seconds_text(sc.time_to_best)), q.text);
  row(out, "final energy (ArapSolver::energy)", A(energy_text(sa.energy)), C(energy_text(sc.energy)),
      a.ok && c_ok ? energy_ratio_text(sa.energy, sc.energy) : "");
  row(out, "final energy (CGAL's weights)", A(energy_text(sa.energy_cgal_weights)),
      C(energy_text(sc.energy_cgal_weights)),
      a.ok && c_ok ? energy_ratio_text(sa.energy_cgal_weights, sc.energy_cgal_weights) : "");
  row(out, "max edge strain |e'|/|e| - 1", A(format("%.4f", sa.max_edge_strain)), C(format("%.4f", sc.max_edge_strain)));
  q = {};
  if (a.ok && c_ok) q = ratio_of(static_cast<double>(a.peak_bytes), true, static_cast<double>(r.cgal->peak_bytes), true, 1.0);
  row(out, "peak memory (own, above input)", A(bytes_text(static_cast<double>(a.peak_bytes))),
      C(bytes_text(c_ok ? static_cast<double>(r.cgal->peak_bytes) : 0.0)), q.text, q.verdict);
  // Short enough for the columns ("iteration cap reached after 10" ran into its neighbour).
  const auto ended = [](const PeerRun& p) {
    return (p.status == "iteration cap reached" ? std::string("capped") : p.status) + " after " +
           std::to_string(p.iterations);
  };
  row(out, "ended", A(ended(a)), C(c_ok ? ended(*r.cgal) : ""));
  if (a.ok) {
    std::fprintf(out, "   arapedit: %s edges, %s clamped weights, %s free vertices\n",
                 count_text(a.num_edges).c_str(), count_text(a.clamped_weights).c_str(),
                 count_text(a.free_vertices).c_str());
  }
  if (a.ok && c_ok && sa.energy < sc.energy && sa.energy_cgal_weights > sc.energy_cgal_weights) {
    std::fprintf(out,
                 "   note: each peer ends lower on its own energy (ratio %.4f on arapedit's, %.4f on "
                 "CGAL's): the two minimise different energies, so the 0.1%% criterion above measures\n"
                 "         CGAL against a minimum it is not seeking; CGAL clamps each angle's cotangent "
                 "at 0, a summed-weight clamp differs wherever one angle of an edge is obtuse\n",
                 sa.energy / sc.energy, sa.energy_cgal_weights / sc.energy_cgal_weights);
  }
  if (r.limit) {
    const LimitEstimate& L = *r.limit;
    std::fprintf(out,
                 "   limit: factor %s nonzeros = %s per triangular solve (%s); solve floor 2 x %s / "
                 "%.1f GB/s (copy on all cores: %.1f at the run's start, %.1f beside this scenario) = %s\n",
                 count_text(L.factor_nonzeros).c_str(), bytes_text(L.factor_bytes).c_str(),
                 L.factor_bytes_source.c_str(), bytes_text(L.factor_bytes).c_str(), L.bandwidth / 1e9,
                 L.bandwidth_at_start / 1e9, L.bandwidth_beside / 1e9, seconds_text(L.solve_floor_seconds).c_str());
    std::fprintf(out,
                 "          local floor: one read pass over %s (2 E x 28 B + V x 96 B) = %s; limit %s; "
                 "arapedit's %s per iteration = %.2fx the limit (target <= 2; %.2fx with a simplicial "
                 "factor's nnz x 12 B;\n"
                 "          %.2fx for local + RHS + solve alone, %s, without Anderson's %s)\n",
                 bytes_text(L.local_bytes).c_str(), seconds_text(L.local_floor_seconds).c_str(),
                 seconds_text(L.limit_seconds).c_str(), seconds_text(sa.per_iteration_seconds).c_str(),
                 L.multiple, L.simplicial_multiple, L.multiple_without_anderson,
                 seconds_text(sa.per_iteration_without_anderson_seconds).c_str(),
                 seconds_text(sa.anderson_seconds).c_str());
  }
  std::fflush(out);
}

nlohmann::json machine_json(const MachineFacts& f, const Bandwidth& one, const Bandwidth& all) {
  const auto bw = [](const Bandwidth& b) {
    return nlohmann::json{{"threads", b.threads}, {"array_bytes", b.array_bytes}, {"copy_bytes_per_second", b.copy},
                          {"triad_bytes_per_second", b.triad}, {"read_bytes_per_second", b.read}};
  };
  return {{"date_utc", f.date_utc}, {"cores", f.cores}, {"cpu_model", f.cpu_model}, {"cache", f.cache},
          {"memory_bytes", f.memory_bytes}, {"kernel", f.kernel}, {"compiler", f.compiler},
          {"bandwidth_one_thread", bw(one)}, {"bandwidth_all_threads", bw(all)}};
}

nlohmann::json scenario_json(const ScenarioResult& r) {
  const auto peer = [&](const PeerRun& p, const PeerScore& s) {
    nlohmann::json j{{"ok", p.ok}, {"error", p.error}, {"status", p.status}, {"iterations", p.iterations},
                     {"precompute_seconds", p.precompute_seconds},
                     {"precompute_samples", p.precompute_samples}, {"peak_bytes", p.peak_bytes},
                     {"baseline_bytes", p.baseline_bytes}, {"peak_reset", p.peak_reset},
                     {"energies", p.energies}, {"iteration_seconds", p.iteration_seconds},
                     {"iteration_cpu_seconds", p.iteration_cpu_seconds},
                     {"precompute_cpu_seconds", p.precompute_cpu_seconds},
                     {"per_iteration_seconds", s.per_iteration_seconds},
                     {"per_iteration_wall_seconds", s.per_iteration_wall_seconds},
                     {"iterations_to_tolerance", s.iterations_to_tolerance},
                     {"time_to_tolerance_seconds", s.time_to_tolerance},
                     {"iterations_to_best", s.iterations_to_best}, {"time_to_best_seconds", s.time_to_best},
                     {"energy", s.energy}, {"energy_cgal_weights", s.energy_cgal_weights},
                     {"max_edge_strain", s.max_edge_strain}};
    if (p.peer == "arapedit") {
      j["reorder_seconds"] = p.reorder_seconds;
      j["weights_seconds"] = p.weights_seconds;
      j["matrix_seconds"] = p.matrix_seconds;
      j["factor_seconds"] = p.factor_seconds;
      j["analysis_seconds"] = p.analysis_seconds;
      j["local_seconds"] = p.local_seconds;
      j["anderson_seconds"] = p.anderson_seconds;
      j["rhs_seconds"] = p.rhs_seconds;
      j["solve_seconds"] = p.solve_seconds;
      j["warm_local_seconds"] = s.local_seconds;
      j["warm_anderson_seconds"] = s.anderson_seconds;
      j["per_iteration_without_anderson_seconds"] = s.per_iteration_without_anderson_seconds;
      j["warm_rhs_seconds"] = s.rhs_seconds;
      j["warm_solve_seconds"] = s.solve_seconds;
      j["factor_nonzeros"] = p.factor_nonzeros;
      j["factorization"] = p.factorization;
      j["num_edges"] = p.num_edges;
      j["clamped_weights"] = p.clamped_weights;
      j["free_vertices"] = p.free_vertices;
      j["threads"] = p.threads;
      j["anderson_history"] = p.anderson_history;
    } else {
      j["mesh_build_seconds"] = p.mesh_build_seconds;
      j["back_to_back_seconds"] = p.back_to_back_seconds;
      j["solve_seconds_apart"] = p.cgal_solve_seconds;
    }
    return j;
  };
  nlohmann::json j{{"name", r.name}, {"description", r.description}, {"vertices", r.num_vertices},
                   {"faces", r.num_faces}, {"fixed", r.num_fixed}, {"handles", r.num_handles},
                   {"tolerance", r.tolerance}, {"energy", r.energy}, {"cgal_energy", r.cgal_energy},
                   {"cgal_iteration_cap", r.cgal_cap}, {"best_energy", r.best_energy},
                   {"load_average_before", r.load_before}, {"load_average_after", r.load_after},
                   {"arapedit", peer(r.arapedit, r.arapedit_score)}};
  if (r.cgal) j["cgal"] = peer(*r.cgal, r.cgal_score);
  if (r.limit) {
    const LimitEstimate& L = *r.limit;
    j["limit"] = {{"factor_nonzeros", L.factor_nonzeros}, {"factor_bytes", L.factor_bytes},
                  {"factor_bytes_source", L.factor_bytes_source}, {"bandwidth_bytes_per_second", L.bandwidth},
                  {"bandwidth_at_start_bytes_per_second", L.bandwidth_at_start},
                  {"bandwidth_beside_bytes_per_second", L.bandwidth_beside},
                  {"solve_floor_seconds", L.solve_floor_seconds}, {"local_bytes", L.local_bytes},
                  {"local_floor_seconds", L.local_floor_seconds}, {"limit_seconds", L.limit_seconds},
                  {"multiple", L.multiple}, {"multiple_without_anderson", L.multiple_without_anderson},
                  {"simplicial_multiple", L.simplicial_multiple}};
  }
  return j;
}

}  // namespace arapedit::bench
