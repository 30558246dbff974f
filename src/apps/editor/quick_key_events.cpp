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

// Keys pressed and released (passed on) since the last frame, and the events held back from it.
std::vector<int> g_pressed_since_frame, g_released_since_frame;
std::vector<KeyEvent> g_held;

bool contains(const std::vector<int>& keys, int key) { return std::find(keys.begin(), keys.end(), key) != keys.end(); }

void deliver(const KeyEvent& e) {
  // Held back, in order: everything once something waits (Ctrl+Z then S in one frame must not
  // read as Ctrl+S, nor "1.5" as "15."); a release while a press is unseen (the key itself, or a
  // modifier let go after it); a second press of a key already released since the last frame.
  const bool wait = !g_held.empty() || (e.action == GLFW_RELEASE && !g_pressed_since_frame.empty()) ||
                    (e.action == GLFW_PRESS && contains(g_released_since_frame, e.key));
  if (wait) {
    g_held.push_back(e);
    return;
  }
  if (e.action == GLFW_PRESS) g_pressed_since_frame.push_back(e.key);
  if (e.action == GLFW_RELEASE) g_released_since_frame.push_back(e.key);
  ImGui_ImplGlfw_KeyCallback(e.window, e.key, e.scancode, e.action, e.mods);
}

void key_callback(GLFWwindow* window, int key, int scancode, int action, int mods) {
  deliver({window, key, scancode, action, mods});
}

}  // namespace

void install_quick_key_events(GLFWwindow* window) { glfwSetKeyCallback(window, key_callback); }

void quick_key_events_frame_done() {
  g_pressed_since_frame.clear();
  g_released_since_frame.clear();
  std::vector<KeyEvent> held;
  held.swap(g_held);
  for (const KeyEvent& e : held) deliver(e);  // what must wait again goes back, in order
}

bool quick_key_events_pending() { return !g_held.empty(); }

}  // namespace arapedit::editor
