#pragma once
// Dear ImGui 1.86 sees keys only as held or not at each frame (io.KeysDown): a key pressed and
// released between two frames was never seen, so a quick Ctrl+Z (xdotool, a fast typist, or
// any tap during a 1 s frame on a big mesh) did nothing. This key callback, installed over
// the GLFW backend's, passes a press on at once and holds back every release that comes while
// a press is still unseen, a second press of a key released in the same frame, and everything
// after a held event (so the order stays) until a frame has run: each press becomes at least
// one frame with the key, and the modifiers held with it, down.
// Thread-safety: GLFW's main thread only; one window.
#include <GLFW/glfw3.h>

namespace arapedit::editor {

/// After ImGui_ImplGlfw_InitForOpenGL(window, true): replaces its key callback with one that
/// forwards to ImGui_ImplGlfw_KeyCallback (and so to the callbacks that one chains to).
void install_quick_key_events(GLFWwindow* window);

/// Call once after each frame has ended (after ImGui::Render, which checks that the modifiers
/// did not change within the frame): replays the held-back events for the next one.
void quick_key_events_frame_done();

/// Events are still held back: the loop must run another frame rather than wait for input.
[[nodiscard]] bool quick_key_events_pending();

}  // namespace arapedit::editor
