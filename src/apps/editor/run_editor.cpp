// The canonical Dear ImGui GLFW/OpenGL3 loop around EditorApp: poll (or wait when idle) →
// skip while iconified → new frame → panels and input → scene → ImGui → swap.
#include "apps/editor/run_editor.h"

#include <signal.h>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "apps/editor/editor_app.h"
#include "apps/editor/quick_input_events.h"
#include "apps/editor/ui_font.h"
#include "geometry/number_parsing.h"
#include "render/context/glfw_context.h"
#include "render/gl_functions.h"

#ifndef ARAPEDIT_ASSETS_DIR
#define ARAPEDIT_ASSETS_DIR ""
#endif

namespace arapedit::editor {

namespace {

// The signal that asked the editor to end (SIGTERM, SIGINT, SIGHUP), 0 for none. The handler only
// records it (a lock-free atomic: safe in a handler, on whichever thread it runs); the frame loop,
// which wakes at least every 2 s, quits. One-shot (SA_RESETHAND): a second signal ends the
// process at once, should the quit itself hang (a huge file's reader cannot be interrupted).
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void record_stop_signal(int signal_number) { g_stop_signal.store(signal_number, std::memory_order_relaxed); }

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  for (const int signal_number : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(signal_number, &action, nullptr);
}

const char* stop_signal_name(int signal_number) {
  return signal_number == SIGTERM ? "SIGTERM" : signal_number == SIGINT ? "SIGINT" : "SIGHUP";
}

struct LaunchOptions {
  EditorOptions editor;
  int width = 1600, height = 1000;
  bool window_given = false;
  int samples = -1;  ///< MSAA samples; −1: 4 on GPUs, none on software rasterisers
};

/// The whole of `text` as an integer in [low, high] ("4x" is not 4).
bool integer_in(const std::string& text, int low, int high, int& out) {
  std::int64_t value = 0;
  if (!parse_int(text, value) || value < low || value > high) return false;
  out = static_cast<int>(value);
  return true;
}

/// Parses the editor's own flags; returns an error message or empty.
std::string parse_arguments(int argc, char** argv, LaunchOptions& out) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(std::string(name) + " needs a value");
      return argv[++i];
    };
    try {
      if (arg == "--debug-status") {
        out.editor.debug_status = value("--debug-status");
      } else if (arg == "--state-dir") {
        out.editor.state_dir = value("--state-dir");
      } else if (arg == "--window") {
        const std::string v = value("--window");
        const std::size_t x = v.find('x');
        const bool whole = x != std::string::npos &&
                           integer_in(v.substr(0, x), EditorApp::kMinWindowWidth, 65536, out.width) &&
                           integer_in(v.substr(x + 1), EditorApp::kMinWindowHeight, 65536, out.height);
        if (!whole) {
          return "--window expects WIDTHxHEIGHT (at least " + std::to_string(EditorApp::kMinWindowWidth) + "x" +
                 std::to_string(EditorApp::kMinWindowHeight) + "), got '" + v + "'";
        }
        out.window_given = true;
      } else if (arg == "--msaa") {
        const std::string v = value("--msaa");
        if (!integer_in(v, 0, 16, out.samples)) return "--msaa expects an integer in 0..16, got '" + v + "'";
      } else if (arg == "--subdivide") {
        const std::string v = value("--subdivide");
        if (!integer_in(v, 0, 4, out.editor.subdivide)) return "--subdivide expects an integer in 0..4, got '" + v + "'";
      } else if (arg == "--drag-triangles") {
        const std::string v = value("--drag-triangles");
        if (!integer_in(v, 0, std::numeric_limits<int>::max(), out.editor.drag_triangles))
          return "--drag-triangles expects a count >= 0 (0: always draw every triangle), got '" + v + "'";
      } else if (arg == "--autosave-seconds") {
        double s = 0.0;
        // Bounded so that the interval's milliseconds fit (inf or 1e300 overflowed the cast).
        if (parse_double(value("--autosave-seconds"), s) != NumberStatus::ok || !(s > 0.0) || s > 86400.0)
          return "--autosave-seconds expects a number of seconds in (0, 86400]";
        out.editor.autosave_interval = std::chrono::milliseconds(std::max(1LL, std::llround(s * 1000.0)));
      } else if (!arg.empty() && arg[0] == '-') {
        return "unknown editor option '" + arg +
               "' (known: --debug-status FILE, --state-dir DIR, --window WxH, --subdivide N, "
               "--autosave-seconds S, --msaa N, --drag-triangles N)";
      } else if (!out.editor.file) {
        out.editor.file = arg;
      } else {
        return "more than one file given: '" + out.editor.file->string() + "' and '" + arg + "'";
      }
    } catch (const std::exception& e) {
      return arg + ": " + e.what();
    }
  }
  return {};
}

void drop_callback(GLFWwindow* window, int count, const char** paths) {
  auto* app = static_cast<EditorApp*>(glfwGetWindowUserPointer(window));
  if (app == nullptr) return;
  std::vector<std::filesystem::path> files;
  for (int i = 0; i < count; ++i) files.emplace_back(paths[i]);
  app->drop_files(files);
}

// ARAPEDIT_TRACE_INPUT=1 prints the key events GLFW delivers (ImGui's backend chains to it;
// releases held back by quick_input_events print when they are passed on).
void trace_key(GLFWwindow*, int key, int scancode, int action, int mods) {
  std::fprintf(stderr, "arapedit: key %d scancode %d action %d mods %d\n", key, scancode, action, mods);
}

void setup_style(float scale) {
  ImGuiStyle& style = ImGui::GetStyle();
  ImGui::StyleColorsDark();
  style.WindowRounding = 0.0f;
  style.FrameRounding = 3.0f;
  style.GrabRounding = 3.0f;
  style.PopupRounding = 4.0f;
  style.WindowBorderSize = 0.0f;
  style.FramePadding = ImVec2(6, 3);
  style.ItemSpacing = ImVec2(7, 5);
  ImVec4* c = style.Colors;
  // Opaque: the scene is drawn only between the panels (SceneStyle::visible_region).
  c[ImGuiCol_WindowBg] = ImVec4(0.13f, 0.14f, 0.16f, 1.0f);
  c[ImGuiCol_PopupBg] = ImVec4(0.15f, 0.16f, 0.18f, 0.98f);
  c[ImGuiCol_Header] = ImVec4(0.24f, 0.34f, 0.50f, 0.75f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.30f, 0.44f, 0.66f, 0.85f);
  c[ImGuiCol_HeaderActive] = ImVec4(0.32f, 0.50f, 0.76f, 1.00f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.11f, 0.12f, 0.14f, 1.0f);
  style.ScaleAllSizes(scale);
}

}  // namespace

int run_editor(const std::optional<std::filesystem::path>& file, int argc, char** argv) {
  (void)file;  // argv is parsed here: the first argument may be an editor flag
  LaunchOptions launch;
  if (const std::string error = parse_arguments(argc, argv, launch); !error.empty()) {
    std::fprintf(stderr, "arapedit: error: %s\n", error.c_str());
    return 2;
  }
  launch.editor.assets_dir = ARAPEDIT_ASSETS_DIR;
  try {
    if (!glfwInit()) {
      // The file named is checked too: with a display its error would have been the first thing
      // the editor said, and it is the likelier mistake.
      std::error_code ec;
      const bool file_missing = launch.editor.file && !std::filesystem::exists(*launch.editor.file, ec) && !ec;
      std::fprintf(stderr,
                   "arapedit: error: cannot initialise GLFW (no display? use a subcommand for headless work: deform, "
                   "render, session, bench)%s%s%s\n",
                   file_missing ? "; and " : "", file_missing ? launch.editor.file->string().c_str() : "",
                   file_missing ? " does not exist" : "");
      return 1;
    }
    if (!launch.window_given) {
      // Fit the default size into the screen's work area.
      if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
        int x = 0, y = 0, w = 0, h = 0;
        glfwGetMonitorWorkarea(monitor, &x, &y, &w, &h);
        if (w > 0 && h > 0) {
          launch.width = std::min(launch.width, w);
          launch.height = std::min(launch.height, h);
        }
      }
    }
    GlfwContext::Options window_options;
    window_options.width = launch.width;
    window_options.height = launch.height;
    window_options.title = "arapedit";
    // Multisampling costs a software rasteriser (llvmpipe under Xvfb) several times the frame
    // time; with no way to ask which driver we get before creating the context, honour the
    // usual software-GL switches and --msaa.
    const char* software = std::getenv("LIBGL_ALWAYS_SOFTWARE");
    const bool is_software = (software != nullptr && *software == '1') || std::getenv("XVFB_RUN") != nullptr;
    window_options.samples = launch.samples >= 0 ? launch.samples : (is_software ? 0 : 4);
    window_options.vsync = true;
    auto context = std::make_unique<GlfwContext>(window_options);
    if (launch.samples < 0 && window_options.samples > 0) {
      // The driver is known only now: on a software rasteriser (llvmpipe, softpipe — e.g. any
      // Xvfb display), 4x MSAA multiplies the per-pixel cost; start again without it.
      GlFunctions probe(GlfwContext::proc_loader());
      const auto* name = reinterpret_cast<const char*>(probe.GetString(GL_RENDERER));
      const std::string renderer = name != nullptr ? name : "";
      if (renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos ||
          renderer.find("Software") != std::string::npos) {
        context.reset();
        window_options.samples = 0;
        context = std::make_unique<GlfwContext>(window_options);
      }
    }
    GLFWwindow* window = context->window();
    // Smaller, the side panels would leave no 3D view (at 500x400 they overlapped).
    glfwSetWindowSizeLimits(window, EditorApp::kMinWindowWidth, EditorApp::kMinWindowHeight, GLFW_DONT_CARE,
                            GLFW_DONT_CARE);
    GlFunctions gl(GlfwContext::proc_loader());
    if (const char* trace = std::getenv("ARAPEDIT_TRACE_INPUT"); trace != nullptr && *trace == '1') {
      const auto* name = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
      std::fprintf(stderr, "arapedit: OpenGL renderer %s, %d MSAA samples requested\n", name ? name : "?",
                   window_options.samples);
    }

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // the layout is fixed; nothing to remember
    // A click on a number field (Translate, Rotate, Pivot) types into it, as in Blender; a drag
    // still scrubs it. Without this only a double-click typed, and the keys meant for the field
    // went to the viewport's shortcuts.
    io.ConfigDragClickToInputText = true;
    float xscale = 1.0f, yscale = 1.0f;
    glfwGetWindowContentScale(window, &xscale, &yscale);
    const float scale = std::max(1.0f, xscale);
    setup_style(scale);
    UiFont ui_font(15.0f * scale);
    if (const char* trace = std::getenv("ARAPEDIT_TRACE_INPUT"); trace != nullptr && *trace == '1') {
      glfwSetKeyCallback(window, trace_key);  // before the backend, which chains to it
      launch.editor.trace_input = true;
    }
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    install_quick_input_events(window);
    ImGui_ImplOpenGL3_Init("#version 330");

    int exit_code = 0;
    {
      auto app = std::make_unique<EditorApp>(window, gl, launch.editor);
      glfwSetWindowUserPointer(window, app.get());
      glfwSetDropCallback(window, drop_callback);
      using Clock = std::chrono::steady_clock;
      const auto min_frame = std::chrono::microseconds(1000000 / 60);
      int quiet_frames = 0;
      double last_frame_seconds = 0.0;  // update to swap, without the wait for events
      install_stop_signal_handlers();
      while (!app->quit_confirmed()) {
        if (const int stop = g_stop_signal.load(std::memory_order_relaxed); stop != 0) {
          app->quit_on_signal(stop_signal_name(stop));
          break;
        }
        const auto frame_start = Clock::now();
        // Poll while anything moves; otherwise sleep until input (near 0% CPU at rest), waking
        // when a timer the app shows or runs is due (EditorApp::idle_wait_seconds).
        const EditorApp::FramePace pace = app->frame_pace();
        if (quiet_frames > 4 && pace != EditorApp::FramePace::interactive) {
          // While a file loads or a factorization runs, a few frames a second keep its progress
          // moving and leave the reader or factorizer the CPU a free-running loop would take:
          // at most a quarter of it, however long a frame takes (0.4 s on 5.5M triangles).
          glfwWaitEventsTimeout(pace == EditorApp::FramePace::background ? std::max(0.1, 3.0 * last_frame_seconds)
                                                                          : app->idle_wait_seconds());
        } else {
          glfwPollEvents();
        }
        if (glfwWindowShouldClose(window)) {
          glfwSetWindowShouldClose(window, GLFW_FALSE);
          app->request_quit();
        }
        if (glfwGetWindowAttrib(window, GLFW_ICONIFIED) != 0) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
          continue;
        }
        // Glyphs for the names and paths on screen that the atlas lacks (a group named 右腕),
        // added between frames: the frame after the text appears draws them.
        app->for_each_shown_text([&](std::string_view text) { ui_font.note_text(text); });
        ui_font.rebuild_if_needed();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        const auto t0 = Clock::now();
        app->update();
        ImGui::Render();
        // After the frame has ended: ImGui checks that the modifiers did not change within it.
        quick_input_events_frame_done();
        const auto t1 = Clock::now();
        app->render();
        const auto t2 = Clock::now();
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        const auto t3 = Clock::now();
        glfwSwapBuffers(window);
        const auto t4 = Clock::now();
        last_frame_seconds = std::chrono::duration<double>(t4 - t0).count();
        {
          auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
          app->note_frame_phases(ms(t1 - t0), ms(t2 - t1), ms(t3 - t2), ms(t4 - t3));
        }
        if (launch.editor.trace_input) {
          auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
          std::fprintf(stderr, "arapedit: wait %.1f update %.1f scene %.1f imgui %.1f swap %.1f ms\n",
                       ms(t0 - frame_start), ms(t1 - t0), ms(t2 - t1), ms(t3 - t2), ms(t4 - t3));
        }

        const bool input = io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f || io.MouseWheel != 0.0f ||
                           ImGui::IsAnyMouseDown() || io.InputQueueCharacters.Size > 0 ||
                           ImGui::IsAnyItemActive();
        bool key_down = false;
        for (bool k : io.KeysDown) key_down = key_down || k;
        quiet_frames = input || key_down || quick_input_events_pending() ? 0 : quiet_frames + 1;
        const auto spent = Clock::now() - frame_start;
        if (spent < min_frame) std::this_thread::sleep_for(min_frame - spent);
      }
      glfwSetWindowUserPointer(window, nullptr);
      // Quitting while a file loads: the reader cannot be interrupted mid-file and the app's
      // destructor waits for it, so the window goes first and the wait is not a frozen window.
      glfwHideWindow(window);
    }  // the app (and its GL objects) goes before the ImGui backends and the context

    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    return exit_code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arapedit: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace arapedit::editor
