// arapedit: with a subcommand (deform, render, session, bench) it runs headless; with no
// arguments or a file path it opens the editor.
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli/commands.h"
#include "apps/cli/output_checks.h"
#include "apps/huge_pages.h"
#ifdef ARAPEDIT_HAS_EDITOR
#include "apps/editor/run_editor.h"
#endif

namespace {

bool is_subcommand(const std::string& word) {
  static const std::set<std::string> commands = {"deform", "render", "session", "bench"};
  return commands.count(word) > 0;
}

// A first word that is neither a subcommand nor something the editor could open: most likely a
// mistyped subcommand ("deforn"), better said so than answered by the editor (or, headless, by
// "cannot initialise GLFW").
bool looks_like_a_mistyped_subcommand(const std::string& word) {
  if (word.empty() || word[0] == '-') return false;
  std::error_code ec;
  if (std::filesystem::exists(word, ec)) return false;
  const std::string ext = arapedit::lower_case_extension(word);
  return ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".json";
}

// A usage error as every other error reads ("arapedit: error: ..."), with the status 2 a
// mistyped subcommand gets, instead of CLI11's bare message and codes 105–114. CLI11 checks
// required options before it complains of unknown ones: a mistyped option ("--ouput x") is
// then named itself rather than reported as the missing option it was meant to be.
int report_usage_error(const CLI::App& app, const CLI::ParseError& error) {
  const CLI::App* command = &app;
  std::string invocation = "arapedit";
  while (!command->get_subcommands().empty()) {
    command = command->get_subcommands().front();
    invocation += " " + command->get_name();
  }
  std::string message = error.what();
  const std::vector<std::string> unexpected = command->remaining();
  const bool lacks_subcommand = !command->get_subcommands({}).empty() && message.find("subcommand") != std::string::npos;
  if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr && lacks_subcommand) {
    std::string names;
    for (const CLI::App* sub : command->get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    const std::string given = unexpected.empty() ? std::string() : unexpected.front();
    message = (given.empty()           ? std::string("a subcommand is needed")
               : given.starts_with("-") ? "unknown option '" + given + "', and a subcommand is needed"
                                        : "unknown subcommand '" + given + "'") +
              " (" + invocation + " takes " + names + ")";
  } else if (dynamic_cast<const CLI::RequiredError*>(&error) != nullptr && !unexpected.empty()) {
    message = "unknown option or extra argument '" + unexpected.front() + "' (" + message + ")";
  } else if (dynamic_cast<const CLI::ExtrasError*>(&error) != nullptr && !unexpected.empty()) {
    // CLI11 lists them last first; the first one given is the one to name.
    message = "unknown option or extra argument '" + unexpected.front() + "'" +
              (unexpected.size() > 1 ? " (and " + std::to_string(unexpected.size() - 1) + " more after it)" : "");
  } else if (const auto at_most = message.find(": At Most 1 required but received ");
             dynamic_cast<const CLI::ArgumentMismatch*>(&error) != nullptr && at_most != std::string::npos) {
    const std::string times = message.substr(at_most + 34);
    message = message.substr(0, at_most) + ": given " + times + " times; it takes one value";
  }
  std::fprintf(stderr, "arapedit: error: %s\nRun '%s --help' for the options.\n", message.c_str(), invocation.c_str());
  return 2;
}

int run_cli(int argc, char** argv) {
  CLI::App app{"arapedit: As-Rigid-As-Possible mesh posing (editor and headless tools)"};
  app.require_subcommand(1);
  arapedit::cli::add_deform_command(app);
  arapedit::cli::add_render_command(app);
  arapedit::cli::add_session_command(app);
  arapedit::cli::add_bench_command(app);
#ifdef ARAPEDIT_HAS_EDITOR
  // The editor's options are read by hand before CLI11 sees argv (run_editor.cpp): list them.
  // After the subcommands, which would inherit the footer.
  app.footer(
      "Without a subcommand: the editor.\n"
      "  arapedit [MESH | SESSION.json] [--window WxH] [--msaa N] [--subdivide N] [--drag-triangles N]\n"
      "           [--autosave-seconds S] [--state-dir DIR] [--debug-status FILE]\n"
      "  (no file: the built-in cactus demo; Help > Mouse and keyboard in the editor lists the controls)");
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {  // an exit code only (bench peer-process said why already)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    return report_usage_error(app, e);
  } catch (const arapedit::cli::UsageError& e) {
    std::fflush(stdout);  // as for other errors: what was printed first comes first
    std::fprintf(stderr, "arapedit: error: %s\nRun 'arapedit %s --help' for the options.\n", e.what(),
                 e.command().c_str());
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which the atomic writers
  // report with the file's name, removing their temporary; the signal's default had killed the
  // process mid-write and left the temporary beside the output.
  std::signal(SIGXFSZ, SIG_IGN);
  arapedit::reexec_with_huge_pages(argv);
  try {
    if (argc >= 2 && (is_subcommand(argv[1]) || std::string(argv[1]) == "--help" ||
                      std::string(argv[1]) == "-h")) {
      const int status = run_cli(argc, argv);
      // A report lost on stdout is a failure of the command, not a success.
      if (const std::string error = arapedit::cli::stdout_write_error(); !error.empty()) {
        std::fprintf(stderr, "arapedit: error: %s\n", error.c_str());
        return 1;
      }
      return status;
    }
    if (argc >= 2 && looks_like_a_mistyped_subcommand(argv[1])) {
      std::fprintf(stderr,
                   "arapedit: error: unknown subcommand '%s' (deform, render, session, bench), and no such file "
                   "to open in the editor (.obj, .off, .ply or a session .json)\n",
                   argv[1]);
      return 2;
    }
#ifdef ARAPEDIT_HAS_EDITOR
    std::optional<std::filesystem::path> file;
    if (argc >= 2) file = argv[1];
    return arapedit::editor::run_editor(file, argc, argv);
#else
    std::fprintf(stderr, "arapedit: error: this build has no editor (ARAPEDIT_BUILD_GUI=OFF); use a subcommand: deform, render, session, bench\n");
    return 2;
#endif
  } catch (const std::exception& e) {
    std::fflush(stdout);  // what the command printed before failing comes first, also when piped
    std::fprintf(stderr, "arapedit: error: %s\n", e.what());
    return 1;
  }
}
