// EditorApp: the menu bar, side panels (tools, selection, handle groups, transform, solver,
// view, history), status bar, file dialog, modals (errors, unsaved changes, recovery, help)
// and the machine-readable debug status.
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <string_view>

#include <nlohmann/json.hpp>

#include "apps/editor/editor_app.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/file_names.h"
#include "geometry/mesh_io.h"
#include "geometry/number_parsing.h"
#include "geometry/utf8_decode.h"
#include "live/live_session.h"
#include "session/fnv1a_hash.h"
#include "session/session_pose.h"
#include "solver/energies/ring_radius_estimate.h"
#include "ui/camera_controller.h"

namespace arapedit::editor {

namespace {

// "%.4f" for the coordinates people type; past a million the digits would run out of the field
// (a translation of 1e308 printed 309 of them), so those read in six significant ones, and
// without ImGui's rounding to the format (which would snap 1234567.8 to 1234570).
struct CoordinateFormat {
  const char* format;
  ImGuiSliderFlags flags;
};
CoordinateFormat coordinate_format(const double (&v)[3]) {
  for (double x : v)
    if (!(std::abs(x) < 1e6)) return {"%.6g", ImGuiSliderFlags_NoRoundToFormat};
  return {"%.4f", ImGuiSliderFlags_None};
}


std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

/// `value` as a field with `decimals` shows it: rounding noise such as −1.8e-13 (a fit of a
/// group's rest and posed vertices) reads "0.0000", not "-0.0000". Only the shown copy changes.
double shown(double value, int decimals) { return std::abs(value) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : value; }

constexpr float kLeftWidth = EditorApp::kLeftPanelWidth, kRightWidth = EditorApp::kRightPanelWidth,
                kStatusHeight = EditorApp::kStatusBarHeight;

// The radius, falloff and strength sliders both brushes share; `id` keeps their ImGui ids apart.
void draw_brush_footprint(ui::BrushFootprint& brush, const char* id) {
  const std::string suffix = std::string("##") + id;
  float radius = static_cast<float>(brush.radius);
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderFloat(("Radius" + suffix).c_str(), &radius, 3.0f, 300.0f, "%.0f px")) brush.radius = radius;
  float falloff = static_cast<float>(brush.falloff);
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderFloat(("Falloff" + suffix).c_str(), &falloff, 0.0f, 1.0f, "%.2f")) brush.falloff = falloff;
  float strength = static_cast<float>(brush.strength);
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderFloat(("Strength" + suffix).c_str(), &strength, 0.01f, 1.0f, "%.2f")) brush.strength = strength;
}

ImVec4 to_imvec(const Eigen::Vector3d& c, float a = 1.0f) {
  return {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()), a};
}

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm local{};
  localtime_r(&t, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y%m%d-%H%M%S", &local);
  return text;
}

/// XYZ Euler angles (degrees) of a rotation, for numeric entry.
Eigen::Vector3d euler_degrees(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  // R = Rz(c) Ry(b) Rx(a)
  const double b = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double a = 0.0, c = 0.0;
  if (std::abs(std::cos(b)) > 1e-9) {
    a = std::atan2(R(2, 1), R(2, 2));
    c = std::atan2(R(1, 0), R(0, 0));
  } else {
    c = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(a, b, c) * 180.0 / std::numbers::pi;
}

Eigen::Quaterniond from_euler_degrees(const Eigen::Vector3d& e) {
  const Eigen::Vector3d r = e * std::numbers::pi / 180.0;
  return Eigen::Quaterniond(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .normalized();
}

// `text` cut to fit `width` pixels, ending in "..." when cut. The cut is searched by halving
// (a name may be any length), on UTF-8 character boundaries.
std::string elided_to_width(const std::string& text, float width) {
  if (ImGui::CalcTextSize(text.c_str()).x <= width) return text;
  const auto boundary = [&](std::size_t n) {  // back to the start of the character at byte n
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
    return n;
  };
  const auto fits = [&](std::size_t n) { return ImGui::CalcTextSize((text.substr(0, n) + "...").c_str()).x <= width; };
  std::size_t low = 0, high = text.size();  // fits(low) or low == 0; !fits(high)
  while (high - low > 1) {
    const std::size_t middle = boundary(low + (high - low) / 2);
    if (middle <= low) break;
    (fits(middle) ? low : high) = middle;
  }
  return text.substr(0, boundary(low)) + "...";
}

// ImGui::SameLine when a checkbox labelled `label` and its help marker still fit on this line
// (else they start the next one rather than run past the panel's edge).
void same_line_if_checkbox_fits(const char* label) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float width = ImGui::GetFrameHeight() + style.ItemInnerSpacing.x + ImGui::CalcTextSize(label).x +
                      style.ItemSpacing.x + ImGui::CalcTextSize("(?)").x;
  const float line_end = ImGui::GetItemRectMax().x + style.ItemSpacing.x + width;
  if (line_end <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

void help_marker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

constexpr EnergyVariant kEnergies[] = {EnergyVariant::spokes, EnergyVariant::spokes_rims,
                                       EnergyVariant::sr_arap, EnergyVariant::r_ring,
                                       EnergyVariant::material};

constexpr const char* kControls[][2] = {
    {"Left-drag on empty space / Alt+left-drag", "Orbit (with a brush, C / P / N: Alt+left-drag)"},
    {"Middle-drag / Shift+left-drag", "Pan (with a brush: middle-drag)"},
    {"Wheel", "Zoom toward the cursor"},
    {"F / Home", "Frame selection (or active handle) / frame all"},
    {"Numpad 1 / 3 / 7, or 1 / 3 / 7 (Ctrl or Alt: opposite)", "Front / right / top view"},
    {"Click", "Select the vertex under the cursor (Shift add, Ctrl remove; empty space: none)"},
    {"C", "Brush tool: drag to paint, from anywhere (Shift add, Ctrl remove), [ ] radius, Alt+drag orbit"},
    {"B", "Box select: drag a rectangle (Shift add, Ctrl remove)"},
    {"V", "Colour view: none / distortion / painted rigidity / ring radius"},
    {"P", "Paint rigidity: drag = stiffer, Shift+drag = softer, [ ] radius (Rigidity panel: falloff, strength)"},
    {"N", "Paint r-ring radius: drag = raise r toward the brush value, Shift+drag = toward 1, [ ] radius "
          "(Ring radius panel: value, falloff, strength, Estimate r)"},
    {"A / Alt+A / Ctrl+I", "Select all / none / invert"},
    {"Ctrl+G / Ctrl+Shift+G", "Movable / anchor group from the selection"},
    {"Add / Remove selected (groups panel)", "The selection into / out of the active group (it keeps its transform)"},
    {"Drag gizmo arrow / square / centre", "Move along an axis / in a plane / in the screen plane"},
    {"Drag gizmo ring / outer ring / inside", "Rotate about an axis / the view axis / freely"},
    {"W / E / L", "Gizmo: move / rotate / toggle world-local frame"},
    {"Ctrl while dragging", "Snap (grid step, 15 degrees)"},
    {"Esc or right-click while dragging a gizmo", "Cancel the drag: the group goes back to where it was"},
    {"G / R, then X / Y / Z", "Grab / rotate the active handle, constrained (twice: local)"},
    {"During G / R: type a number", "Exact amount: a distance along the axis (X when free), or degrees"},
    {"Enter or click / Esc or right-click", "Confirm / cancel G or R"},
    {"H / Delete", "Hide / delete the active group"},
    {"T / Shift+T", "Hide or show the left / right panel"},
    {"Ctrl+Z / Ctrl+Shift+Z, Ctrl+Y", "Undo / redo"},
    {"Ctrl+O / Ctrl+S / Ctrl+Shift+S", "Open / save session / save as"},
    {"Ctrl+E", "Export the deformed mesh (OBJ, OFF, PLY)"},
    {"Drop a file on the window", "Open a mesh or a session; import a .sel/.dmat selection"},
    {"Esc while a file opens", "Cancel the open (the current document stays)"},
    {"Ctrl+Q", "Quit (asks when there are unsaved changes)"},
    {"F1", "This list"},
};

}  // namespace

void EditorApp::note_widget(const std::string& name) {
  if (!options_.debug_status) return;
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_[name] = {a.x, a.y, b.x, b.y};
}

void EditorApp::open_file_dialog(int mode) {
  dialog_mode_ = mode;
  dialog_just_opened_ = true;
  overwrite_asked_.reset();
  dialog_refusal_.clear();  // the last dialog's complaint is not about this one
  std::filesystem::path dir = std::filesystem::current_path();
  if (document_path_) {
    dir = document_path_->parent_path();
  } else if (!mesh_file_.empty()) {
    dir = std::filesystem::absolute(mesh_file_).parent_path();
  }
  const std::string base = document_path_ ? session_stem(*document_path_)
                           : is_demo_     ? std::string("cactus")
                           : !mesh_file_.empty() ? mesh_file_.stem().string()
                                                 : derived_stem();
  // A name no file has yet (the open session's own aside, unless saving over it would drop
  // fields this build does not read): "cactus-2.session.json" where
  // "cactus.session.json" exists, so Enter never proposes to replace someone else's file.
  const auto free_name = [&](const std::string& suffix) {
    std::string name = base + suffix;
    std::error_code ec;
    for (int k = 2; k < 1000 && std::filesystem::exists(dir / name, ec) &&
                    !(document_path_ && unread_fields_.empty() &&
                      std::filesystem::equivalent(dir / name, *document_path_, ec));
         ++k)
      name = base + "-" + std::to_string(k) + suffix;
    return name;
  };
  browser_.navigate(dir);
  switch (mode) {
    case kDialogOpen:
      browser_.set_extensions({".obj", ".off", ".ply", ".json"});
      browser_.file_name.clear();
      break;
    case kDialogImportSelection:
      browser_.set_extensions({".sel", ".dmat"});
      browser_.file_name.clear();
      break;
    case kDialogSaveSession:
      browser_.set_extensions({".json"});
      browser_.file_name = free_name(".session.json");
      break;
    case kDialogExport:
      browser_.set_extensions({".obj", ".off", ".ply"});
      browser_.file_name = free_name("-posed.obj");
      break;
    case kDialogScreenshot:
      browser_.set_extensions({".png"});
      browser_.file_name = "arapedit-" + timestamp() + ".png";
      break;
    case kDialogLocateMesh:
      browser_.set_extensions({".obj", ".off", ".ply"});
      browser_.file_name.clear();
      break;
    default:
      break;
  }
}

void EditorApp::draw_file_dialog() {
  recent_list_open_ = false;
  if (dialog_mode_ == kDialogNone) return;
  const char* title = dialog_mode_ == kDialogOpen              ? "Open mesh or session"
                      : dialog_mode_ == kDialogImportSelection ? "Import selection (.sel with its .def, .dmat)"
                      : dialog_mode_ == kDialogSaveSession     ? "Save session as"
                      : dialog_mode_ == kDialogExport          ? "Export deformed mesh"
                      : dialog_mode_ == kDialogLocateMesh      ? "Locate the session's mesh"
                                                               : "Save screenshot";
  if (dialog_just_opened_) {
    ImGui::OpenPopup(title);
  }
  const ImVec2 center(static_cast<float>(window_w_) * 0.5f, static_cast<float>(window_h_) * 0.5f);
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(720, 500), ImGuiCond_Appearing);
  bool keep_open = true;
  if (!ImGui::BeginPopupModal(title, &keep_open)) {
    if (!dialog_just_opened_) dialog_mode_ = kDialogNone;
    return;
  }
  open_modal_ = title;
  bool accept = false;
  // Another folder: what was refused in the last one no longer applies.
  if (ImGui::Button("Up")) browser_.go_up(), dialog_refusal_.clear();
  note_widget("dialog.up");
  ImGui::SameLine();
  if (ImGui::Button("Home")) {
    if (const auto home = ui::FileBrowser::home_folder()) {
      browser_.navigate(*home);
      dialog_refusal_.clear();
    } else {
      dialog_refusal_ = "HOME is not set: there is no home folder to go to";
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Working folder")) browser_.navigate(std::filesystem::current_path()), dialog_refusal_.clear();
  ImGui::SameLine();
  ImGui::TextDisabled("%s", browser_.directory().string().c_str());
  if (dialog_mode_ == kDialogLocateMesh)
    ImGui::TextWrapped("The mesh for %s: the same mesh moved keeps the saved pose; one edited in another tool (the "
                       "same vertices in the same order) is taken as it is.",
                       locate_session_.filename().string().c_str());
  if (!browser_.error().empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", browser_.error().c_str());

  const float footer = ImGui::GetFrameHeightWithSpacing() * (dialog_mode_ == kDialogOpen ? 3.4f : 2.4f);
  ImGui::BeginChild("entries", ImVec2(0, -footer), true);
  std::optional<std::filesystem::path> navigate_to;
  for (const auto& entry : browser_.entries()) {
    const std::string label = (entry.is_directory ? "[folder] " : "") + entry.name;
    const bool selected = !entry.is_directory && entry.name == browser_.file_name;
    if (ImGui::Selectable(label.c_str(), selected, ImGuiSelectableFlags_AllowDoubleClick)) {
      if (entry.is_directory) {
        if (ImGui::IsMouseDoubleClicked(0)) navigate_to = browser_.directory() / entry.name;
      } else {
        browser_.file_name = entry.name;
        if (ImGui::IsMouseDoubleClicked(0)) accept = true;
      }
    }
    if (!entry.is_directory) {
      ImGui::SameLine(ImGui::GetWindowWidth() - 110);
      ImGui::TextDisabled("%8.1f kB", static_cast<double>(entry.size) / 1024.0);
    }
  }
  ImGui::EndChild();
  if (navigate_to) browser_.navigate(*navigate_to), dialog_refusal_.clear();

  bool recent_list_open = false;
  if (dialog_mode_ == kDialogOpen && !recent_.paths().empty()) {
    ImGui::SetNextItemWidth(-1);
    const bool combo_open = ImGui::BeginCombo("##recent", "Recent files...");
    if (!combo_open) note_widget("dialog.recent");  // open, the last item is inside its list
    if (combo_open) {
      recent_list_open = true;
      if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) ImGui::CloseCurrentPopup();  // the list, not the dialog
      for (const auto& p : recent_.paths()) {
        if (ImGui::Selectable(p.string().c_str())) {
          // The whole path: if its folder is gone the dialog stays where it is, and a bare name
          // would name a file there.
          browser_.navigate(p.parent_path());
          browser_.file_name = browser_.directory() == p.parent_path() ? p.filename().string() : p.string();
        }
      }
      ImGui::EndCombo();
    }
  }
  if (ImGui::IsWindowAppearing() || refocus_file_name_) ImGui::SetKeyboardFocusHere();
  refocus_file_name_ = false;
  ImGui::SetNextItemWidth(-200);
  if (ImGui::InputText("##file name", &browser_.file_name, ImGuiInputTextFlags_EnterReturnsTrue)) accept = true;
  note_widget("dialog.file_name");
  if (ImGui::IsItemEdited()) overwrite_asked_.reset(), dialog_refusal_.clear();  // another name: ask again
  ImGui::SameLine();
  const bool reads =
      dialog_mode_ == kDialogOpen || dialog_mode_ == kDialogImportSelection || dialog_mode_ == kDialogLocateMesh;
  const char* verb = dialog_mode_ == kDialogOpen || dialog_mode_ == kDialogLocateMesh ? "Open" : reads ? "Import" : "Save";
  if (ImGui::Button(verb, ImVec2(90, 0))) accept = true;
  note_widget("dialog.accept");
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(90, 0))) keep_open = false;
  note_widget("dialog.cancel");
  if (!dialog_refusal_.empty() && !accept) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1), "%s", dialog_refusal_.c_str());
  if (overwrite_asked_ && !accept) {
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1), "%s already %s.", overwrite_names_.c_str(),
                       overwrite_names_.find(", ") == std::string::npos ? "exists" : "exist");
    ImGui::SameLine();
    if (ImGui::SmallButton("Replace it")) accept = true;
    note_widget("dialog.replace");
    ImGui::SameLine();
    ImGui::TextDisabled("(or Save again; another name keeps it)");
  }

  if (accept) {
    // Whatever keeps the dialog open below, the name field keeps the keyboard: Enter had left
    // it, and the next thing typed (the corrected name) went nowhere.
    refocus_file_name_ = true;
    std::filesystem::path chosen = browser_.chosen_path();
    std::error_code ec;
    dialog_refusal_ = browser_.name_refusal();
    if (chosen.empty()) {
      accept = false;
    } else if (std::filesystem::is_directory(chosen, ec)) {
      browser_.navigate(chosen);
      browser_.file_name.clear();
      accept = false;
    } else if (!reads && chosen.extension().empty()) {
      chosen += dialog_mode_ == kDialogSaveSession ? ".session.json" : dialog_mode_ == kDialogExport ? ".obj" : ".png";
    }
    // Said here, the dialog still open on its folder to pick another (closing it for an error
    // box had lost the folder the user was in).
    // A path that is not there, or that cannot be looked at (a folder on the way not searchable).
    const auto unreachable = [](const std::filesystem::path& p, std::filesystem::file_status& status) {
      std::error_code error;
      status = std::filesystem::status(p, error);
      return error && error != std::errc::no_such_file_or_directory && error != std::errc::not_a_directory
                 ? "Cannot reach " + p.string() + ": " + error.message()
                 : std::string();
    };
    std::filesystem::file_status status;
    if (accept && reads) {
      dialog_refusal_ = unreachable(chosen, status);
      if (dialog_refusal_.empty() && !std::filesystem::exists(status)) {
        std::error_code folder_error;
        dialog_refusal_ = std::filesystem::is_directory(chosen.parent_path(), folder_error)
                              ? "No such file: " + chosen.string()
                              : "No such folder: " + chosen.parent_path().string();
      }
      if (dialog_refusal_.empty() && dialog_mode_ == kDialogLocateMesh) {
        const auto& meshes = supported_mesh_extensions();
        if (std::find(meshes.begin(), meshes.end(), lower_case_extension(chosen)) == meshes.end())
          dialog_refusal_ = chosen.filename().string() + ": the session's mesh is an .obj, .off or .ply file";
      }
      if (!dialog_refusal_.empty()) accept = false;
    }
    if (accept && !reads) {
      dialog_refusal_ = unreachable(chosen.parent_path(), status);
      if (dialog_refusal_.empty() && !std::filesystem::is_directory(status))
        dialog_refusal_ = "No such folder: " + chosen.parent_path().string() + " (the " +
                          (dialog_mode_ == kDialogSaveSession ? "session" : "file") + " goes into an existing folder)";
      if (!dialog_refusal_.empty()) accept = false;
    }
    if (accept && !reads) {
      dialog_refusal_ = refusal_to_write(dialog_mode_, chosen);
      if (!dialog_refusal_.empty()) accept = false, overwrite_asked_.reset();
    }
    // Replacing another file takes a second yes (Save again, Enter again, or Replace it): the
    // session's and the mesh and pose a session save writes beside it; saving the open
    // document over its own files does not ask.
    if (accept && !reads && overwrite_asked_ != chosen) {
      std::vector<std::filesystem::path> replaced;
      if (dialog_mode_ == kDialogSaveSession) {
        replaced = files_replaced_by_saving(chosen);
      } else if (std::filesystem::exists(chosen, ec)) {
        replaced.push_back(chosen);
      }
      if (!replaced.empty()) {
        overwrite_asked_ = chosen;
        overwrite_names_.clear();
        for (const auto& file : replaced) {
          overwrite_names_ += (overwrite_names_.empty() ? "" : ", ") + file.filename().string();
          // A pose or mesh another session beside it names: that session would lose it.
          if (const std::string role = role_in_neighbour_session(file, chosen); !role.empty())
            overwrite_names_ += " (" + role + ")";
        }
        accept = false;
        refocus_file_name_ = true;  // so that Enter again says yes
      }
    }
    if (accept) {
      refocus_file_name_ = false;  // it closes: nothing to keep the keyboard for
      const int mode = dialog_mode_;
      dialog_mode_ = kDialogNone;
      ImGui::CloseCurrentPopup();
      ImGui::EndPopup();
      dialog_just_opened_ = false;
      switch (mode) {
        case kDialogOpen: open_path(chosen); break;
        case kDialogImportSelection: import_selection(chosen); break;
        case kDialogSaveSession: save_to(chosen); break;
        case kDialogExport: export_mesh(chosen); break;
        case kDialogScreenshot: take_screenshot(chosen); break;
        // Not open_path: leaving the open document was answered when the session's open began.
        case kDialogLocateMesh: open_now(locate_session_, MeshChange::refuse, chosen); break;
        default: break;
      }
      return;
    }
  }
  recent_list_open_ = recent_list_open;
  // Escape cancels even while the name field has the keyboard, as in any file dialog: waiting
  // for no active item lost the key when it came in the frame the field was refocused (after a
  // refusal), which activates the field without letting it see that frame's keys.
  if (!keep_open || (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false) && !recent_list_open)) {
    dialog_mode_ = kDialogNone;
    save_then_continue_ = false;
    ImGui::CloseCurrentPopup();
  }
  dialog_just_opened_ = false;
  ImGui::EndPopup();
}

void EditorApp::for_each_shown_text(const std::function<void(std::string_view)>& visit) const {
  visit(document_title());
  visit(notice_);
  for (const ErrorBox& e : errors_) visit(e.message);
  for (const std::string& w : warnings_) visit(w);
  for (const HandleGroup& g : doc_.session.groups) visit(g.name);
  visit(rename_buffer_);
  if (history_)
    for (std::size_t i = 0; i < history_->size(); ++i) visit(history_->label(i));
  for (const auto& p : recent_.paths()) visit(p.string());
  if (dialog_mode_ != kDialogNone) {
    visit(browser_.directory().string());
    visit(browser_.file_name);
    visit(dialog_refusal_);
    for (const ui::DirectoryEntry& entry : browser_.entries()) visit(entry.name);
  }
}

void EditorApp::draw_menu_bar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open...", "Ctrl+O")) open_file_dialog(kDialogOpen);
    if (ImGui::BeginMenu("Open recent", !recent_.paths().empty())) {
      std::optional<std::filesystem::path> chosen;
      for (const auto& p : recent_.paths()) {
        if (ImGui::MenuItem(p.string().c_str())) chosen = p;
      }
      ImGui::EndMenu();
      if (chosen) open_path(*chosen);
    }
    if (ImGui::MenuItem("Open the demo cactus")) {
      if (modified()) {
        // A relink is undone by no Ctrl+Z: only a save settles it.
        report_error(relinked_unsaved_ && !content_modified()
                         ? "Save the session first (it was opened with another mesh file than the one it "
                           "names), then open the demo."
                         : "Save or undo your changes before opening the demo.");
      } else {
        open_demo();
      }
    }
    if (ImGui::MenuItem("Import selection (.sel/.def, .dmat)...", nullptr, false, doc_.rest != nullptr))
      open_file_dialog(kDialogImportSelection);
    ImGui::Separator();
    if (ImGui::MenuItem("Save session", "Ctrl+S")) save(false);
    if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S")) save(true);
    if (ImGui::MenuItem("Export deformed mesh...", "Ctrl+E")) open_file_dialog(kDialogExport);
    if (ImGui::MenuItem("Screenshot...")) open_file_dialog(kDialogScreenshot);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request_quit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, history_ && history_->can_undo())) undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, history_ && history_->can_redo())) redo();
    ImGui::Separator();
    if (ImGui::MenuItem("Select all", "A")) {
      doc_.selection.select_all();
      commit("Select all");
    }
    if (ImGui::MenuItem("Select none", "Alt+A")) {
      doc_.selection.clear();
      commit("Select none");
    }
    if (ImGui::MenuItem("Invert selection", "Ctrl+I")) {
      doc_.selection.invert();
      commit("Invert selection");
    }
    ImGui::Separator();
    if (ImGui::MenuItem("New movable group", "Ctrl+G", false, !doc_.selection.empty())) make_group(HandleRole::movable);
    if (ImGui::MenuItem("New anchor group", "Ctrl+Shift+G", false, !doc_.selection.empty())) make_group(HandleRole::anchor);
    const bool can_assign = doc_.active_group >= 0 && !doc_.selection.empty();
    if (ImGui::MenuItem("Add selection to active group", nullptr, false, can_assign)) add_selection_to_active_group();
    if (ImGui::MenuItem("Remove selection from active group", nullptr, false, can_assign))
      remove_selection_from_active_group();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame all", "Home")) frame_view(false);
    if (ImGui::MenuItem("Frame selection", "F")) frame_view(true);
    if (ImGui::MenuItem("Front", "Numpad 1 / 1")) ui::set_standard_view(camera_, ui::StandardView::front);
    if (ImGui::MenuItem("Right", "Numpad 3 / 3")) ui::set_standard_view(camera_, ui::StandardView::right);
    if (ImGui::MenuItem("Top", "Numpad 7 / 7")) ui::set_standard_view(camera_, ui::StandardView::top);
    bool z_up = camera_.up_axis == UpAxis::z;
    if (ImGui::MenuItem("Z up", nullptr, &z_up, !modal_.has_value() && drag_ == Drag::none))
      set_up_axis(z_up ? UpAxis::z : UpAxis::y);
    if (ImGui::MenuItem("Reset camera")) {
      camera_.yaw_degrees = OrbitCamera::kDefaultYaw;
      camera_.pitch_degrees = OrbitCamera::kDefaultPitch;
      frame_view(false);
    }
    if (ImGui::BeginMenu("Colour")) {
      for (int v = 0; v < kColorViews; ++v)
        if (ImGui::MenuItem(kColorViewNames[v], v == 0 ? "V cycles" : nullptr, static_cast<int>(color_view_) == v))
          color_view_ = static_cast<ColorView>(v);
      ImGui::EndMenu();
    }
    ImGui::Separator();
    ImGui::MenuItem("Left panel", "T", &show_left_);
    ImGui::MenuItem("Right panel", "Shift+T", &show_right_);
    ImGui::MenuItem("HUD", nullptr, &show_hud_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Mouse and keyboard...", "F1")) pending_help_ = true;
    ImGui::EndMenu();
  }
  const std::string title = document_title();
  if (title != window_title_) {  // the task bar and window switcher show it too
    window_title_ = title;
    glfwSetWindowTitle(window_, (title + " - arapedit").c_str());
  }
  const float width = ImGui::CalcTextSize(title.c_str()).x;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20.0f, 0.5f * (static_cast<float>(window_w_) - width)));
  ImGui::TextUnformatted(title.c_str());
  ImGui::EndMainMenuBar();
}

std::array<int, 4> EditorApp::scene_visible_region() const {
  // Between the opaque side panels, menu bar and status bar (window points → framebuffer
  // pixels), one pixel wider on each side so no seam is left undrawn.
  const double sx = static_cast<double>(framebuffer_w_) / window_w_, sy = static_cast<double>(framebuffer_h_) / window_h_;
  const double left = show_left_ ? kLeftWidth : 0.0, right = show_right_ ? kRightWidth : 0.0;
  const double top = ImGui::GetFrameHeight();
  const int x0 = std::max(0, static_cast<int>(std::floor(left * sx)) - 1);
  const int x1 = std::min(framebuffer_w_, static_cast<int>(std::ceil((window_w_ - right) * sx)) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(kStatusHeight * sy)) - 1);
  const int y1 = std::min(framebuffer_h_, static_cast<int>(std::ceil((window_h_ - top) * sy)) + 1);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

void EditorApp::draw_left_panel() {
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kLeftWidth, static_cast<float>(window_h_) - top - kStatusHeight), ImGuiCond_Always);
  ImGui::Begin("Edit", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar);

  if (ImGui::CollapsingHeader("Select", ImGuiTreeNodeFlags_DefaultOpen)) {
    int tool = box_armed_ ? 2 : tool_ == Tool::brush ? 1 : 0;
    if (ImGui::RadioButton("Click", tool == 0)) {
      tool_ = Tool::select;
      box_armed_ = false;
    }
    note_widget("tool.click");
    ImGui::SameLine();
    if (ImGui::RadioButton("Brush (C)", tool == 1)) {
      tool_ = Tool::brush;
      box_armed_ = false;
    }
    note_widget("tool.brush");
    ImGui::SameLine();
    if (ImGui::RadioButton("Box (B)", tool == 2)) box_armed_ = true;
    note_widget("tool.box");
    float radius = static_cast<float>(brush_radius_);
    ImGui::SetNextItemWidth(150);
    if (ImGui::SliderFloat("Brush radius", &radius, 3.0f, 300.0f, "%.0f px")) brush_radius_ = radius;
    ImGui::Checkbox("Visible vertices only", &visible_only_);
    help_marker("On: only vertices facing the camera and not hidden by the mesh are picked.\n"
                "Off: select through the mesh.");
    ImGui::Text("%d of %d vertices selected", doc_.selection.count(), doc_.rest ? doc_.rest->num_vertices() : 0);
    if (ImGui::Button("All")) {
      doc_.selection.select_all();
      commit("Select all");
    }
    ImGui::SameLine();
    if (ImGui::Button("None")) {
      doc_.selection.clear();
      commit("Select none");
    }
    ImGui::SameLine();
    if (ImGui::Button("Invert")) {
      doc_.selection.invert();
      commit("Invert selection");
    }
  }

  if (ImGui::CollapsingHeader("Handle groups", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_groups_section();
  }
  if (ImGui::CollapsingHeader("Rigidity")) draw_rigidity_section();
  if (ImGui::CollapsingHeader("Ring radius (r-ring)", tool_ == Tool::ring ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
    draw_ring_radius_section();
  }
  if (gizmo_group() >= 0 && ImGui::CollapsingHeader("Transform", ImGuiTreeNodeFlags_DefaultOpen)) {
    draw_transform_section();
  }
  ImGui::End();
}

void EditorApp::draw_rigidity_section() {
  bool painting = tool_ == Tool::paint;
  if (ImGui::Checkbox("Paint rigidity (P)", &painting)) {
    tool_ = painting ? Tool::paint : Tool::select;
    box_armed_ = false;
  }
  note_widget("rigidity.paint");
  help_marker("Per-vertex stiffness k scales each cell's energy: stiff regions bend less.\n"
              "Drag on the mesh: stiffer (toward k = 10). Shift+drag: softer (toward k = 0.1).\n"
              "The solver re-factorizes once when a stroke ends. Saved in the session; undoable.");
  draw_brush_footprint(stiffness_brush_, "paint");
  const auto& k = doc_.session.solver.vertex_stiffness;
  int painted = 0;
  for (double x : k) painted += x != 1.0 ? 1 : 0;
  ImGui::Text("%d vertices painted", painted);
  ImGui::SameLine();
  ImGui::BeginDisabled(k.empty());
  if (ImGui::Button("Reset##rigidity")) reset_rigidity();
  ImGui::EndDisabled();
  ImGui::TextDisabled("%s", stiffness_legend().c_str());
}

// The diverging map's ends and middle (render/color_map.cpp), as stiffness_display_values maps
// the brush's range in log k.
std::string EditorApp::stiffness_legend() const {
  return "blue k = " + format_number(stiffness_brush_.low) + "  -  light grey " +
         format_number(std::sqrt(stiffness_brush_.low * stiffness_brush_.high)) + "  -  red " +
         format_number(stiffness_brush_.high);
}

void EditorApp::draw_ring_radius_section() {
  SolverSettings& s = doc_.session.solver;
  bool painting = tool_ == Tool::ring;
  if (ImGui::Checkbox("Paint ring radius (N)", &painting)) {
    tool_ = painting ? Tool::ring : Tool::select;
    box_armed_ = false;
  }
  note_widget("ring.paint");
  help_marker("r-ring energy (Chen et al. 2017): vertex i's rotation is fitted to its r-ring, so a larger r\n"
              "is stiffer. Drag on the mesh: raise r toward the brush value. Shift+drag: lower toward 1.\n"
              "The solver re-factorizes once when a stroke ends. Saved in the session; undoable.");
  if (s.energy != EnergyVariant::r_ring) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.8f, 0.35f, 1.0f));
    ImGui::TextWrapped("r acts only in the r-ring energy (now %s): a stroke or Estimate r switches to it.",
                       to_string(s.energy).c_str());
    ImGui::PopStyleColor();
    if (ImGui::Button("Use the r-ring energy")) {
      s.energy = EnergyVariant::r_ring;
      commit("Energy r-ring");
    }
    note_widget("ring.use_energy");
  }
  int value = ring_brush_.value;
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderInt("Value r", &value, 1, ring_brush_.max_radius)) ring_brush_.value = value;
  note_widget("ring.value");
  int top = ring_brush_.max_radius;
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderInt("Max r", &top, 2, 16)) {
    ring_brush_.max_radius = top;
    ring_brush_.value = std::min(ring_brush_.value, top);
    stiffness_dirty_ = true;  // the colour scale's top
  }
  help_marker("Top of the brush value, of the colour scale and of Estimate r. r-ring cells grow with r²:\n"
              "large r on a dense mesh makes the factorization and every iteration slower.");
  draw_brush_footprint(ring_brush_, "ring");
  const int painted = ui::ring_radius_painted_count(s.vertex_ring_radius, s.ring_radius);
  int lo = s.ring_radius, hi = s.ring_radius;
  if (!s.vertex_ring_radius.empty()) {
    lo = *std::min_element(s.vertex_ring_radius.begin(), s.vertex_ring_radius.end());
    hi = *std::max_element(s.vertex_ring_radius.begin(), s.vertex_ring_radius.end());
  }
  ImGui::Text("%d vertices with r != %d; r %d..%d", painted, s.ring_radius, lo, hi);
  ImGui::SameLine();
  ImGui::BeginDisabled(s.vertex_ring_radius.empty());
  if (ImGui::Button("Reset##ring")) reset_ring_radius();
  ImGui::EndDisabled();
  note_widget("ring.reset");
  // Steps, not a slider: every change of r is a new factorization, so none while dragging.
  int base = s.ring_radius;
  ImGui::SetNextItemWidth(150);
  if (ImGui::InputInt("Default r", &base, 1, 1, ImGuiInputTextFlags_EnterReturnsTrue)) {
    base = std::clamp(base, 1, kMaxEstimatedRingRadius);
    if (base != s.ring_radius) {
      s.ring_radius = base;
      commit("Default ring radius " + std::to_string(base));
    }
  }
  note_widget("ring.default");
  help_marker("The r of vertices without a painted value (session solver.ring_radius).");
  const bool estimating = ring_estimator_.building(doc_.rest);
  ImGui::BeginDisabled(estimating);
  if (ImGui::Button(estimating ? "Estimating..." : "Estimate r")) estimate_ring_radius();
  ImGui::EndDisabled();
  note_widget("ring.estimate");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  ImGui::SliderFloat("of diagonal", &ring_estimate_fraction_, 0.005f, 0.25f, "%.3f", ImGuiSliderFlags_Logarithmic);
  help_marker("Sets every vertex's r so its r-ring reaches this fraction of the bounding-box diagonal\n"
              "(ring by ring, with the local mean edge length), clamped to [1, Max r]: the same\n"
              "rigidity scale at any mesh resolution. One undo step.");
  ImGui::TextDisabled("colour: r = 1 (violet) .. %d (yellow)", ring_brush_.max_radius);
}

void EditorApp::draw_groups_section() {
  ImGui::BeginDisabled(doc_.selection.empty());
  if (ImGui::Button("New movable group", ImVec2(140, 0))) make_group(HandleRole::movable);
  note_widget("group.new_movable");
  ImGui::SameLine();
  if (ImGui::Button("New anchor group", ImVec2(140, 0))) make_group(HandleRole::anchor);
  note_widget("group.new_anchor");
  ImGui::EndDisabled();
  if (doc_.session.groups.empty()) {
    ImGui::TextWrapped("Select vertices, then make a movable group (it gets a gizmo) and an anchor group "
                       "(held at rest).");
    return;
  }
  std::optional<int> remove;
  // One width for the visibility toggle's two labels ("show" is the wider), and the last column
  // as wide as the toggle and the delete button: a fixed guess had cut the delete buttons off.
  const float toggle_width = ImGui::CalcTextSize("show").x + 2.0f * ImGui::GetStyle().FramePadding.x;
  const float delete_width = ImGui::CalcTextSize("x").x + 2.0f * ImGui::GetStyle().FramePadding.x;
  if (ImGui::BeginTable("groups", 5, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH |
                                         ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 18);
    ImGui::TableSetupColumn("Name", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("Role", ImGuiTableColumnFlags_WidthFixed, 58);
    ImGui::TableSetupColumn("Verts", ImGuiTableColumnFlags_WidthFixed, 40);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, toggle_width + 2.0f + delete_width);
    for (std::size_t i = 0; i < doc_.session.groups.size(); ++i) {
      auto& g = doc_.session.groups[i];
      const int gi = static_cast<int>(i);
      ImGui::PushID(gi);
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::ColorButton("##c", to_imvec(g.color), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
      ImGui::TableNextColumn();
      // A name wider than its column ends in "..." (the tooltip has it whole), not under the role.
      const std::string shown = elided_to_width(g.name, ImGui::GetContentRegionAvail().x);
      if (ImGui::Selectable((shown + "##name").c_str(), doc_.active_group == gi, ImGuiSelectableFlags_AllowDoubleClick)) {
        if (ImGui::IsMouseDoubleClicked(0)) {
          ui::select_group(doc_, gi);
          commit("Select " + g.name);
        } else if (doc_.active_group != gi) {
          doc_.active_group = gi;
          commit("Activate " + g.name);
        }
      }
      note_widget("group." + std::to_string(i));
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s%sClick: make active (gizmo). Double-click: select its vertices.",
                          shown != g.name ? g.name.c_str() : "", shown != g.name ? "\n" : "");
      ImGui::TableNextColumn();
      // In the hues the roles' default colours come in (anchors blue, movable groups warm):
      // the red anchor text was left from when anchors were drawn red.
      ImGui::TextColored(g.role == HandleRole::anchor ? ImVec4(0.45f, 0.7f, 1, 1) : ImVec4(0.98f, 0.66f, 0.3f, 1), "%s",
                         to_string(g.role));
      ImGui::TableNextColumn();
      ImGui::Text("%zu", g.vertices.size());
      ImGui::TableNextColumn();
      ImGui::PushStyleVar(ImGuiStyleVar_FramePadding, ImVec2(ImGui::GetStyle().FramePadding.x, 0.0f));
      const bool toggled = ImGui::Button(g.visible ? "hide" : "show", ImVec2(toggle_width, 0.0f));
      ImGui::PopStyleVar();
      if (toggled) {
        g.visible = !g.visible;
        commit((g.visible ? "Show " : "Hide ") + g.name);
      }
      ImGui::SameLine(0, 2);
      if (ImGui::SmallButton("x")) remove = gi;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Delete this group");
      ImGui::PopID();
    }
    ImGui::EndTable();
  }
  if (remove && groups_may_change("Delete")) {
    const std::string name = doc_.session.groups[static_cast<std::size_t>(*remove)].name;
    ui::delete_group(doc_, *remove);
    commit("Delete " + name);
  }

  const int a = doc_.active_group;
  if (a < 0 || a >= static_cast<int>(doc_.session.groups.size())) return;
  auto& g = doc_.session.groups[static_cast<std::size_t>(a)];
  ImGui::Separator();
  // Refilled when another group is active or this one's name changed under the field (undo,
  // another document with a group at the same index): never a stale name for Enter to apply.
  if (renaming_group_ != a || g.name != rename_source_) {
    rename_buffer_ = g.name;
    rename_source_ = g.name;
    renaming_group_ = a;
  }
  ImGui::SetNextItemWidth(170);
  const bool name_entered = ImGui::InputText("Name", &rename_buffer_, ImGuiInputTextFlags_EnterReturnsTrue);
  note_widget("group.name");
  if (name_entered || ImGui::IsItemDeactivatedAfterEdit()) {
    if (rename_buffer_ != g.name) {
      const std::string old = g.name;
      try {
        const std::string given = ui::rename_group(doc_, a, rename_buffer_);
        rename_buffer_ = given;
        if (given != old) commit("Rename " + old + " to " + given);
      } catch (const InvalidInputError& e) {
        // Said, and the field shows the name the group kept (not the refused text).
        show_notice(std::string("Not renamed: ") + e.what() + "; the group keeps the name '" + old + "'");
        rename_buffer_ = old;
      }
    }
  }
  int role = g.role == HandleRole::anchor ? 0 : 1;
  if (ImGui::RadioButton("Anchor", role == 0) && role != 0) {
    const bool posed = g.translation != Eigen::Vector3d::Zero() ||
                       g.rotation.coeffs() != Eigen::Quaterniond::Identity().coeffs();
    ui::set_group_role(doc_, a, HandleRole::anchor);
    if (posed) {
      // An anchor holds its vertices at rest: say so where the group visibly jumps back, and
      // drop the transform it would otherwise keep unused.
      g.translation = Eigen::Vector3d::Zero();
      g.rotation = Eigen::Quaterniond::Identity();
      show_notice("Anchors hold their vertices at rest: " + g.name + " went back to rest (Ctrl+Z undoes)");
    }
    commit("Make " + g.name + " an anchor");
  }
  ImGui::SameLine();
  if (ImGui::RadioButton("Movable", role == 1) && role != 1) {
    ui::set_group_role(doc_, a, HandleRole::movable);
    commit("Make " + g.name + " movable");
  }
  ImGui::SameLine();
  float color[3] = {static_cast<float>(g.color.x()), static_cast<float>(g.color.y()), static_cast<float>(g.color.z())};
  if (ImGui::ColorEdit3("##colour", color, ImGuiColorEditFlags_NoInputs)) {
    g.color = Eigen::Vector3d(color[0], color[1], color[2]);
    touch();
  }
  if (ImGui::IsItemDeactivatedAfterEdit()) commit("Colour " + g.name);
  if (ImGui::Button("Select vertices")) {
    ui::select_group(doc_, a);
    commit("Select " + g.name);
  }
  ImGui::SameLine();
  if (ImGui::Button("Reset transform")) {
    ui::reset_group_transform(doc_, a);
    commit("Reset " + g.name);
  }
  // Blender's Assign / Remove: the group keeps its name, role, colour and transform (making a
  // new group from the selection had been the only way, and lost them).
  const bool nothing_selected = doc_.selection.empty();
  const auto membership_tooltip = [&](const char* what) {
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("%s", nothing_selected ? "Select vertices first" : what);
  };
  ImGui::BeginDisabled(nothing_selected);
  if (ImGui::Button("Add selected")) add_selection_to_active_group();
  note_widget("group.add_selected");
  membership_tooltip("The selected vertices into this group (taken from others); it keeps its transform");
  ImGui::SameLine();
  if (ImGui::Button("Remove selected")) remove_selection_from_active_group();
  note_widget("group.remove_selected");
  membership_tooltip("The selected vertices out of this group: they are free again");
  ImGui::EndDisabled();
}

void EditorApp::draw_transform_section() {
  const int a = gizmo_group();
  auto& g = doc_.session.groups[static_cast<std::size_t>(a)];
  int mode = gizmo_mode_ == ui::GizmoMode::translate ? 0 : 1;
  if (ImGui::RadioButton("Move (W)", mode == 0)) gizmo_mode_ = ui::GizmoMode::translate;
  note_widget("gizmo.move");
  ImGui::SameLine();
  if (ImGui::RadioButton("Rotate (E)", mode == 1)) gizmo_mode_ = ui::GizmoMode::rotate;
  note_widget("gizmo.rotate");
  int space = gizmo_space_ == ui::GizmoSpace::world ? 0 : 1;
  if (ImGui::RadioButton("World", space == 0)) gizmo_space_ = ui::GizmoSpace::world;
  ImGui::SameLine();
  if (ImGui::RadioButton("Local (L)", space == 1)) gizmo_space_ = ui::GizmoSpace::local;

  double t[3] = {shown(g.translation.x(), 4), shown(g.translation.y(), 4), shown(g.translation.z(), 4)};
  const double step = snap_.translate_step;
  ImGui::SetNextItemWidth(-80);
  const CoordinateFormat t_format = coordinate_format(t);
  // A value every solve would refuse (a vertex a million mesh sizes away) is not taken: the
  // group keeps its transform, the status bar says why, and no history entry is made.
  const GroupTransform frame_start{g.translation, g.rotation, g.pivot};
  // Called right after its field, before take_unless_far: where a refused edit goes back to.
  const auto note_start = [&] {
    if (ImGui::IsItemActivated()) transform_field_start_ = frame_start;
  };
  const auto take_unless_far = [&](const char* field, const auto& apply) {
    apply();
    if (const std::string far = far_target_of(g); !far.empty()) {
      g.translation = transform_field_start_.translation;
      g.rotation = transform_field_start_.rotation;
      g.pivot = transform_field_start_.pivot;
      show_notice(std::string(field) + " refused: it would put " + far);
      // Back where the edit began: nothing to commit, and the solver told only if a value of
      // this edit had been taken (a refusal repeated frame after frame posts nothing).
      if (transform_field_changed_) touch();
      transform_field_changed_ = false;
      return;
    }
    transform_field_changed_ = true;
    touch();
  };
  const auto commit_if_changed = [&](const std::string& label) {
    if (transform_field_changed_) commit(label);
    transform_field_changed_ = false;
  };
  const bool translated = ImGui::DragScalarN("Translate", ImGuiDataType_Double, t, 3, static_cast<float>(step * 0.05),
                                             nullptr, nullptr, t_format.format, t_format.flags);
  note_start();
  if (translated) take_unless_far("Translate", [&] { g.translation = Eigen::Vector3d(t[0], t[1], t[2]); });
  note_widget("transform.translate");  // the three fields and the label, X leftmost
  if (ImGui::IsItemDeactivatedAfterEdit()) commit_if_changed("Edit translation of " + g.name);
  Eigen::Vector3d e = euler_degrees(g.rotation);
  double r[3] = {shown(e.x(), 2), shown(e.y(), 2), shown(e.z(), 2)};
  ImGui::SetNextItemWidth(-80);
  const bool rotated = ImGui::DragScalarN("Rotate XYZ°", ImGuiDataType_Double, r, 3, 0.5f, nullptr, nullptr, "%.2f");
  note_start();
  if (rotated) take_unless_far("Rotate", [&] { g.rotation = from_euler_degrees(Eigen::Vector3d(r[0], r[1], r[2])); });
  if (ImGui::IsItemDeactivatedAfterEdit()) commit_if_changed("Edit rotation of " + g.name);
  double p[3] = {shown(g.pivot.x(), 4), shown(g.pivot.y(), 4), shown(g.pivot.z(), 4)};
  ImGui::SetNextItemWidth(-80);
  const CoordinateFormat p_format = coordinate_format(p);
  const bool pivoted = ImGui::DragScalarN("Pivot", ImGuiDataType_Double, p, 3, static_cast<float>(step * 0.05), nullptr,
                                          nullptr, p_format.format, p_format.flags);
  note_start();
  if (pivoted) {
    take_unless_far("Pivot", [&] {
      // Moving the pivot must not move the vertices: compensate the translation.
      const Eigen::Vector3d np(p[0], p[1], p[2]);
      const Eigen::Matrix3d R = g.rotation.normalized().toRotationMatrix();
      g.translation += (R - Eigen::Matrix3d::Identity()) * (np - g.pivot);
      g.pivot = np;
    });
  }
  note_widget("transform.pivot");
  if (ImGui::IsItemHovered()) {
    // Read as Blender's pivot (where the gizmo is) it looks stale after a move: say what it is.
    const Eigen::Vector3d at = g.pivot + g.translation;
    ImGui::SetTooltip("The point the group turns about, in rest coordinates.\n"
                      "The gizmo sits at pivot + translation: %.4g %.4g %.4g",
                      shown(at.x(), 4), shown(at.y(), 4), shown(at.z(), 4));
  }
  if (ImGui::IsItemDeactivatedAfterEdit()) commit_if_changed("Edit pivot of " + g.name);
  ImGui::TextDisabled("Snapping (hold Ctrl while dragging)");
  float grid = static_cast<float>(snap_.translate_step);
  ImGui::SetNextItemWidth(100);
  // Finite and positive only: an infinite step (1e39 in a float) made every snapped drag NaN.
  if (ImGui::InputFloat("Grid step", &grid, 0.0f, 0.0f, "%.3g") && std::isfinite(grid) && grid > 0) {
    snap_.translate_step = grid;
    snap_step_typed_ = true;  // until another mesh opens
  }
  float angle = static_cast<float>(snap_.angle_step * 180.0 / std::numbers::pi);
  ImGui::SetNextItemWidth(100);
  if (ImGui::InputFloat("Angle step °", &angle, 0.0f, 0.0f, "%.3g") && std::isfinite(angle) && angle > 0 &&
      angle <= 360.0f) {
    snap_.angle_step = angle * std::numbers::pi / 180.0;
  }
}

void EditorApp::draw_right_panel() {
  const float top = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(window_w_) - kRightWidth, top), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(kRightWidth, static_cast<float>(window_h_) - top - kStatusHeight), ImGuiCond_Always);
  ImGui::Begin("Inspect", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoTitleBar);
  if (ImGui::CollapsingHeader("Solver", ImGuiTreeNodeFlags_DefaultOpen)) draw_solver_section();
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) draw_view_section();
  if (ImGui::CollapsingHeader("History", ImGuiTreeNodeFlags_DefaultOpen)) draw_history_section();
  ImGui::End();
}

void EditorApp::draw_solver_section() {
  Session& s = doc_.session;
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("Energy", to_string(s.solver.energy).c_str())) {
    for (EnergyVariant v : kEnergies) {
      if (ImGui::Selectable(to_string(v).c_str(), v == s.solver.energy) && v != s.solver.energy) {
        s.solver.energy = v;
        commit("Energy " + to_string(v));
      }
    }
    ImGui::EndCombo();
  }
  // The variants' own parameter; a change re-factorizes, so it applies once Enter is pressed.
  if (s.solver.energy == EnergyVariant::sr_arap) {
    double alpha = s.solver.sr_alpha;
    ImGui::SetNextItemWidth(150);
    // Beyond the bound the answer no longer changes (one rigid rotation): a larger entry is
    // taken as the bound, as a slider would stop there.
    if (ImGui::InputDouble("Smoothing α", &alpha, 0.0, 0.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) &&
        alpha >= 0.0 && !std::isnan(alpha) && std::min(alpha, kMaxSrAlpha) != s.solver.sr_alpha) {
      s.solver.sr_alpha = std::min(alpha, kMaxSrAlpha);
      commit("SR-ARAP smoothing " + format_number(s.solver.sr_alpha));
    }
    help_marker("SR-ARAP's rotation smoothing weight (Levi & Gotsman 2014), times the surface area:\n"
                "0 = plain ARAP; larger values bend more smoothly (at most 1e6). Enter applies it.");
  } else if (s.solver.energy == EnergyVariant::material) {
    double lambda = s.solver.material_lambda;
    ImGui::SetNextItemWidth(150);
    if (ImGui::InputDouble("Rigidity λ", &lambda, 0.0, 0.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) &&
        lambda > 0.0 && std::min(lambda, kMaxMaterialLambda) != s.solver.material_lambda) {
      s.solver.material_lambda = std::min(lambda, kMaxMaterialLambda);
      commit("Material λ " + format_number(s.solver.material_lambda));
    }
    help_marker("The material energy's penalty λ‖TᵀT − I‖² on each cell's affine map:\n"
                "large λ approaches ARAP (1e8 is ARAP; at most 1e12), small λ lets cells stretch.\n"
                "Enter applies it.");
  }
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("Weights", to_string(s.solver.weights).c_str())) {
    for (WeightPolicy w : {WeightPolicy::clamped, WeightPolicy::raw}) {
      if (ImGui::Selectable(to_string(w).c_str(), w == s.solver.weights) && w != s.solver.weights) {
        s.solver.weights = w;
        commit("Weights " + to_string(w));
      }
    }
    ImGui::EndCombo();
  }
  int cap = s.max_iterations;
  ImGui::SetNextItemWidth(150);
  if (ImGui::InputInt("Iteration cap", &cap, 10, 100, ImGuiInputTextFlags_EnterReturnsTrue) && cap >= 1 &&
      cap != s.max_iterations) {
    s.max_iterations = std::min(cap, 100000);
    commit("Iteration cap " + std::to_string(s.max_iterations));
  }
  double tolerance = s.tolerance;
  ImGui::SetNextItemWidth(150);
  if (ImGui::InputDouble("Tolerance", &tolerance, 0.0, 0.0, "%.1e", ImGuiInputTextFlags_EnterReturnsTrue) &&
      tolerance >= 0.0 && std::isfinite(tolerance) && tolerance != s.tolerance) {  // 1e400 reads as inf
    s.tolerance = tolerance;
    commit("Tolerance");
  }
  int anderson = s.anderson_history;
  ImGui::SetNextItemWidth(150);
  if (ImGui::SliderInt("Anderson", &anderson, 0, 8) && anderson != s.anderson_history) {
    s.anderson_history = anderson;
    touch();
  }
  if (ImGui::IsItemDeactivatedAfterEdit()) commit("Anderson history");
  help_marker(anderson_applies_to(s.solver.energy)
                  ? "Anderson acceleration of the local/global iterations (0 = the paper's plain iterations)."
                  : "Anderson acceleration of the local/global iterations (0 = the paper's plain iterations).\n"
                    "Not used with SR-ARAP: its extrapolated steps are rejected nearly always (the same\n"
                    "iterations for 1.6x the time), so it solves with plain iterations.");

  const LiveStats stats = live_->stats();
  const bool solving_this_document = posted_mesh_ != nullptr;  // else the stats are another one's
  char overlay[96];
  const std::vector<float> curve = energy_history_.curve();
  if (!solving_this_document) {
    std::snprintf(overlay, sizeof overlay, "no solve yet");
  } else if (!std::isfinite(last_energy_)) {  // a pose put back converged, saved without its energy
    std::snprintf(overlay, sizeof overlay, "E not known  (it %d)", last_iteration_);
  } else if (curve.empty()) {
    std::snprintf(overlay, sizeof overlay, "E = %.4g  (it %d)", last_energy_, last_iteration_);
  } else {
    std::snprintf(overlay, sizeof overlay, "E = %.4g  (it %d)  %s%d..%d", last_energy_, last_iteration_,
                  energy_history_.showing_previous() ? "last solve " : "",
                  energy_history_.first_iteration(), energy_history_.last_iteration());
  }
  ImGui::PlotLines("##energy", curve.data(), static_cast<int>(curve.size()), 0, overlay, FLT_MAX, FLT_MAX,
                   ImVec2(ImGui::GetContentRegionAvail().x, 80));
  note_widget("solver.energy_plot");
  ImGui::TextDisabled("energy per iteration of the current solve");
  ImGui::TextWrapped("%s", solver_status_text(stats).c_str());  // "showing the groups as they were ..." is long
  if (!solver_input_error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.55f, 0.45f, 1.0f));
    ImGui::TextWrapped("%s", solver_input_error_.c_str());
    ImGui::PopStyleColor();
  }
  if (!solving_this_document) {
    ImGui::Text("%d vertices%s", doc_.rest ? doc_.rest->num_vertices() : 0,
                solver_input_error_.empty() ? ", nothing to solve" : "");
  } else {
    ImGui::Text("%d vertices, factor %.0f ms%s", doc_.rest ? doc_.rest->num_vertices() : 0,
                1000.0 * stats.last_factorization_seconds, stats.last_precompute_reused ? " (reused)" : "");
    if (stats.last_precompute_reused && ImGui::IsItemHovered())
      ImGui::SetTooltip("Same mesh and solver settings as the last handle set:\nits weights, matrix and ordering were "
                        "reused, only the factorization ran.");
    ImGui::Text("%.0f it/s, %s", stats.iterations_per_second,
                stats.phase == LivePhase::empty ? "no handles"
                : stats.converged              ? "converged"
                : stats.phase == LivePhase::capped ? "iteration cap reached"
                                                    : "not converged yet");
    if (stats.phase == LivePhase::capped && stats.generation == generation_ && solver_input_error_.empty()) {
      const std::string label =
          "Solve on (" + count_text(doc_.session.max_iterations, "more iteration", "more iterations") + ")";
      if (ImGui::Button(label.c_str())) solve_on();
      note_widget("solver.solve_on");
      help_marker("The solve stopped at the iteration cap before the energy settled: run it on from the pose\n"
                  "shown (the cap is the Iteration cap field above).");
    }
  }
  if (ImGui::Button("Reset pose")) reset_pose();
  note_widget("solver.reset_pose");
  ImGui::SameLine();
  if (ImGui::Button("Apply as rest pose")) apply_rest_pose();
  note_widget("solver.apply_rest_pose");
  help_marker("Makes the current pose the new rest shape (the mesh is saved with the session).");
}

void EditorApp::draw_drag_detail_controls() {
  ImGui::Checkbox("Simplify while dragging", &simplify_while_dragging_);
  note_widget("view.simplify");
  help_marker("Software OpenGL pays per triangle. While you drag the camera or a handle, a big mesh\n"
              "is drawn through a simplified triangle list over the same vertices, so the pose,\n"
              "normals and colours are the full mesh's; the full mesh is back when you let go.");
  if (!simplify_while_dragging_) return;
  ImGui::SetNextItemWidth(150);
  ImGui::SliderInt("Triangles", &drag_triangle_budget_edit_, 5000, 200000, "%d", ImGuiSliderFlags_Logarithmic);
  note_widget("view.simplify_budget");
  // Each change rebuilds the list: only once the slider is let go.
  if (ImGui::IsItemDeactivatedAfterEdit()) drag_triangle_budget_ = std::max(drag_triangle_budget_edit_, 1000);
  if (!renderer_mesh_) return;
  if (renderer_mesh_ == simplified_for_ && simplifier_.building(renderer_mesh_)) {
    ImGui::TextDisabled("simplifying... %.1f s", simplifier_.elapsed_seconds());
  } else if (scene_->num_simplified_faces() > 0) {
    ImGui::TextDisabled("dragging draws %d of %d triangles", scene_->num_simplified_faces(), renderer_mesh_->num_faces());
  } else {
    ImGui::TextDisabled("%d triangles: drawn in full", renderer_mesh_->num_faces());
  }
}

void EditorApp::draw_view_section() {
  int shading = scene_style_.flat_shading ? 1 : 0;
  if (ImGui::RadioButton("Smooth", shading == 0)) scene_style_.flat_shading = false;
  ImGui::SameLine();
  if (ImGui::RadioButton("Flat", shading == 1)) scene_style_.flat_shading = true;
  ImGui::SameLine();
  ImGui::Checkbox("Wireframe", &scene_style_.wireframe);
  same_line_if_checkbox_fits("Z up");
  bool z_up = camera_.up_axis == UpAxis::z;
  // Not under a transform or a drag, which hold the screen view they started with.
  ImGui::BeginDisabled(modal_.has_value() || drag_ != Drag::none);
  if (ImGui::Checkbox("Z up", &z_up)) set_up_axis(z_up ? UpAxis::z : UpAxis::y);
  ImGui::EndDisabled();
  note_widget("view.z_up");
  help_marker("The world's up axis: Y (the default), or Z for meshes modelled Z-up (the deformation\n"
              "benchmark's, CAD exports). Orbiting, the standard views and the ground follow it; it is\n"
              "saved with the session's camera.");
  ImGui::Checkbox("Handles", &scene_style_.show_handles);
  ImGui::SameLine();
  ImGui::Checkbox("Rest ghost", &show_ghost_);
  ImGui::SameLine();
  ImGui::Checkbox("Grid", &scene_style_.ground_grid);
  draw_drag_detail_controls();
  int view = static_cast<int>(color_view_);
  ImGui::SetNextItemWidth(150);
  if (ImGui::Combo("Colour", &view, kColorViewNames, kColorViews)) color_view_ = static_cast<ColorView>(view);
  note_widget("view.color");
  help_marker("Distortion: per-vertex local ARAP energy over the cell's rest energy (0 = rigid),\n"
              "computed off the UI thread a few times a second. Rigidity: the painted stiffness.\n"
              "Ring radius: the r-ring energy's per-vertex r.");
  if (shown_color_view() != color_view_)
    ImGui::TextDisabled("showing %s while its brush is active", rigidity_shown() ? "Rigidity" : "Ring radius");
  if (rigidity_shown()) {
    ImGui::TextDisabled("%s", stiffness_legend().c_str());
  } else if (ring_radius_shown()) {
    ImGui::TextDisabled("colour r = 1 .. %d", ring_radius_colour_top_);
  } else if (color_view_ == ColorView::distortion && distortion_valid_) {
    ImGui::TextDisabled("colour 0 .. %.3g (98th pct), max %.3g", distortion_high_, distortion_max_);
  } else if (color_view_ == ColorView::distortion) {
    ImGui::TextDisabled("computing the distortion...");
  }
  if (ImGui::Button("Front")) ui::set_standard_view(camera_, ui::StandardView::front);
  ImGui::SameLine();
  if (ImGui::Button("Right")) ui::set_standard_view(camera_, ui::StandardView::right);
  ImGui::SameLine();
  if (ImGui::Button("Top")) ui::set_standard_view(camera_, ui::StandardView::top);
  ImGui::SameLine();
  if (ImGui::Button("Frame")) frame_view(false);
  ImGui::SameLine();
  if (ImGui::Button("Reset")) {
    camera_.yaw_degrees = OrbitCamera::kDefaultYaw;
    camera_.pitch_degrees = OrbitCamera::kDefaultPitch;
    frame_view(false);
  }
  if (ImGui::Button("Screenshot...")) open_file_dialog(kDialogScreenshot);
  note_widget("view.screenshot");
}

void EditorApp::draw_history_section() {
  if (!history_) return;
  ImGui::BeginChild("history", ImVec2(0, std::max(120.0f, ImGui::GetContentRegionAvail().y)), true);
  std::optional<std::size_t> jump;
  for (std::size_t i = 0; i < history_->size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    const bool current = i == history_->index();
    const bool future = i > history_->index();
    if (future) ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    if (ImGui::Selectable(history_->label(i).c_str(), current)) jump = i;
    note_widget("history." + std::to_string(i));
    if (future) ImGui::PopStyleColor();
    // Keep the current entry in view when it changes (a new edit, undo), not only on opening.
    if (current && (ImGui::IsWindowAppearing() || history_scrolled_to_ != history_->index() ||
                    history_scrolled_size_ != history_->size())) {
      ImGui::SetScrollHereY();
      history_scrolled_to_ = history_->index();
      history_scrolled_size_ = history_->size();
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
  if (jump && *jump != history_->index()) jump_to_history(*jump);
}

void EditorApp::draw_status_bar() {
  const float h = kStatusHeight;
  ImGui::SetNextWindowPos(ImVec2(0, static_cast<float>(window_h_) - h), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(window_w_), h), ImGuiCond_Always);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::Begin("status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::Text("%s", document_title().c_str());
  ImGui::SameLine(0, 24);
  ImGui::TextDisabled("%d selected", doc_.selection.count());
  // Before the items that come and go (the hovered vertex), so the button stays where it is.
  if (!warnings_.empty()) {
    ImGui::SameLine(0, 24);
    const std::string label = std::to_string(warnings_.size()) + (warnings_.size() == 1 ? " warning" : " warnings");
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.8f, 0.35f, 1));
    if (ImGui::SmallButton(label.c_str())) pending_warnings_ = true;
    ImGui::PopStyleColor();
    note_widget("status.warnings");
  }
  if (hover_vertex_ >= 0) {
    ImGui::SameLine(0, 24);
    ImGui::TextDisabled("vertex %d", hover_vertex_);
  }
  if (autosaver_ && autosaver_->failing() && modified()) {
    // Said once as an error; from then on the bar says so until a write succeeds.
    ImGui::SameLine(0, 24);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1), "autosave failing");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", autosaver_->failing()->c_str());
    note_widget("status.autosave_failing");
  } else if (autosaver_ && autosaver_->completed_writes() > 0 && modified()) {
    ImGui::SameLine(0, 24);
    ImGui::TextDisabled("autosaved (%d)", autosaver_->completed_writes());
  }
  const auto age = std::chrono::steady_clock::now() - notice_time_;
  if (!notice_.empty() && age < std::chrono::seconds(6)) {
    ImGui::SameLine(0, 24);
    // One line, cut with "…" where the bar ends (a long path ran off the window), the whole
    // notice on hover.
    const std::string_view first_line = std::string_view(notice_).substr(0, notice_.find('\n'));
    const float room = ImGui::GetContentRegionAvail().x;
    std::string shown(first_line);
    if (first_line.size() < notice_.size() || ImGui::CalcTextSize(shown.c_str()).x > room) {
      const char* fits = first_line.data();
      ImGui::GetFont()->CalcTextSizeA(ImGui::GetFontSize(), std::max(0.0f, room - ImGui::CalcTextSize("…").x), 0.0f,
                                      first_line.data(), first_line.data() + first_line.size(), &fits);
      shown.assign(first_line.data(), fits);
      shown += "…";
    }
    ImGui::TextColored(ImVec4(0.6f, 0.9f, 0.6f, 1), "%s", shown.c_str());
    if (shown.size() != notice_.size() && ImGui::IsItemHovered()) {
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40.0f);
      ImGui::TextUnformatted(notice_.c_str());
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
  }
  ImGui::End();
  ImGui::PopStyleVar();
}

void EditorApp::draw_modals() {
  const ImVec2 center(static_cast<float>(window_w_) * 0.5f, static_cast<float>(window_h_) * 0.5f);
  if (dialog_mode_ != kDialogNone) return;  // one modal at a time; the file dialog is up

  if (recovery_offer_) {
    if (!ImGui::IsPopupOpen("Recover unsaved work?")) ImGui::OpenPopup("Recover unsaved work?");
    ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Recover unsaved work?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      open_modal_ = "recovery";
      ImGui::Text("arapedit found unsaved work on %s,", document_name().c_str());
      ImGui::Text("autosaved at %s before the editor was closed abnormally.", recovery_offer_->modified_at.c_str());
      ImGui::TextDisabled("%s", recovery_offer_->files.session.string().c_str());
      if (ImGui::Button("Restore", ImVec2(120, 0))) {
        ImGui::CloseCurrentPopup();
        restore_recovery();
      }
      note_widget("recovery.restore");
      ImGui::SameLine();
      if (ImGui::Button("Discard", ImVec2(120, 0))) {
        ImGui::CloseCurrentPopup();
        discard_recovery();
      }
      note_widget("recovery.discard");
      ImGui::SameLine();
      ImGui::TextDisabled("Ctrl+Q quits; the next start asks again");
      // The question need not be answered to leave: the recovery file stays for the next start.
      if (ImGui::IsKeyPressed(GLFW_KEY_Q, false) && ImGui::GetIO().KeyCtrl) request_quit();
      ImGui::EndPopup();
    }
    return;
  }

  if (!errors_.empty()) {
    if (!ImGui::IsPopupOpen("Error")) {
      ImGui::OpenPopup("Error");
      error_shown_frame_ = ImGui::GetFrameCount();
    }
    ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0), ImVec2(760, 600));
    if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      open_modal_ = "error";
      ImGui::PushTextWrapPos(700);
      ImGui::TextUnformatted(errors_.front().message.c_str());
      ImGui::PopTextWrapPos();
      if (errors_.size() > 1) ImGui::TextDisabled("(%zu more)", errors_.size() - 1);
      const bool key_after_shown = ImGui::GetFrameCount() > error_shown_frame_ &&
                                   (ImGui::IsKeyPressed(GLFW_KEY_ENTER, false) ||
                                    ImGui::IsKeyPressed(GLFW_KEY_KP_ENTER, false) ||
                                    ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false));
      const bool dismissed = ImGui::Button("OK", ImVec2(120, 0)) || key_after_shown;
      note_widget("error.ok");
      bool acted = false;  // a button below took the error: the next one waits for its own frame
      if (dismissed) {
        errors_.pop_front();
        error_shown_frame_ = ImGui::GetFrameCount();  // the next error waits for its own key press
        ImGui::CloseCurrentPopup();
      } else if (errors_.front().relink_session) {
        // The session's mesh was edited in place (same vertex count): what `session relink` does.
        ImGui::SameLine();
        if (ImGui::Button("Take the mesh as it is")) {
          acted = true;
          const std::filesystem::path session = *errors_.front().relink_session;
          errors_.pop_front();
          error_shown_frame_ = ImGui::GetFrameCount();
          ImGui::CloseCurrentPopup();
          // Not open_path: leaving the open document was answered when this open began.
          open_now(session, MeshChange::take_as_is);
        }
        note_widget("error.relink");
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("Open the session with its mesh as the file is now: right when its vertices are the\n"
                            "same ones in the same order (moved or nudged in another tool). A saved pose is\n"
                            "dropped; save to keep the session linked to the mesh.");
      }
      if (!dismissed && !acted && errors_.front().locate_session) {
        // The session's mesh moved or was replaced: pick the file, as `session relink` does.
        ImGui::SameLine();
        if (ImGui::Button("Locate the mesh...")) {
          const ErrorBox box = errors_.front();
          errors_.pop_front();
          error_shown_frame_ = ImGui::GetFrameCount();
          ImGui::CloseCurrentPopup();
          locate_mesh_of(box);
        }
        note_widget("error.locate");
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("Pick the mesh file to open the session with: the session then names it (save to keep\n"
                            "that). Its vertices must be the same ones in the same order: the groups name them by\n"
                            "index.");
      }
      ImGui::EndPopup();
    }
    return;
  }

  if (asking_unread_fields_) {
    if (!ImGui::IsPopupOpen("Save drops fields")) ImGui::OpenPopup("Save drops fields");
    ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Save drops fields", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      open_modal_ = "unread_fields";
      std::string fields;
      for (const std::string& f : unread_fields_) fields += (fields.empty() ? "" : ", ") + f;
      ImGui::Text("%s holds fields this version of arapedit does not read:", document_name().c_str());
      ImGui::TextWrapped("%s", fields.c_str());
      ImGui::TextUnformatted("Saving over it writes the session without them (a newer arapedit may need them).");
      const auto answered = [&] {
        ImGui::CloseCurrentPopup();
        asking_unread_fields_ = false;
      };
      if (ImGui::Button("Save anyway", ImVec2(120, 0))) {
        answered();
        unread_fields_accepted_ = true;
        if (pending_ != Pending::none) save_then_continue_ = true;  // a quit or open waits for this save
        save(false);
      }
      note_widget("unread.save");
      ImGui::SameLine();
      if (ImGui::Button("Save as...", ImVec2(120, 0))) {
        answered();
        if (pending_ != Pending::none) save_then_continue_ = true;
        save(true);  // another file keeps this one whole (the dialog suggests a free name)
      }
      note_widget("unread.save_as");
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
        answered();
        save_then_continue_ = false;
        pending_ = Pending::none;
      }
      note_widget("unread.cancel");
      ImGui::EndPopup();
    }
    return;
  }

  if (pending_ != Pending::none) {
    if (!ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
    ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      open_modal_ = "unsaved";
      ImGui::Text("Save the changes to %s before %s?", document_name().c_str(),
                  pending_ == Pending::quit ? "quitting" : "opening another file");
      if (relinked_unsaved_ && !content_modified())
        ImGui::TextDisabled("(opened with another mesh file: the session on disk still names the old one)");
      if (ImGui::Button("Save", ImVec2(120, 0))) {
        ImGui::CloseCurrentPopup();
        save_then_continue_ = true;
        save(false);  // continues in save_to once the file is written
        if (dialog_mode_ == kDialogNone && !save_then_continue_) pending_ = Pending::none;
      }
      note_widget("unsaved.save");
      ImGui::SameLine();
      if (ImGui::Button("Don't save", ImVec2(120, 0))) {
        ImGui::CloseCurrentPopup();
        const Pending what = pending_;
        pending_ = Pending::none;
        if (what == Pending::quit) {
          clear_autosave();
          quit_confirmed_ = true;
        } else {
          // The changes are given up only once the other file is installed (finish_open): an
          // open that fails leaves them on screen, still unsaved, with their recovery file.
          open_now(pending_path_, pending_mesh_change_);
        }
      }
      note_widget("unsaved.discard");
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) {
        ImGui::CloseCurrentPopup();
        pending_ = Pending::none;
        save_then_continue_ = false;
      }
      note_widget("unsaved.cancel");
      ImGui::EndPopup();
    }
    return;
  }

  if (pending_warnings_) {
    ImGui::OpenPopup("Warnings");
    pending_warnings_ = false;
  }
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Warnings", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    open_modal_ = "warnings";
    ImGui::PushTextWrapPos(700);
    for (const std::string& w : warnings_) {
      // Bullet, then wrapped text: BulletText does not wrap, and a long path spread it over the window.
      ImGui::Bullet();
      ImGui::SameLine();
      ImGui::TextUnformatted(w.c_str());
    }
    ImGui::PopTextWrapPos();
    if (ImGui::Button("Close", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    note_widget("warnings.close");
    ImGui::EndPopup();
  }

  if (pending_help_) {
    ImGui::OpenPopup("Mouse and keyboard");
    pending_help_ = false;
  }
  ImGui::SetNextWindowPos(center, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  // Sized to the window, the descriptions wrapped and the rows scrolled: sized to its text it
  // ran off a 1024×640 window with no way to read the rest.
  ImGui::SetNextWindowSize(ImVec2(std::min(static_cast<float>(window_w_) - 40.0f, 1000.0f),
                                  std::min(static_cast<float>(window_h_) - 60.0f, 780.0f)),
                           ImGuiCond_Always);
  if (ImGui::BeginPopupModal("Mouse and keyboard", nullptr, ImGuiWindowFlags_NoResize)) {
    open_modal_ = "help";
    ImGui::BeginChild("controls.scroll", ImVec2(0, -ImGui::GetFrameHeightWithSpacing()));
    if (ImGui::BeginTable("controls", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
      ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthFixed);
      ImGui::TableSetupColumn("what", ImGuiTableColumnFlags_WidthStretch);
      for (const auto& row : kControls) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(row[0]);
        ImGui::TableNextColumn();
        ImGui::TextWrapped("%s", row[1]);
      }
      ImGui::EndTable();
    }
    ImGui::EndChild();
    if (ImGui::Button("Close", ImVec2(120, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void EditorApp::write_debug_status() {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_status_write_ < std::chrono::milliseconds(100)) return;
  last_status_write_ = now;
  try {
    nlohmann::json j;
    int wx = 0, wy = 0;
    glfwGetWindowPos(window_, &wx, &wy);
    j["frame"] = frames_;
    j["fps"] = frames_per_second();
    j["window"] = {{"x", wx}, {"y", wy}, {"width", window_w_}, {"height", window_h_}};
    j["document"] = document_path_ ? document_path_->string() : std::string();
    j["modified"] = modified();
    j["saves"] = saves_;
    j["vertices"] = doc_.rest ? doc_.rest->num_vertices() : 0;
    j["faces"] = doc_.rest ? doc_.rest->num_faces() : 0;
    if (doc_.rest && positions_.rows() == doc_.rest->V.rows()) {
      // The pose on screen, in two numbers and the hash a session saves of it: tests compare
      // poses (undo, redo, reopen) without exporting.
      j["pose"] = {{"version", pose_version_},
                   {"hash", hex64(pose_hash(positions_))},
                   {"displacement_sum", (positions_ - doc_.rest->V).rowwise().norm().sum()},
                   {"max_displacement", (positions_ - doc_.rest->V).rowwise().norm().maxCoeff()}};
    }
    j["simplified_faces"] = scene_->num_simplified_faces();
    j["simplify_while_dragging"] = simplify_while_dragging_;
    j["drawing_simplified"] = wants_simplified_surface() && scene_->num_simplified_faces() > 0;
    j["selected"] = doc_.selection.count();
    j["hover_vertex"] = hover_vertex_;
    j["active_group"] = doc_.active_group;
    j["modal"] = open_modal_;
    j["dialog_overwrite_asked"] = overwrite_asked_ ? overwrite_asked_->string() : std::string();
    j["dialog_overwrite_names"] = overwrite_asked_ ? overwrite_names_ : std::string();
    j["dialog_refusal"] = dialog_refusal_;
    j["dialog_recent_open"] = recent_list_open_;
    j["dialog_file_name"] = browser_.file_name;
    j["group_name_field"] = rename_buffer_;
    j["dialog"] = dialog_mode_;
    std::vector<std::string> error_messages;
    for (const ErrorBox& e : errors_) error_messages.push_back(e.message);
    j["errors"] = error_messages;
    j["warnings"] = warnings_;
    j["notice"] = notice_;
    {
      // Characters of the shown names and paths the font atlas still draws as '?'.
      int missing_glyphs = 0;
      const ImFont* font = ImGui::GetFont();
      for_each_shown_text([&](std::string_view text) {
        for (std::size_t i = 0; i < text.size();) {
          const char32_t c = next_code_point(text, i);
          if (c >= 0x100 && c <= 0xFFFF && font->FindGlyphNoFallback(static_cast<ImWchar>(c)) == nullptr)
            ++missing_glyphs;
        }
      });
      j["missing_glyphs"] = missing_glyphs;
    }
    j["recovery_offered"] = recovery_offer_.has_value();
    j["autosaves"] = autosaver_ ? autosaver_->completed_writes() : 0;
    j["autosave_failing"] = autosaver_ && autosaver_->failing() ? *autosaver_->failing() : std::string();
    j["recovery_file"] = autosaver_ ? autosaver_->files().session.string() : std::string();
    j["history"] = history_ ? history_->size() : 0;
    j["history_index"] = history_ ? history_->index() : 0;  // the entry on screen
    add_open_status(j);
    {
      // Frame time split (ms): mean and worst over the last 120 frames drawn.
      std::array<double, 4> mean{};
      double worst_total = 0.0;
      int count = 0;
      for (const auto& p : phase_ms_) {
        const double total = p[0] + p[1] + p[2] + p[3];
        if (total <= 0.0) continue;  // the idle wait is not in these phases: every frame counts
        for (int i = 0; i < 4; ++i) mean[static_cast<std::size_t>(i)] += p[static_cast<std::size_t>(i)];
        worst_total = std::max(worst_total, total);
        ++count;
      }
      for (double& m : mean) m = count > 0 ? m / count : 0.0;
      j["frame_ms"] = {{"update", mean[0]}, {"scene", mean[1]}, {"imgui", mean[2]}, {"swap", mean[3]},
                       {"worst_total", worst_total}, {"frames", count},
                       {"status_write", status_write_ms_}};
    }
    int painted = 0;
    for (double x : doc_.session.solver.vertex_stiffness) painted += x != 1.0 ? 1 : 0;
    j["color_view"] = color_view_ == ColorView::distortion  ? "distortion"
                      : color_view_ == ColorView::stiffness ? "stiffness"
                      : color_view_ == ColorView::ring_radius ? "ring_radius"
                                                              : "none";
    j["tool"] = tool_ == Tool::paint ? "paint" : tool_ == Tool::ring ? "ring" : tool_ == Tool::brush ? "brush" : "select";
    j["box_armed"] = box_armed_;
    j["snap_translate_step"] = snap_.translate_step;
    j["z_up"] = camera_.up_axis == UpAxis::z;
    j["painted_vertices"] = painted;
    {
      const SolverSettings& s = doc_.session.solver;
      const auto& r = s.vertex_ring_radius;
      j["energy"] = to_string(s.energy);
      j["ring_radius"] = {{"default", s.ring_radius},
                          {"painted", ui::ring_radius_painted_count(r, s.ring_radius)},
                          {"stored", r.size()},
                          {"min", r.empty() ? s.ring_radius : *std::min_element(r.begin(), r.end())},
                          {"max", r.empty() ? s.ring_radius : *std::max_element(r.begin(), r.end())},
                          {"brush_value", ring_brush_.value},
                          {"brush_max", ring_brush_.max_radius}};
      j["shown_field"] = scalar_mode_ == ColorView::ring_radius ? "ring_radius"
                         : scalar_mode_ == ColorView::stiffness ? "stiffness"
                         : scalar_mode_ == ColorView::distortion ? "distortion"
                                                                 : "none";
    }
    j["distortion_max"] = distortion_valid_ ? distortion_max_ : -1.0;
    j["energy_plot_points"] = energy_history_.curve().size();
    const LiveStats stats = live_->stats();
    j["solver"] = {{"phase", to_string(stats.phase)}, {"converged", stats.converged}, {"iteration", last_iteration_},
                   {"iterations_per_second", stats.iterations_per_second},
                   {"factorization_seconds", stats.last_factorization_seconds},
                   {"generation", stats.generation}, {"posted_generation", generation_},
                   {"frames", stats.frames_published}, {"previews", stats.previews},
                   {"update_latency_ms", 1e3 * stats.last_update_latency_seconds}};
    nlohmann::json groups = nlohmann::json::array();
    for (const auto& g : doc_.session.groups) {
      groups.push_back({{"name", g.name},
                        {"role", to_string(g.role)},
                        {"vertices", g.vertices.size()},
                        {"translation", {g.translation.x(), g.translation.y(), g.translation.z()}}});
    }
    j["groups"] = groups;
    nlohmann::json widgets = nlohmann::json::object();
    for (const auto& [name, r] : widgets_) widgets[name] = {r[0], r[1], r[2], r[3]};
    j["widgets"] = widgets;
    if (doc_.rest) {
      // A probe for tests: the visible vertex farthest along +x (the end of the cactus's
      // right arm in the default view), where a click lands on the surface.
      const ui::ScreenView view = screen_view();
      // It depends only on the pose, the view and the window: recomputed when one changes (it
      // projects every vertex, 0.1 s a write on 2.7M vertices, and may refit the BVH).
      const std::array<double, 13> key = {static_cast<double>(pose_version_), static_cast<double>(bvh_version_),
                                          camera_.target.x(), camera_.target.y(),
                                          camera_.target.z(), camera_.distance, camera_.yaw_degrees,
                                          camera_.pitch_degrees, camera_.fov_y_degrees, camera_.scene_radius,
                                          static_cast<double>(window_w_), static_cast<double>(window_h_),
                                          visible_only_ ? 1.0 : 0.0};
      // Not during a drag: the pose changes every frame then, and tests probe a settled pose
      // (recomputing it would load the frames a frame-rate test measures).
      if ((key != probe_key_ || probe_mesh_ != doc_.rest) && !interacting()) {
        probe_key_ = key;
        probe_mesh_ = doc_.rest;
        ensure_bvh();
        // Candidates sorted by x, tested with a ray cast until one is the picked vertex.
        std::vector<std::pair<double, int>> candidates;
        for (int v = 0; v < positions_.rows(); ++v) {
          const auto p = view.project(positions_.row(v).transpose());
          if (!p.in_front || p.pixel.x() < kLeftWidth + 10 || p.pixel.x() > window_w_ - kRightWidth - 10 ||
              p.pixel.y() < 40 || p.pixel.y() > window_h_ - 40) {
            continue;
          }
          candidates.emplace_back(-positions_(v, 0), v);
        }
        // Only the first 2,000 are ever tried: a partial sort, not O(V log V) on a 2.7M-vertex mesh.
        const auto tried = std::min<std::size_t>(candidates.size(), 2000);
        std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(tried), candidates.end());
        int best = -1;
        for (std::size_t i = 0; i < candidates.size() && i < 2000 && best < 0; ++i) {
          const int v = candidates[i].second;
          const auto p = view.project(positions_.row(v).transpose());
          const auto pick = ui::pick_surface(bvh_, view.ray_through_pixel(p.pixel), ui::FaceFilter::front_facing);
          if (pick && pick->vertex == v) best = v;
        }
        probe_vertex_ = best;
      }
      if (probe_vertex_ >= 0 && probe_vertex_ < positions_.rows()) {
        const auto p = view.project(positions_.row(probe_vertex_).transpose());
        j["probe"] = {{"vertex", probe_vertex_}, {"pixel", {p.pixel.x(), p.pixel.y()}}};
      }
      if (drag_ == Drag::gizmo && gizmo_drag_) j["gizmo_drag_text"] = gizmo_drag_text();  // the HUD's readout
      if (const auto layout = gizmo_layout()) {
        nlohmann::json gizmo;
        gizmo["center"] = {layout->center().x(), layout->center().y()};
        gizmo["mode"] = layout->mode() == ui::GizmoMode::translate ? "translate" : "rotate";
        for (const auto& line : layout->axes()) {
          gizmo[ui::to_string(line.part)] = {{"from", {line.from.x(), line.from.y()}},
                                             {"to", {line.to.x(), line.to.y()}},
                                             {"visible", line.visible}};
        }
        for (const auto& ring : layout->rings()) {
          // Points on the camera-facing half, in order along the ring (where a drag can grab it).
          nlohmann::json points = nlohmann::json::array();
          for (std::size_t i = 0; i < ring.points.size(); ++i) {
            if (i < ring.front.size() && ring.front[i]) points.push_back({ring.points[i].x(), ring.points[i].y()});
          }
          gizmo[ui::to_string(ring.part)] = {{"points", points}};
        }
      j["gizmo"] = gizmo;
      }
      if (gizmo_group() >= 0) {
        const auto& g = doc_.session.groups[static_cast<std::size_t>(gizmo_group())];
        Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
        for (int v : g.vertices) {
          const auto p = view.project(positions_.row(v).transpose());
          lo = lo.cwiseMin(p.pixel);
          hi = hi.cwiseMax(p.pixel);
        }
        j["active_group_screen_box"] = {lo.x(), lo.y(), hi.x(), hi.y()};
      }
    }
    write_file_atomically(*options_.debug_status, j.dump(1));
    status_write_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - now).count();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arapedit: debug status: %s\n", e.what());
  }
}

}  // namespace arapedit::editor
