// `arapedit deform MESH --constraints FILE -o OUT [--iterations N] [--tolerance T]`
// `arapedit deform --session S.json -o OUT`
// (plus energy options; `--ring-radius-auto FRACTION` estimates a per-vertex r-ring radius)
#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/commands.h"
#include "apps/cli/option_checks.h"
#include "apps/cli/output_checks.h"
#include "session/saved_claim.h"
#include "geometry/errors.h"
#include "geometry/mesh_io.h"
#include "geometry/mesh_normals.h"
#include "geometry/number_parsing.h"
#include "session/constraints_file.h"
#include "session/session.h"
#include "solver/arap_solver.h"
#include "solver/energies/ring_radius_estimate.h"

namespace arapedit::cli {
namespace {

struct DeformArguments {
  std::string mesh;
  std::string constraints;
  std::string session;
  std::string output;
  int iterations = 200;
  double tolerance = 1e-4;
  std::string energy = "spokes";
  std::string weights = "clamped";
  int anderson = 0;
  int threads = 2;
  double sr_alpha = 0.02;
  int ring_radius = 2;
  double ring_radius_auto = 0.0;  ///< > 0: estimate r per vertex for this fraction of the diagonal
  int ring_radius_max = 8;
  double lambda = 10.0;
  bool quiet = false;
  bool from_rest = false;  ///< ignore a session's saved pose
  // Which options the user gave explicitly: they override a session's settings.
  bool given_iterations = false, given_tolerance = false, given_energy = false, given_weights = false,
       given_anderson = false, given_sr_alpha = false, given_ring_radius = false, given_lambda = false,
       given_ring_radius_auto = false, given_ring_radius_max = false;
};

void print_precompute(const PrecomputeReport& r) {
  std::printf("mesh: %d vertices, %d edges; %d negative cotan weights clamped, %d degenerate triangles\n",
              r.num_vertices, r.num_edges, r.clamped_weights, r.degenerate_triangles);
  if (r.unreferenced_vertices > 0 || r.unconstrained_components > 0)
    std::printf("note: %s; %s without a constrained vertex held rigid at rest (%s held)\n",
                count_text(r.unreferenced_vertices, "unreferenced vertex", "unreferenced vertices").c_str(),
                count_text(r.unconstrained_components, "component", "components").c_str(), count_text(r.held_vertices, "vertex", "vertices").c_str());
  std::printf("precompute: reorder %.3f s, weights %.3f s, matrix %.3f s, analysis %.3f s (beside the weights),"
              " factorization %.3f s (%s, %lld non-zeros, %d of %d vertices free: the others constrained or held)\n",
              r.reorder_seconds, r.weights_seconds, r.matrix_seconds, r.analysis_seconds, r.factor_seconds,
              r.factorization.c_str(), r.factor_nonzeros, r.free_vertices, r.num_vertices);
}

// An energy's own parameter given for another energy would be ignored without a word: a
// mistake (the option or the energy mistyped) better named than solved around.
void refuse_options_of_other_energies(const DeformArguments& args, EnergyVariant energy) {
  const auto refuse = [&](const char* option, EnergyVariant owner) {
    throw UsageError("deform", "deform: " + std::string(option) + " applies to --energy " + to_string(owner) +
                            " only; the energy is " + to_string(energy));
  };
  if (args.given_sr_alpha && energy != EnergyVariant::sr_arap) refuse("--sr-alpha", EnergyVariant::sr_arap);
  if (args.given_ring_radius && energy != EnergyVariant::r_ring) refuse("--ring-radius", EnergyVariant::r_ring);
  if (args.given_lambda && energy != EnergyVariant::material) refuse("--lambda", EnergyVariant::material);
}

void write_deformed(const std::string& output, const Mesh& mesh, const Eigen::MatrixX3d& positions) {
  Mesh out = mesh;
  out.V = positions;
  recompute_normals(out);  // the file's describe the rest shape
  for (const std::string& lost : what_write_mesh_drops(output, out))
    std::fprintf(stderr, "warning: %s: drops the %s\n", output.c_str(), lost.c_str());
  check_stdout_before_writing(output);
  write_mesh(output, out);
  std::printf("wrote %s\n", output.c_str());
}

void run_deform(const DeformArguments& args) {
  if (args.session.empty() == args.mesh.empty())
    throw UsageError("deform", "deform: give either MESH with --constraints FILE, or --session S.json");
  if (args.from_rest && args.session.empty()) throw UsageError("deform", "deform: --from-rest needs --session S.json");
  if (!args.session.empty() && !args.constraints.empty())
    throw UsageError("deform", "deform: --constraints and --session exclude each other");
  if (args.session.empty() && args.constraints.empty())
    throw UsageError("deform", "deform: --constraints FILE is required with MESH");
  if (args.given_ring_radius && args.given_ring_radius_auto)
    throw UsageError("deform", "deform: --ring-radius and --ring-radius-auto exclude each other (one r for every "
                            "vertex, or an estimate per vertex)");
  if (args.given_ring_radius_max && !args.given_ring_radius_auto)
    throw UsageError("deform", "deform: --ring-radius-max bounds --ring-radius-auto's estimate; give both");
  const std::vector<std::string>& mesh_extensions = supported_mesh_extensions();
  if (std::find(mesh_extensions.begin(), mesh_extensions.end(), lower_case_extension(args.output)) == mesh_extensions.end())
    throw UsageError("deform", args.output + ": deform writes a mesh: name the output *.obj, *.off or *.ply");
  check_mesh_output_path(args.output);  // before the solve it would waste
  // Named values too, before any file is read.
  const bool energy_named = args.given_energy || args.session.empty();
  EnergyVariant named_energy = EnergyVariant::spokes;
  try {
    if (energy_named) named_energy = energy_variant_from_string(args.energy);
  } catch (const InvalidInputError& e) {
    throw UsageError("deform", std::string("--energy: ") + e.what());
  }
  // The estimate only means something to the r-ring energy: without a session it selects it
  // unless told otherwise; a session's own energy is checked once it is read.
  if (args.given_ring_radius_auto && !args.given_energy && args.session.empty()) named_energy = EnergyVariant::r_ring;
  if (args.given_ring_radius_auto && energy_named && named_energy != EnergyVariant::r_ring)
    throw UsageError("deform", "deform: --ring-radius-auto needs --energy r-ring, got --energy " + args.energy);
  if (energy_named) refuse_options_of_other_energies(args, named_energy);
  const bool weights_named = args.given_weights || args.session.empty();
  WeightPolicy named_weights = WeightPolicy::clamped;
  try {
    if (weights_named) named_weights = weight_policy_from_string(args.weights);
  } catch (const InvalidInputError& e) {
    throw UsageError("deform", std::string("--weights: ") + e.what());
  }

  Mesh mesh;
  Constraints constraints;
  SolverSettings settings;
  SolveOptions options;
  std::optional<Eigen::MatrixX3d> start_pose;  // a session's saved pose: what the editor showed
  std::optional<double> saved_answer;            // its energy (NaN: unknown) when saved converged
  if (!args.session.empty()) {
    LoadedSession loaded = open_session_with_mesh(args.session);
    for (const auto& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    mesh = std::move(loaded.mesh);
    refuse_overwriting_inputs("deform", args.output,
                              {args.session, loaded.session.mesh_path.string(),
                               loaded.session.pose ? loaded.session.pose->path.string() : std::string()});
    constraints = session_constraints(loaded.session, mesh.V, args.session);
    settings = loaded.session.solver;
    options = session_solve_options(loaded.session);
    if (loaded.pose && !args.from_rest) {
      start_pose = std::move(loaded.pose);
      if (loaded.session.pose->converged) saved_answer = loaded.session.pose->energy;
    }
  } else {
    refuse_overwriting_inputs("deform", args.output, {args.mesh, args.constraints});
    MeshReadReport read_report;
    mesh = read_mesh(args.mesh, &read_report);
    for (const auto& w : read_report.warnings) std::fprintf(stderr, "warning: %s: %s\n", args.mesh.c_str(), w.c_str());
    std::vector<int> lines;
    constraints = read_constraints_file(args.constraints, mesh.num_vertices(), &lines);
    refuse_far_targets(constraints, lines, mesh.V, args.constraints);
    options.max_iterations = args.iterations;
    options.relative_tolerance = args.tolerance;
  }
  if (constraints.indices.empty()) {
    // Not an error (a file of "0" is well formed), but nothing will move: said, so an empty
    // export or a session of no groups is not mistaken for a solved pose.
    std::fprintf(stderr, "warning: %s: no constraints: nothing moves, and %s is written %s\n",
                 (args.session.empty() ? args.constraints : args.session).c_str(), args.output.c_str(),
                 start_pose ? "in the saved pose" : "as the rest mesh");
  }
  if (energy_named) settings.energy = named_energy;
  // The session's energy, when not named: its options given for another energy are refused
  // as above, not solved around (--ring-radius-auto had replaced a material session's energy).
  if (args.given_ring_radius_auto && settings.energy != EnergyVariant::r_ring)
    throw UsageError("deform", "deform: --ring-radius-auto needs --energy r-ring; " + args.session +
                                   "'s energy is " + to_string(settings.energy) + " (add --energy r-ring to override it)");
  refuse_options_of_other_energies(args, settings.energy);
  if (args.given_ring_radius_auto) {
    const auto t0 = std::chrono::steady_clock::now();
    const RingRadiusEstimate e = [&] {
      try {
        return estimate_ring_radius(mesh, args.ring_radius_auto, args.ring_radius_max);
      } catch (const InvalidInputError& error) {
        throw InvalidInputError((args.session.empty() ? args.mesh : args.session + " (its mesh)") + ": " + error.what());
      }
    }();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    settings.vertex_ring_radius = e.radius;
    // Over the vertices triangles use: the others' r means nothing.
    const std::vector<char> used = vertices_in_triangles(mesh.num_vertices(), mesh.F);
    long long sum = 0, count = 0;
    int low = std::numeric_limits<int>::max(), high = 0;
    for (std::size_t v = 0; v < e.radius.size(); ++v) {
      if (!used[v]) continue;
      sum += e.radius[v];
      ++count;
      low = std::min(low, e.radius[v]);
      high = std::max(high, e.radius[v]);
    }
    std::printf("ring radius estimate: target %.6g (%.4g of the diagonal), r %d..%d, mean %.2f (%.3f s)\n",
                e.target_length, args.ring_radius_auto, count > 0 ? low : 0, high,
                count > 0 ? static_cast<double>(sum) / static_cast<double>(count) : 0.0, seconds);
  }
  if (weights_named) settings.weights = named_weights;
  if (args.given_iterations) options.max_iterations = args.iterations;
  if (args.given_tolerance) options.relative_tolerance = args.tolerance;
  if (args.given_anderson || args.session.empty()) options.anderson_history = args.anderson;
  if (args.given_sr_alpha) settings.sr_alpha = args.sr_alpha;
  if (args.given_ring_radius) settings.ring_radius = args.ring_radius;
  if (args.given_lambda) settings.material_lambda = args.lambda;
  settings.threads = args.threads;
  if (options.anderson_history > 0 && !anderson_applies_to(settings.energy))
    std::fprintf(stderr, "note: Anderson acceleration is not used with --energy %s (it took the same iterations "
                 "for 1.6x the time): plain iterations\n", to_string(settings.energy).c_str());
  if (!args.quiet) {
    options.on_iteration = [](const IterationReport& it, const IteratePositions&) {
      std::printf("iteration %3d  energy %.9e  local %.2f ms  anderson %.2f ms  rhs %.2f ms  solve %.2f ms%s\n",
                  it.iteration, it.energy, 1e3 * it.local_seconds, 1e3 * it.anderson_seconds, 1e3 * it.rhs_seconds,
                  1e3 * it.solve_seconds, it.accelerated ? "  (anderson)" : "");
      return true;
    };
  }
  // A pose saved converged for this very session is its answer (the editor shows it as it is):
  // written as it is, so the file is what the editor showed. Solving on from it would move it
  // for SR-ARAP and the material energy, whose per-cell state the pose does not hold. Any
  // option that changes the question asks for a solve.
  const bool question_changed = args.given_energy || args.given_weights || args.given_iterations ||
                                args.given_tolerance || args.given_anderson || args.given_sr_alpha ||
                                args.given_ring_radius || args.given_ring_radius_auto || args.given_lambda;
  std::optional<ArapSolver> built;
  try {
    built.emplace(mesh, settings);
  } catch (const InvalidInputError& e) {
    // The solver names the mesh "mesh": here it has a file name.
    const std::string message = e.what();
    const std::string file = args.session.empty() ? args.mesh : args.session + " (its mesh)";
    throw InvalidInputError(message.starts_with("mesh: ") ? file + ": " + message.substr(6) : message);
  }
  ArapSolver& solver = *built;
  // The claim's energy check and a solve, when the claim fails, share the one precompute.
  if (saved_answer && start_pose && !question_changed) {
    if (const std::string problem = saved_claim_problem(solver, constraints, *start_pose, *saved_answer);
        !problem.empty()) {
      std::fprintf(stderr, "warning: %s\n", ignored_claim_warning(args.session, problem).c_str());
    } else {
      std::printf("start: the session's saved pose, saved converged: written as it is, without iterating "
                  "(--from-rest or a solver option solves)\n");
      if (std::isfinite(*saved_answer))
        std::printf("converged (saved) after 0 iterations: energy %.9e\n", *saved_answer);
      else
        std::printf("converged (saved) after 0 iterations\n");
      write_deformed(args.output, mesh, *start_pose);
      return;
    }
  }
  solver.set_constrained_vertices(constraints.indices);
  print_precompute(solver.report());
  if (start_pose) std::printf("start: the session's saved pose (--from-rest: the rest pose)\n");
  const SolveResult result = solver.solve(constraints.targets, start_pose ? &*start_pose : nullptr, options);
  if (result.status == SolveStatus::no_free_vertices)
    std::printf("%s: energy %.9e\n", to_string(result.status), result.energy);
  else
    std::printf("%s after %s: energy %.9e (initial %.9e); local %.3f s, anderson %.3f s, rhs %.3f s, solve %.3f s\n",
                to_string(result.status), count_text(result.iterations, "iteration", "iterations").c_str(),
                result.energy, result.initial_energy, result.local_seconds, result.anderson_seconds,
                result.rhs_seconds, result.solve_seconds);

  write_deformed(args.output, mesh, result.positions);
}

}  // namespace

void add_deform_command(CLI::App& app) {
  auto args = std::make_shared<DeformArguments>();
  CLI::App* cmd = app.add_subcommand("deform", "Deform a mesh with ARAP to meet vertex constraints");
  cmd->add_option("mesh", args->mesh, "Mesh to deform (.obj, .off, .ply)");
  cmd->add_option("--constraints,-c", args->constraints,
                  "Constraints file: K, then K lines 'vertex_index x y z' (0-based)");
  cmd->add_option("--session,-s", args->session, "Session file (handle groups and settings)");
  cmd->add_flag("--from-rest", args->from_rest,
                "With --session: solve from the rest pose (Algorithm 1), not from the pose the session was saved with");
  cmd->add_option("--output,-o", args->output, "Output mesh (.obj, .off, .ply)")->required();
  cmd->add_option("--iterations,-n", args->iterations, "Maximum iterations (default 200)")->check(integer_in(0));
  cmd->add_option("--tolerance,-t", args->tolerance, "Relative energy change to stop at (default 1e-4)")
      ->check(finite_number_above(0.0, false));
  cmd->add_option("--energy", args->energy, "Energy: spokes, spokes-rims, sr-arap, r-ring, material");
  cmd->add_option("--weights", args->weights, "Cotan weight policy: clamped (default) or raw");
  cmd->add_option("--anderson", args->anderson, "Anderson acceleration history (default 0 = off)")
      ->check(integer_in(0, kMaxAndersonHistory));
  cmd->add_option("--sr-alpha", args->sr_alpha,
                  "SR-ARAP rotation smoothness alpha in [0, 1e6] (x area / valence; default 0.02)")
      ->check(finite_number_in(0.0, false, kMaxSrAlpha));
  cmd->add_option("--ring-radius", args->ring_radius, "r-ring cell radius r in [1, 32] (default 2; 1 = spokes)")
      ->check(integer_in(1, kMaxRingRadius));
  cmd->add_option("--ring-radius-auto", args->ring_radius_auto,
                  "Estimate a per-vertex r-ring radius whose rings reach FRACTION (0..1] of the triangles' "
                  "bounding-box diagonal (selects --energy r-ring unless another is named; a session's "
                  "energy must be r-ring)")
      ->check(fraction_in_unit_interval());
  cmd->add_option("--ring-radius-max", args->ring_radius_max, "Largest r --ring-radius-auto gives (default 8)")
      ->check(integer_in(1, kMaxEstimatedRingRadius));
  cmd->add_option("--lambda", args->lambda,
                  "Material penalty lambda in (0, 1e12], relative to each cell's rest energy (default 10; 1e8 is ARAP)")
      ->check(finite_number_in(0.0, true, kMaxMaterialLambda));
  cmd->add_option("--threads", args->threads, "Solver threads (default 2)")->check(integer_in(1, 1024));
  cmd->add_flag("--quiet,-q", args->quiet, "Do not print per-iteration lines");
  cmd->callback([args, cmd] {
    args->given_iterations = cmd->count("--iterations") > 0;
    args->given_tolerance = cmd->count("--tolerance") > 0;
    args->given_energy = cmd->count("--energy") > 0;
    args->given_weights = cmd->count("--weights") > 0;
    args->given_anderson = cmd->count("--anderson") > 0;
    args->given_sr_alpha = cmd->count("--sr-alpha") > 0;
    args->given_ring_radius = cmd->count("--ring-radius") > 0;
    args->given_lambda = cmd->count("--lambda") > 0;
    args->given_ring_radius_auto = cmd->count("--ring-radius-auto") > 0;
    args->given_ring_radius_max = cmd->count("--ring-radius-max") > 0;
    run_deform(*args);
  });
}

}  // namespace arapedit::cli
