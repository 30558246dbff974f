#pragma once
// Input that comes faster than frames, made visible to Dear ImGui 1.86, which samples input once
// a frame:
// - Keys: it sees a key only as held or not at each frame (io.KeysDown): a key pressed and
//   released between two frames was never seen, so a quick Ctrl+Z (xdotool, a fast typist, or
//   any tap during a 1 s frame on a big mesh) did nothing. The key callback, installed over the
//   GLFW backend's, passes a press on at once and holds back every release that comes while a
//   press is still unseen, a second press of a key released in the same frame, and everything
//   after a held event (so the order stays) until a frame has run: each press becomes at least
//   one frame with the key, and the modifiers held with it, down. While a text field has the
//   keyboard (as the last frame ended), the keys that type characters (no Ctrl, Alt or Super)
//   and Shift go straight through: their characters carry the text, and a burst of typing no longer
//   delays the Enter after it. Any other key or a mouse press ends that until a frame has run,
//   and a modifier pressed after characters of the same frame waits for the next (ImGui drops a
//   frame's characters when it sees Ctrl down).
// - Mouse presses: the frame reads the cursor where it is when the frame starts, so a press
//   followed by a quick move within one frame (a box drag on a slow frame) started the drag
//   where the cursor had already gone. The cursor and button callbacks keep where each button
//   went down since the last frame (first_press_position).
// Thread-safety: GLFW's main thread only; one window.
#include <GLFW/glfw3.h>

namespace arapedit::editor {

/// After ImGui_ImplGlfw_InitForOpenGL(window, true): replaces its key and mouse-button
/// callbacks with ones that forward to ImGui_ImplGlfw_KeyCallback and
/// ImGui_ImplGlfw_MouseButtonCallback (and so to the callbacks those chain to), and installs a
/// cursor-position callback (chaining to one installed before).
void install_quick_input_events(GLFWwindow* window);

/// Call once after each frame has ended (after ImGui::Render, which checks that the modifiers
/// did not change within the frame): replays the held-back key events for the next one and
/// forgets the press positions.
void quick_input_events_frame_done();

/// Key events are still held back: the loop must run another frame rather than wait for input.
[[nodiscard]] bool quick_input_events_pending();

/// Where `button` (0 left, 1 right, 2 middle) first went down since the last frame, in window
/// coordinates (as io.MousePos); false when it did not.
bool first_press_position(int button, double& x, double& y);

}  // namespace arapedit::editor
