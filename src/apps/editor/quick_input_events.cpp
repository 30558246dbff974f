#include "apps/editor/quick_input_events.h"

#include <algorithm>
#include <array>
#include <vector>

#include <backends/imgui_impl_glfw.h>
#include <imgui.h>
#include <imgui_internal.h>

namespace arapedit::editor {

namespace {

// A key press or release, or a typed character (`codepoint`, then key is −1). A character waits
// while a modifier's release is held back: typed right after a quick Ctrl+A, it would land in
// the frame that still sees Ctrl down, and the text field would drop it as a shortcut.
struct KeyEvent {
  GLFWwindow* window;
  int key, scancode, action, mods;
  unsigned int codepoint = 0;
};

// Keys pressed and released (passed on) since the last frame, and the events held back from it.
std::vector<int> g_pressed_since_frame, g_released_since_frame;
std::vector<KeyEvent> g_held;
// A text field had the keyboard when the last frame ended, and nothing since may have ended
// it (a key other than one that types, a mouse press). Characters passed on since that frame.
bool g_typing_into_field = false;
bool g_chars_since_frame = false;

// The cursor as the events so far left it (glfwGetCursorPos would ask the X server for where it
// is now), and where each mouse button first went down since the last frame.
double g_cursor_x = 0.0, g_cursor_y = 0.0;
bool g_cursor_known = false;
struct Press {
  bool happened = false;
  double x = 0.0, y = 0.0;
};
std::array<Press, 3> g_presses;
GLFWcursorposfun g_previous_cursor_callback = nullptr;

bool contains(const std::vector<int>& keys, int key) { return std::find(keys.begin(), keys.end(), key) != keys.end(); }

bool is_modifier(int key) {
  return key == GLFW_KEY_LEFT_CONTROL || key == GLFW_KEY_RIGHT_CONTROL || key == GLFW_KEY_LEFT_ALT ||
         key == GLFW_KEY_RIGHT_ALT || key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
}

bool modifier_release_held() {
  return std::any_of(g_held.begin(), g_held.end(),
                     [](const KeyEvent& e) { return e.key >= 0 && e.action == GLFW_RELEASE && is_modifier(e.key); });
}

// A key that types a character, pressed without Ctrl, Alt or Super.
bool types_character(const KeyEvent& e) {
  const bool printable = (e.key >= GLFW_KEY_SPACE && e.key <= GLFW_KEY_GRAVE_ACCENT) || e.key == GLFW_KEY_WORLD_1 ||
                         e.key == GLFW_KEY_WORLD_2 || (e.key >= GLFW_KEY_KP_0 && e.key <= GLFW_KEY_KP_ADD) ||
                         e.key == GLFW_KEY_KP_EQUAL;
  return printable && (e.mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER)) == 0;
}

void deliver(const KeyEvent& e) {
  if (e.key < 0) {  // a character
    if (modifier_release_held()) {
      g_held.push_back(e);
    } else {
      ImGui_ImplGlfw_CharCallback(e.window, e.codepoint);
      g_chars_since_frame = true;
    }
    return;
  }
  // Typing into a text field: the characters carry the text, and the keys that typed them need
  // no frame each. Held in line, a burst of typing held back the Enter after it by a frame a key
  // (seconds for a typed path on a slow frame). Not while a modifier's release waits: ImGui
  // would see the key with Ctrl still down (Ctrl+A, then a quick V, would paste). Any other key
  // ends this until a frame has run: Enter or Esc may close the field, and a G typed after them
  // is a shortcut again, which needs its frame down.
  // Shift too: it types capitals, and held in line each Shift press and release took a frame
  // (a typed "My_Mesh.obj" held its Enter back by eight). Its press still counts as unseen, so
  // once something ends the typing (a key that does not type, a click) its release waits for
  // the frame: a quick Shift+Left or Shift+click keeps its Shift.
  const bool shift = e.key == GLFW_KEY_LEFT_SHIFT || e.key == GLFW_KEY_RIGHT_SHIFT;
  if (g_typing_into_field && (types_character(e) || shift) && !modifier_release_held()) {
    if (shift && e.action == GLFW_PRESS) g_pressed_since_frame.push_back(e.key);
    ImGui_ImplGlfw_KeyCallback(e.window, e.key, e.scancode, e.action, e.mods);
    return;
  }
  g_typing_into_field = false;
  // Held back, in order: everything once something waits (Ctrl+Z then S in one frame must not
  // read as Ctrl+S, nor "1.5" as "15."); a release while a press is unseen (the key itself, or a
  // modifier let go after it); a second press of a key already released since the last frame;
  // a modifier pressed after characters of this frame (ImGui drops a frame's characters when
  // it sees Ctrl down: "foo" then a quick Ctrl+A would lose "foo").
  const bool wait = !g_held.empty() || (e.action == GLFW_RELEASE && !g_pressed_since_frame.empty()) ||
                    (e.action == GLFW_PRESS && contains(g_released_since_frame, e.key)) ||
                    (e.action == GLFW_PRESS && is_modifier(e.key) && g_chars_since_frame);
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

void char_callback(GLFWwindow* window, unsigned int codepoint) {
  deliver({window, -1, 0, GLFW_PRESS, 0, codepoint});
}

void cursor_callback(GLFWwindow* window, double x, double y) {
  g_cursor_x = x;
  g_cursor_y = y;
  g_cursor_known = true;
  if (g_previous_cursor_callback) g_previous_cursor_callback(window, x, y);
}

void mouse_button_callback(GLFWwindow* window, int button, int action, int mods) {
  if (action == GLFW_PRESS) g_typing_into_field = false;  // a click may leave the field
  if (action == GLFW_PRESS && button >= 0 && button < static_cast<int>(g_presses.size()) &&
      !g_presses[static_cast<std::size_t>(button)].happened) {
    double x = g_cursor_x, y = g_cursor_y;
    if (!g_cursor_known) glfwGetCursorPos(window, &x, &y);  // no motion seen yet
    g_presses[static_cast<std::size_t>(button)] = {true, x, y};
  }
  ImGui_ImplGlfw_MouseButtonCallback(window, button, action, mods);
}

}  // namespace

void install_quick_input_events(GLFWwindow* window) {
  glfwSetKeyCallback(window, key_callback);
  glfwSetCharCallback(window, char_callback);
  glfwSetMouseButtonCallback(window, mouse_button_callback);
  g_previous_cursor_callback = glfwSetCursorPosCallback(window, cursor_callback);
}

bool first_press_position(int button, double& x, double& y) {
  if (button < 0 || button >= static_cast<int>(g_presses.size())) return false;
  const Press& p = g_presses[static_cast<std::size_t>(button)];
  if (!p.happened) return false;
  x = p.x;
  y = p.y;
  return true;
}

void quick_input_events_frame_done() {
  g_presses = {};
  g_pressed_since_frame.clear();
  g_released_since_frame.clear();
  g_chars_since_frame = false;
  // The frame's end state (io.WantTextInput is the frame before's, and stays set in the frame
  // whose Enter closes the field): the active item is the text field being edited.
  const ImGuiContext& context = *ImGui::GetCurrentContext();
  g_typing_into_field = context.ActiveId != 0 && context.ActiveId == context.InputTextState.ID;
  std::vector<KeyEvent> held;
  held.swap(g_held);
  for (const KeyEvent& e : held) deliver(e);  // what must wait again goes back, in order
}

bool quick_input_events_pending() { return !g_held.empty(); }

}  // namespace arapedit::editor
