// `arapedit session import --mesh M --sel F.sel [--def F.def] -o S.json`
// `arapedit session import --mesh M --dmat F.dmat -o S.json`
// `arapedit session export-constraints S.json -o C.txt`
// `arapedit session info S.json`
// `arapedit session relink S.json --mesh M [-o OUT.json]`
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli/commands.h"
#include "apps/cli/output_checks.h"
#include "session/saved_claim.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/number_parsing.h"
#include "geometry/file_reading.h"
#include "geometry/mesh_io.h"
#include "geometry/terminal_columns.h"
#include "session/constraints_file.h"
#include "session/dmat_import.h"
#include "session/sel_def_import.h"
#include "session/fnv1a_hash.h"
#include "session/session.h"

namespace arapedit::cli {
namespace {

struct SessionArguments {
  std::string mesh, sel, def, dmat, output, session;
};

void print_warnings(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

// A session or constraints output must not land on one of the command's inputs (a mesh replaced
// by JSON is lost), nor carry a mesh's extension (a mistyped -o, which would make it look like one).
void check_text_output(const std::string& command, const std::string& output, const std::vector<std::string>& inputs) {
  refuse_overwriting_inputs(command, output, inputs);
  const std::string ext = lower_case_extension(output);
  const bool writes_session = command == "session import" || command == "session relink";
  for (const auto& mesh_ext : supported_mesh_extensions())
    if (ext == mesh_ext)
      throw UsageError(command, command + ": -o " + output + " has a mesh's extension; this writes " +
                              (writes_session ? "a session (.json)" : "a constraints file (.txt)"));
  // The editor and render --session tell a session by its extension.
  if (writes_session && ext != ".json")
    throw UsageError(command, command + ": -o " + output + ": a session is JSON: name it *.json (the editor opens "
                            "sessions by that extension)");
  // A constraints file is text: over a session, a pose or a picture it would destroy it.
  if (command == "session export-constraints" && ext != ".txt")
    throw UsageError(command, command + ": -o " + output + ": a constraints file is text: name it *.txt (deform -c "
                            "reads it)");
  check_atomic_write_target(output);
}

// A name as the terminal should show it: control characters (an escape sequence, a bell, a NUL
// that would end the text, and the C1 controls U+0080..U+009F, which 8-bit terminals take as
// escapes) as \xNN or \uNNNN, the rest (UTF-8 included) as it is.
std::string terminal_text(const std::string& name) {
  std::string out;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    char escaped[8];
    if (c < 0x20 || c == 0x7f) {
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      out += escaped;
    } else if (c == 0xC2 && i + 1 < name.size() && static_cast<unsigned char>(name[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(name[i + 1]) <= 0x9F) {
      std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned char>(name[i + 1]));
      out += escaped;
      ++i;
    } else {
      out += name[i];
    }
  }
  return out;
}

void print_groups(const Session& s) {
  // Columns as wide as the longest name (up to a limit, past which that row alone is wider).
  constexpr std::size_t kWidest = 40;
  std::size_t width = 0;
  for (const auto& g : s.groups) width = std::max(width, std::min(terminal_columns(terminal_text(g.name)), kWidest));
  for (const auto& g : s.groups) {
    const std::string name = terminal_text(g.name);
    const std::string pad(width > terminal_columns(name) ? width - terminal_columns(name) : 0, ' ');
    std::printf("  %s%s %-7s %s\n", name.c_str(), pad.c_str(), to_string(g.role),
                count_text(static_cast<long long>(g.vertices.size()), "vertex", "vertices").c_str());
  }
}

void run_import(const SessionArguments& args) {
  if (args.sel.empty() == args.dmat.empty())
    throw UsageError("session import",
                     "session import: give exactly one of --sel F.sel (with optional --def F.def) or --dmat F.dmat");
  if (!args.def.empty() && args.sel.empty()) throw UsageError("session import", "session import: --def needs --sel");
  check_text_output("session import", args.output, {args.mesh, args.sel, args.def, args.dmat});
  MeshReadReport read_report;
  const Mesh mesh = read_mesh(args.mesh, &read_report);
  std::vector<std::string> warnings;
  for (const auto& w : read_report.warnings) warnings.push_back(args.mesh + ": " + w);
  if (!args.sel.empty() && args.def.empty()) {
    // The benchmark ships NAME.def beside NAME.sel (the editor reads it by itself): say so
    // rather than import the handle at rest without a word.
    std::filesystem::path def = args.sel;
    def.replace_extension(".def");
    std::error_code ec;
    if (std::filesystem::is_regular_file(def, ec))
      warnings.push_back(def.string() + " beside the selection was not read: the handle stays at rest (pass --def " +
                         def.string() + " for its transform)");
  }
  const Session session =
      args.sel.empty()
          ? import_dmat_selection(mesh, args.mesh, args.dmat, &warnings)
          : import_sel_def(mesh, args.mesh, args.sel,
                           args.def.empty() ? std::nullopt : std::optional<std::filesystem::path>(args.def), &warnings);
  print_warnings(warnings);
  // A session every solving command would refuse (a .def moving the handle a million mesh
  // sizes away) is not written: the transform's file is named now, not the session's later.
  try {
    (void)session_constraints(session, mesh.V);
  } catch (const InvalidInputError& e) {
    throw InvalidInputError((args.def.empty() ? args.sel.empty() ? args.dmat : args.sel : args.def) + ": " + e.what());
  }
  check_stdout_before_writing(args.output);
  save_session(args.output, session);
  std::printf("wrote %s: %s for %s (%s)\n", args.output.c_str(),
              count_text(static_cast<long long>(session.groups.size()), "group", "groups").c_str(), args.mesh.c_str(),
              describe(session.fingerprint).c_str());
  print_groups(session);
}

void run_export_constraints(const SessionArguments& args) {
  check_text_output("session export-constraints", args.output, {args.session});  // before a big mesh loads
  const LoadedSession loaded = open_session_with_mesh(args.session);
  print_warnings(loaded.warnings);
  check_text_output("session export-constraints", args.output,
                    {args.session, loaded.session.mesh_path.string(),
                     loaded.session.pose ? loaded.session.pose->path.string() : std::string()});
  const Constraints constraints = session_constraints(loaded.session, loaded.mesh.V, args.session);
  check_stdout_before_writing(args.output);
  write_constraints_file(args.output, constraints);
  std::printf("wrote %s: %s from %s\n", args.output.c_str(),
              count_text(static_cast<long long>(constraints.indices.size()), "constraint", "constraints").c_str(),
              count_text(static_cast<long long>(loaded.session.groups.size()), "group", "groups").c_str());
}

// The session's groups and settings onto `--mesh`: its mesh edited (a vertex nudged in another
// tool) or moved, with the same vertices in the same order, since the groups name vertices by
// index. The fingerprint becomes the new mesh's, so the session opens again; a pose saved for
// the old mesh is not carried over (its converged claim was about that mesh).
void run_relink(const SessionArguments& args) {
  const std::string output = args.output.empty() ? args.session : args.output;
  check_text_output("session relink", output, {args.mesh});  // over the session itself is the point: atomic
  std::vector<std::string> warnings;
  // Parsed, not loaded: the mesh the session names may be gone (moved), which is one reason to relink.
  Session s = read_session(args.session, &warnings);
  print_warnings(warnings);
  MeshReadReport report;
  const Mesh mesh = read_mesh(args.mesh, &report);
  for (const auto& w : report.warnings) std::fprintf(stderr, "warning: %s: %s\n", args.mesh.c_str(), w.c_str());
  const MeshFingerprint actual = fingerprint_of(mesh);
  std::error_code ec;
  if (actual == s.fingerprint && std::filesystem::equivalent(s.mesh_path, args.mesh, ec) && output == args.session) {
    std::printf("%s already names %s, which matches it: nothing to do\n", args.session.c_str(), args.mesh.c_str());
    return;
  }
  std::vector<std::string> relink_warnings;
  relink_session(s, args.mesh, actual, relink_warnings);
  print_warnings(relink_warnings);
  save_session(output, s);
  std::printf("relinked to %s (%s)\nwrote %s\n", args.mesh.c_str(), describe(actual).c_str(), output.c_str());
}

void run_info(const SessionArguments& args) {
  const LoadedSession loaded = open_session_with_mesh(args.session);
  print_warnings(loaded.warnings);
  const Session& s = loaded.session;
  std::printf("%s: mesh %s (%s, matches)\n", args.session.c_str(), s.mesh_path.string().c_str(),
              describe(s.fingerprint).c_str());
  std::printf("solver: %s energy, %s weights, up to %d iterations, tolerance %g, anderson %d\n",
              to_string(s.solver.energy).c_str(), to_string(s.solver.weights).c_str(), s.max_iterations, s.tolerance,
              s.anderson_history);
  if (s.pose) {
    std::printf("pose: %s (hash %s): %s\n", s.pose->path.string().c_str(), hex64(s.pose->hash).c_str(),
                loaded.pose ? "matches; deform --session and render --deformed start from it"
                            : "not used (see the warning); solves start from rest");
    // What the editor does with it on opening.
    // Checked as deform and render check it; a session they refuse cannot hold an answer.
    const std::string claim_problem = [&]() -> std::string {
      if (!loaded.pose || !s.pose->converged) return {};
      try {
        return saved_claim_problem(loaded.mesh, s.solver, session_constraints(s, loaded.mesh.V, args.session),
                                   *loaded.pose, s.pose->energy);
      } catch (const InvalidInputError& e) {
        return std::string("it cannot be checked (") + e.what() + ")";
      }
    }();
    if (!claim_problem.empty()) {
      std::printf("      claimed converged, but %s: the claim is ignored; deform --session and render --deformed "
                  "solve on from it\n",
                  claim_problem.c_str());
    } else if (loaded.pose && s.pose->converged) {
      std::string energy;
      if (std::isfinite(s.pose->energy)) {
        char text[48];
        std::snprintf(text, sizeof text, " (energy %.9g)", s.pose->energy);
        energy = text;
      }
      std::printf("      saved converged%s: the editor, deform --session and render --deformed show it as it is, "
                  "without solving on\n",
                  energy.c_str());
    } else if (loaded.pose) {
      std::printf("      not saved converged (mid-solve, at the iteration cap, or the session was edited since): "
                  "the editor solves on from it\n");
    }
  } else {
    std::printf("pose: none saved; solves start from rest\n");
  }
  std::printf("%s:\n", count_text(static_cast<long long>(s.groups.size()), "group", "groups").c_str());
  print_groups(s);
  // Last, after all it could show: groups the editor, deform and render refuse (a transform
  // that throws a vertex a million mesh sizes away) fail the check, as they fail those.
  (void)session_constraints(s, loaded.mesh.V, args.session);
}

}  // namespace

void add_session_command(CLI::App& app) {
  auto args = std::make_shared<SessionArguments>();
  CLI::App* cmd = app.add_subcommand("session", "Create and inspect session files (handle groups and settings)");
  cmd->require_subcommand(1);

  CLI::App* import = cmd->add_subcommand(
      "import", "Make a session from a benchmark selection (.sel [+ .def]) or a libigl .dmat selection");
  import->add_option("--mesh,-m", args->mesh, "The mesh the selection refers to (.obj, .off, .ply)")->required();
  auto* sel = import->add_option("--sel", args->sel, ".sel file: one status per vertex (0 fixed, 1 free, 2 handle)");
  import->add_option("--def", args->def, ".def file: the handle's 4x4 rigid transform")->needs(sel);
  import->add_option("--dmat", args->dmat, "libigl .dmat: per-vertex group id, -1 = free (ASCII or binary)")->excludes(sel);
  import->add_option("--output,-o", args->output, "Session file to write (.json)")->required();
  import->callback([args] { run_import(*args); });

  CLI::App* exp = cmd->add_subcommand(
      "export-constraints", "Write a session's current targets as a plain constraints file (K, then 'index x y z')");
  // The session is checked in the callbacks, which say how to name it ("session is required",
  // CLI11's own words, named no file and no command).
  exp->add_option("session", args->session, "Session file");
  exp->add_option("--output,-o", args->output, "Constraints file to write")->required();
  exp->callback([args] {
    if (args->session.empty())
      throw UsageError("session export-constraints",
                       "session export-constraints: name the session file: arapedit session export-constraints "
                       "S.json -o C.txt");
    run_export_constraints(*args);
  });

  CLI::App* info = cmd->add_subcommand("info", "Validate a session against its mesh and summarise it");
  info->add_option("session", args->session, "Session file");
  info->callback([args] {
    if (args->session.empty())
      throw UsageError("session info", "session info: name the session file: arapedit session info S.json");
    run_info(*args);
  });

  CLI::App* relink = cmd->add_subcommand(
      "relink", "Point a session at an edited or moved copy of its mesh (same vertices, same order): its "
                "fingerprint is taken anew, its groups and settings kept");
  relink->add_option("session", args->session, "Session file")->required();
  relink->add_option("--mesh,-m", args->mesh, "The mesh to link (.obj, .off, .ply)")->required();
  relink->add_option("--output,-o", args->output, "Session file to write (default: the session itself)");
  relink->callback([args] { run_relink(*args); });
}

}  // namespace arapedit::cli
