#include "apps/editor/quick_key_events.h"

#include <algorithm>
#include <vector>

#include <backends/imgui_impl_glfw.h>

namespace arapedit::editor {

namespace {

struct KeyEvent {
  GLFWwindow* window;
  int key, scancode, action, mods;
};

// Keys pressed (and passed on) since the last frame, and the events held back from it.
std::vector<int> g_pressed_since_frame;
std::vector<KeyEvent> g_held;

void deliver(const KeyEvent& e) {
  const bool key_waits = std::any_of(g_held.begin(), g_held.end(), [&](const KeyEvent& h) { return h.key == e.key; });
  // Any release while a press is unseen waits: the key itself, and a modifier let go after it
  // (Ctrl, g, release g, release Ctrl split across two frames must still read as Ctrl+G).
  if (key_waits || (e.action == GLFW_RELEASE && !g_pressed_since_frame.empty())) {
    g_held.push_back(e);  // keeps this key's events in order behind the held release
    return;
  }
  if (e.action == GLFW_PRESS) g_pressed_since_frame.push_back(e.key);
  ImGui_ImplGlfw_KeyCallback(e.window, e.key, e.scancode, e.action, e.mods);
}

void key_callback(GLFWwindow* window, int key, int scancode, int action, int mods) {
  deliver({window, key, scancode, action, mods});
}

}  // namespace

void install_quick_key_events(GLFWwindow* window) { glfwSetKeyCallback(window, key_callback); }

void quick_key_events_frame_done() {
  g_pressed_since_frame.clear();
  std::vector<KeyEvent> held;
  held.swap(g_held);
  for (const KeyEvent& e : held) deliver(e);
}

}  // namespace arapedit::editor
