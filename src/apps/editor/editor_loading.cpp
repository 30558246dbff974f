// EditorApp: what the user sees while a file opens in the background (a modal with the file's
// name and size, the phase, the elapsed time and a moving bar; Esc or Cancel drops the open)
// and while the live session factorizes a big mesh (a strip over the 3D view), plus the
// "open" block of the debug status.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "apps/editor/editor_app.h"
#include "live/live_session.h"

namespace arapedit::editor {

namespace {

/// 2767426 → "2,767,426".
std::string with_commas(long long n) {
  const std::string digits = std::to_string(n);
  std::string out;
  const std::size_t sign = n < 0 ? 1 : 0;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    // (std::string::insert here trips GCC 12's false -Wrestrict)
    if (i > sign && (digits.size() - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[i]);
  }
  return out;
}

std::string megabytes(std::uintmax_t bytes) {
  char text[32];
  const double mb = static_cast<double>(bytes) / 1e6;  // decimal, as file managers show it
  std::snprintf(text, sizeof text, mb >= 10.0 ? "%.0f MB" : "%.1f MB", mb);
  return text;
}

/// An indeterminate bar: a block sliding back and forth (no fraction is known while a reader
/// parses; a made-up one would lie).
void busy_bar(float width, double seconds) {
  const float height = ImGui::GetFrameHeight() * 0.6f;
  const ImVec2 p = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(width, height));
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p, ImVec2(p.x + width, p.y + height), ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);
  const float block = width * 0.25f;
  const double phase = std::fmod(seconds / 1.6, 2.0);  // there and back in 3.2 s
  const float t = static_cast<float>(phase <= 1.0 ? phase : 2.0 - phase);
  const float x = p.x + t * (width - block);
  dl->AddRectFilled(ImVec2(x, p.y), ImVec2(x + block, p.y + height), ImGui::GetColorU32(ImGuiCol_PlotHistogram), 3.0f);
}

}  // namespace

void EditorApp::draw_loading_modal() {
  const OpenProgress progress = opener_.progress();
  const OpenRequest& request = pending_install_ ? pending_install_->request : progress.request;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_started_).count();
  const std::string name = request.demo       ? std::string("the cactus demo")
                           : request.recovery ? "the recovered work (" + request.path.filename().string() + ")"
                                              : request.path.filename().string();
  std::uintmax_t bytes = progress.file_bytes;
  if (pending_install_) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(request.path, ec);
    bytes = ec ? 0 : size;
  }

  char title[512];
  if (bytes > 0) {
    std::snprintf(title, sizeof title, "Opening %s (%s)…  %.1f s", name.c_str(), megabytes(bytes).c_str(), elapsed);
  } else {
    std::snprintf(title, sizeof title, "Opening %s…  %.1f s", name.c_str(), elapsed);
  }
  // Phases in the order they run; the UI thread's upload is the last.
  std::string phase;
  int step = 1;
  const int steps = request.subdivide > 0 ? 4 : 3;
  if (pending_install_) {
    const int v = pending_install_->file ? pending_install_->file->doc.rest->num_vertices() : 0;
    phase = "uploading " + with_commas(v) + " vertices to the GPU";
    step = steps;
  } else {
    switch (progress.phase) {
      case OpenPhase::reading:
        phase = request.demo || is_session_path(request.path) ? "reading the session and its mesh"
                                                               : "reading and parsing the file";
        break;
      case OpenPhase::subdividing:
        phase = "subdividing (" + std::to_string(progress.step) + " of " + std::to_string(progress.steps) + "), " +
                with_commas(progress.vertices) + " vertices";
        step = 2;
        break;
      case OpenPhase::fingerprinting:
      case OpenPhase::finished:
        phase = "fingerprinting " + with_commas(progress.vertices) + " vertices";
        step = steps - 1;
        break;
    }
  }

  const ImVec2 center(static_cast<float>(window_w_) * 0.5f, static_cast<float>(window_h_) * 0.5f);
  if (!ImGui::IsPopupOpen("Opening")) ImGui::OpenPopup("Opening");
  ImGui::SetNextWindowPos(center, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(460, 0), ImGuiCond_Always);
  if (ImGui::BeginPopupModal("Opening", nullptr, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                                     ImGuiWindowFlags_NoMove)) {
    open_modal_ = "opening";
    ImGui::TextUnformatted(title);
    ImGui::TextDisabled("step %d of %d: %s", step, steps, phase.c_str());
    busy_bar(ImGui::GetContentRegionAvail().x, elapsed);
    if (doc_.rest) {
      ImGui::TextDisabled("%s stays open until the new file is ready.", document_name().c_str());
    }
    const bool cancel = ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false);
    note_widget("opening.cancel");
    ImGui::SameLine();
    ImGui::TextDisabled("Esc");
    if (cancel) {
      ImGui::CloseCurrentPopup();
      cancel_open();
      show_notice("Cancelled opening " + name);
    }
    ImGui::EndPopup();
  }
}

void EditorApp::draw_factorizing_strip() {
  // The live session factorizes on its own thread (a minute or two at 2.7M vertices), and the
  // picking BVH is built on another; the view still answers, but without a sign of progress a
  // first click or drag seems to do nothing.
  if (!doc_.rest || loading()) return;
  const LiveStats stats = live_->stats();
  char text[200];
  double seconds = 0.0;
  if (stats.phase == LivePhase::factorizing) {
    seconds = stats.factorizing_for_seconds;
    std::snprintf(text, sizeof text, "Factorizing %s vertices…  %.1f s  (the pose follows when it is done)",
                  with_commas(doc_.rest->num_vertices()).c_str(), seconds);
  } else if (bvh_builder_.building(doc_.rest)) {
    seconds = bvh_builder_.elapsed_seconds();
    std::snprintf(text, sizeof text, "Building the picking structure for %s triangles…  %.1f s  (then clicks select)",
                  with_commas(doc_.rest->num_faces()).c_str(), seconds);
  } else {
    return;
  }
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  const ImVec2 size = ImGui::CalcTextSize(text);
  const float x = 0.5f * (static_cast<float>(window_w_) - size.x), y = 72.0f;
  dl->AddRectFilled(ImVec2(x - 12, y - 8), ImVec2(x + size.x + 12, y + size.y + 16), ImGui::GetColorU32(ImVec4(0.1f, 0.11f, 0.13f, 0.88f)),
                    5.0f);
  dl->AddText(ImVec2(x, y), ImGui::GetColorU32(ImVec4(1.0f, 0.86f, 0.45f, 1.0f)), text);
  const float block = size.x * 0.2f;
  const double phase = std::fmod(seconds / 1.6, 2.0);
  const float t = static_cast<float>(phase <= 1.0 ? phase : 2.0 - phase);
  const float bx = x + t * (size.x - block), by = y + size.y + 5;
  dl->AddRectFilled(ImVec2(x, by), ImVec2(x + size.x, by + 4), ImGui::GetColorU32(ImGuiCol_FrameBg), 2.0f);
  dl->AddRectFilled(ImVec2(bx, by), ImVec2(bx + block, by + 4), ImGui::GetColorU32(ImGuiCol_PlotHistogram), 2.0f);
}

void EditorApp::add_open_status(nlohmann::json& j) const {
  nlohmann::json open;
  const OpenProgress progress = opener_.progress();
  open["busy"] = loading();
  open["picking_busy"] = doc_.rest != nullptr && bvh_builder_.building(doc_.rest);
  if (loading()) {
    const OpenRequest& request = pending_install_ ? pending_install_->request : progress.request;
    open["path"] = request.path.string();
    open["phase"] = pending_install_ ? std::string("uploading") : std::string(phase_name(progress.phase));
    open["elapsed"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_started_).count();
    open["bytes"] = progress.file_bytes;
    open["vertices"] = progress.vertices;
  }
  const OpenRecord& r = last_open_;
  open["last"] = {{"name", r.name},
                  {"bytes", r.bytes},
                  {"vertices", r.vertices},
                  {"read", r.timings.read},
                  {"subdivide", r.timings.subdivide},
                  {"fingerprint", r.timings.fingerprint},
                  {"picking", r.picking},
                  {"picking_ready", r.picking_ready},
                  {"read_total", r.read_total},
                  {"install", r.install},
                  {"upload", r.upload},
                  {"first_frame", r.first_frame},
                  {"first_frame_scene_ms", r.first_frame_scene_ms}};
  j["open"] = open;
}

}  // namespace arapedit::editor
