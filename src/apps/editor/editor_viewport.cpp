// EditorApp: viewport input (camera, picking, selection tools, gizmo drags, Blender-style
// modal transforms, keyboard shortcuts) and the overlays drawn over the 3D view with ImGui's
// background draw list (gizmo, brush, box, hover, rest ghost, HUD).
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "apps/editor/editor_app.h"
#include "apps/editor/quick_input_events.h"

#include "geometry/mesh_simplification.h"
#include "geometry/errors.h"
#include "live/live_session.h"
#include "ui/camera_controller.h"
#include "ui/picking.h"
#include "ui/selection.h"

namespace arapedit::editor {

namespace {

constexpr double kClickSlop = 4.0;  // pixels a press may move and still count as a click

ImVec2 iv(const Eigen::Vector2d& p) { return {static_cast<float>(p.x()), static_cast<float>(p.y())}; }

ImU32 rgba(float r, float g, float b, float a = 1.0f) { return ImGui::GetColorU32(ImVec4(r, g, b, a)); }

ImU32 axis_color(int axis, bool highlight, float alpha = 1.0f) {
  if (highlight) return rgba(1.0f, 0.85f, 0.25f, alpha);
  switch (axis) {
    case 0: return rgba(0.93f, 0.27f, 0.30f, alpha);
    case 1: return rgba(0.47f, 0.80f, 0.20f, alpha);
    default: return rgba(0.27f, 0.52f, 0.97f, alpha);
  }
}

bool key_pressed(int key) { return ImGui::IsKeyPressed(key, false); }

}  // namespace

Eigen::Vector2d EditorApp::mouse() const {
  const ImVec2 m = ImGui::GetIO().MousePos;
  return {m.x, m.y};
}

ui::ScreenView EditorApp::screen_view() const { return ui::screen_view_of(camera_, window_w_, window_h_); }

int EditorApp::gizmo_group() const {
  const int g = doc_.active_group;
  if (g < 0 || g >= static_cast<int>(doc_.session.groups.size())) return -1;
  const HandleGroup& group = doc_.session.groups[static_cast<std::size_t>(g)];
  return group.role == HandleRole::movable && group.visible ? g : -1;
}

std::optional<ui::GizmoLayout> EditorApp::gizmo_layout() const {
  const int g = gizmo_group();
  if (g < 0) return std::nullopt;
  try {
    const ui::ScreenView view = screen_view();
    const ui::GizmoPose pose =
        ui::group_gizmo_pose(doc_.session.groups[static_cast<std::size_t>(g)], gizmo_space_);
    return ui::GizmoLayout(pose, gizmo_mode_, view, gizmo_style_);
  } catch (const InvalidInputError&) {
    return std::nullopt;  // pivot behind the camera
  }
}

// Above this many triangles the BVH is built off the UI thread (about a second per million).
constexpr int kBackgroundBvhFaces = 400000;

void EditorApp::take_bvh() {
  std::optional<MeshTaskResult<ui::TriangleBvh>> built = bvh_builder_.take();
  if (!built) return;
  if (built->mesh != doc_.rest) return;  // the document moved on (undo, another file)
  if (!built->error.empty()) {
    report_error("Picking is unavailable: " + built->error);
    return;
  }
  bvh_ = std::move(built->value);
  bvh_mesh_ = doc_.rest;
  // Built over the rest positions: a pose shown meanwhile is a refit away.
  bvh_stale_ = positions_.rows() != doc_.rest->V.rows() || positions_ != doc_.rest->V;
  visibility_.reset();
  ++bvh_version_;
  if (last_open_.picking_ready == 0.0 && last_open_.vertices == doc_.rest->num_vertices()) {
    last_open_.picking = built->seconds;
    last_open_.picking_ready = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_started_).count();
  }
}

void EditorApp::start_bvh_build(std::shared_ptr<const Mesh> mesh) {
  bvh_builder_.start(std::move(mesh), [](const Mesh& m) { return ui::TriangleBvh(m.V, m.F); });
}

// Below this many times the budget, drawing the full mesh costs little more than a simplified one.
constexpr double kSimplifyAboveBudget = 1.5;

void EditorApp::sync_simplified_surface() {
  if (std::optional<MeshTaskResult<Eigen::MatrixX3i>> built = simplifier_.take()) {
    if (built->mesh == renderer_mesh_ && built->mesh == simplified_for_) {  // else superseded
      if (!built->error.empty()) {
        report_error("Dragging draws the full mesh: simplifying it failed: " + built->error);
      } else {
        scene_->set_simplified_faces(built->value);
      }
    }
  }
  const bool wanted = simplify_while_dragging_ && renderer_mesh_ &&
                      renderer_mesh_->num_faces() > kSimplifyAboveBudget * drag_triangle_budget_;
  if (!wanted || (simplified_for_ == renderer_mesh_ && simplified_target_for_ == drag_triangle_budget_)) return;
  simplified_for_ = renderer_mesh_;
  simplified_target_for_ = drag_triangle_budget_;
  const int target = drag_triangle_budget_;
  simplifier_.start(renderer_mesh_, [target](const Mesh& mesh) {
    return simplify_by_vertex_removal(mesh.V, mesh.F, {.target_faces = target}).F;
  });
}

bool EditorApp::interacting() const {
  return drag_ == Drag::orbit || drag_ == Drag::pan || drag_ == Drag::gizmo || modal_.has_value();
}

bool EditorApp::picking_pending() {
  if (!doc_.rest || !bvh_builder_.building(doc_.rest)) return false;
  show_notice("The picking structure is still being built: selection waits for it");
  return true;
}

void EditorApp::ensure_bvh() {
  if (!doc_.rest) return;
  if (bvh_builder_.building(doc_.rest)) return;  // not yet: picks find nothing meanwhile
  if (bvh_mesh_ != doc_.rest || bvh_.num_faces() != doc_.rest->num_faces() ||
      bvh_.positions().rows() != positions_.rows()) {
    if (doc_.rest->num_faces() >= kBackgroundBvhFaces) {
      start_bvh_build(doc_.rest);
      bvh_ = ui::TriangleBvh();
      bvh_mesh_.reset();
      visibility_.reset();
      ++bvh_version_;
      return;
    }
    bvh_ = ui::TriangleBvh(positions_, doc_.rest->F);
    bvh_mesh_ = doc_.rest;
    bvh_stale_ = false;
    visibility_.reset();
    ++bvh_version_;
  } else if (bvh_stale_) {
    bvh_.refit(positions_);
    bvh_stale_ = false;
    visibility_.reset();
    ++bvh_version_;
  }
}

void EditorApp::update_hover() {
  const Eigen::Vector2d m = mouse();
  ensure_bvh();
  if (m == hover_mouse_ && hover_bvh_version_ == bvh_version_) return;
  hover_mouse_ = m;
  hover_bvh_version_ = bvh_version_;
  hover_vertex_ = -1;
  hover_hit_ = false;
  if (bvh_.empty()) return;
  const ui::Ray ray = screen_view().ray_through_pixel(m);
  const auto pick = ui::pick_surface(bvh_, ray, visible_only_ ? ui::FaceFilter::front_facing : ui::FaceFilter::any);
  if (pick) {
    hover_vertex_ = pick->vertex;
    hover_point_ = pick->point;
    hover_hit_ = true;
  }
}

double EditorApp::visible_view_aspect() const {
  // Framing fits the part of the view between the side panels (about centred on the window's
  // middle, 306 and 316 points wide), not the whole window: F had put the hand under the panels.
  const double panels = (show_left_ ? kLeftPanelWidth : 0.0) + (show_right_ ? kRightPanelWidth : 0.0);
  return std::max(window_w_ - panels, 50.0) / std::max(window_h_, 1);
}

void EditorApp::frame_view(bool selection_only) {
  if (!doc_.rest) return;
  std::vector<int> vertices;
  if (selection_only) {
    vertices = doc_.selection.indices();
    if (vertices.empty() && gizmo_group() >= 0) {
      vertices = doc_.session.groups[static_cast<std::size_t>(gizmo_group())].vertices;
    }
  }
  const BoundingBox box = vertices.empty() ? bounding_box_of_faces(positions_, doc_.rest->F)
                                           : ui::bounding_box_of(positions_, vertices);
  ui::frame_box(camera_, box, visible_view_aspect());
  if (vertices.empty()) camera_.scene_radius = 0.5 * box.diagonal();
}

// What a gizmo drag has done so far, as Blender's header says it ("Rotate Z: -46.5°"): the
// Transform panel shows the group's whole transform as Euler angles, which do not tell how
// far one drag turned.
std::string EditorApp::gizmo_drag_text() const {
  using ui::GizmoPart;
  const GizmoPart part = gizmo_drag_->part();
  char text[160];
  if (part >= GizmoPart::ring_x) {
    const char* about = part == GizmoPart::ring_x   ? "Rotate X"
                        : part == GizmoPart::ring_y ? "Rotate Y"
                        : part == GizmoPart::ring_z ? "Rotate Z"
                        : part == GizmoPart::ring_view ? "Rotate about the view"
                                                       : "Rotate freely";
    const bool local = gizmo_space_ == ui::GizmoSpace::local && part >= GizmoPart::ring_x && part <= GizmoPart::ring_z;
    std::snprintf(text, sizeof text, "%s%s: %.1f°   (Ctrl snaps, Esc or right-click cancels)", about,
                  local ? " (local)" : "", gizmo_delta_.angle * 180.0 / std::numbers::pi);
  } else {
    const Eigen::Vector3d& t = gizmo_delta_.translation;
    const char* along = part == GizmoPart::axis_x ? "Move X" : part == GizmoPart::axis_y ? "Move Y"
                        : part == GizmoPart::axis_z ? "Move Z" : part == GizmoPart::screen ? "Move" : "Move in plane";
    // The components are the world's; an axis of the local frame is named so.
    const bool local = gizmo_space_ == ui::GizmoSpace::local && part >= GizmoPart::axis_x && part <= GizmoPart::plane_xy;
    std::snprintf(text, sizeof text,
                  "%s%s: %.4g %.4g %.4g in world (distance %.4g)   (Ctrl snaps, Esc or right-click cancels)", along,
                  local ? " (local)" : "", t.x(), t.y(), t.z(), t.norm());
  }
  return text;
}

void EditorApp::start_modal(ui::ModalKind kind) {
  const int g = gizmo_group();
  if (g < 0) {
    // Say what stops it: a hidden active group is easy to forget (the gizmo hides with it).
    const int a = doc_.active_group;
    const bool hidden_movable = a >= 0 && a < static_cast<int>(doc_.session.groups.size()) &&
                                doc_.session.groups[static_cast<std::size_t>(a)].role == HandleRole::movable &&
                                !doc_.session.groups[static_cast<std::size_t>(a)].visible;
    show_notice(hidden_movable ? "G / R: the active group '" + doc_.session.groups[static_cast<std::size_t>(a)].name +
                                     "' is hidden: click its 'show' in the Groups panel to move it"
                               : "G / R move the active movable group: make or pick one first");
    return;
  }
  modal_group_ = g;
  modal_start_group_ = doc_.session.groups[static_cast<std::size_t>(g)];
  modal_.emplace(kind, ui::group_gizmo_pose(modal_start_group_, ui::GizmoSpace::local), screen_view(), mouse());
}

void EditorApp::finish_modal(bool confirm) {
  if (!modal_) return;
  const bool grab = modal_->kind() == ui::ModalKind::grab;
  modal_.reset();
  auto& group = doc_.session.groups[static_cast<std::size_t>(modal_group_)];
  if (const std::string far = confirm ? far_target_of(group) : std::string(); !far.empty()) {
    show_notice(std::string(grab ? "Grab" : "Rotate") + " refused: it would put " + far);
    confirm = false;
  }
  if (!confirm) {
    group = modal_start_group_;
    return_to_current_entry();
    return;
  }
  if (group.translation != modal_start_group_.translation ||
      group.rotation.coeffs() != modal_start_group_.rotation.coeffs()) {
    commit((grab ? "Grab " : "Rotate ") + group.name);
  } else {
    return_to_current_entry();  // confirmed where it started: nothing happened
  }
}

void EditorApp::cancel_gizmo_drag() {
  if (drag_ != Drag::gizmo) return;
  doc_.session.groups[static_cast<std::size_t>(drag_group_)] = drag_start_group_;
  gizmo_drag_.reset();
  drag_ = Drag::none;
  return_to_current_entry();
}

void EditorApp::handle_shortcuts() {
  ImGuiIO& io = ImGui::GetIO();
  if (options_.trace_input) {
    for (int k = 0; k < 512; ++k) {
      if (ImGui::IsKeyPressed(k, false)) {
        const ImGuiContext& g = *ImGui::GetCurrentContext();
        std::fprintf(stderr, "arapedit: frame %llu: key %d pressed, ctrl %d, want keyboard %d, active id %u in %s, nav %s\n",
                     static_cast<unsigned long long>(frames_), k, io.KeyCtrl ? 1 : 0, io.WantCaptureKeyboard ? 1 : 0,
                     g.ActiveId, g.ActiveIdWindow ? g.ActiveIdWindow->Name : "-",
                     g.NavWindow ? g.NavWindow->Name : "-");
      }
    }
  }
  if (io.WantCaptureKeyboard || !doc_.rest) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift, alt = io.KeyAlt;

  if (modal_) {
    // Ctrl only snaps here: Ctrl+Z (undo's habit) cancels the transform; other chords with Ctrl,
    // Alt or Super (redo's Ctrl+Shift+Z and Ctrl+Y among them) are not axis keys or digits.
    if (ctrl && !shift && key_pressed(GLFW_KEY_Z)) {
      finish_modal(false);
      return;
    }
    const bool plain_key = !ctrl && !alt && !io.KeySuper;
    if (plain_key && key_pressed(GLFW_KEY_X)) modal_->toggle_axis(0);
    if (plain_key && key_pressed(GLFW_KEY_Y)) modal_->toggle_axis(1);
    if (plain_key && key_pressed(GLFW_KEY_Z)) modal_->toggle_axis(2);
    // Blender's numeric input: G X 1.5 Enter moves by exactly 1.5 along X.
    if (plain_key) {
      for (int d = 0; d <= 9; ++d)
        if (key_pressed(GLFW_KEY_0 + d) || key_pressed(GLFW_KEY_KP_0 + d)) modal_->type_character(static_cast<char>('0' + d));
      if (key_pressed(GLFW_KEY_PERIOD) || key_pressed(GLFW_KEY_KP_DECIMAL)) modal_->type_character('.');
      if (key_pressed(GLFW_KEY_MINUS) || key_pressed(GLFW_KEY_KP_SUBTRACT)) modal_->type_character('-');
      if (key_pressed(GLFW_KEY_BACKSPACE)) modal_->erase_character();
    }
    if (key_pressed(GLFW_KEY_ESCAPE)) finish_modal(false);
    if (key_pressed(GLFW_KEY_ENTER) || key_pressed(GLFW_KEY_KP_ENTER)) finish_modal(true);
    return;
  }
  if (drag_ != Drag::none) {
    // While a button is held the document stays as the drag found it: the gizmo drag writes to
    // its group by index, which a Delete or a new group would move under it.
    if (drag_ == Drag::gizmo && key_pressed(GLFW_KEY_ESCAPE)) cancel_gizmo_drag();
    return;
  }
  if (ctrl) {
    if (key_pressed(GLFW_KEY_Z)) shift ? redo() : undo();
    if (key_pressed(GLFW_KEY_Y)) redo();
    if (key_pressed(GLFW_KEY_S)) save(shift);
    if (key_pressed(GLFW_KEY_O)) open_file_dialog(kDialogOpen);
    if (key_pressed(GLFW_KEY_E)) open_file_dialog(kDialogExport);
    if (key_pressed(GLFW_KEY_Q)) request_quit();
    if (key_pressed(GLFW_KEY_G)) make_group(shift ? HandleRole::anchor : HandleRole::movable);
    if (key_pressed(GLFW_KEY_I)) {
      doc_.selection.invert();
      commit("Invert selection");
    }
    // Blender's Ctrl+numpad for the opposite side (Alt and Shift do it too, below).
    if (key_pressed(GLFW_KEY_KP_1) || key_pressed(GLFW_KEY_1)) ui::set_standard_view(camera_, ui::StandardView::back);
    if (key_pressed(GLFW_KEY_KP_3) || key_pressed(GLFW_KEY_3)) ui::set_standard_view(camera_, ui::StandardView::left);
    if (key_pressed(GLFW_KEY_KP_7) || key_pressed(GLFW_KEY_7)) ui::set_standard_view(camera_, ui::StandardView::bottom);
  } else {
    if (drag_ == Drag::none) {
      if (key_pressed(GLFW_KEY_G)) start_modal(ui::ModalKind::grab);
      if (key_pressed(GLFW_KEY_R)) start_modal(ui::ModalKind::rotate);
    }
    if (key_pressed(GLFW_KEY_W)) gizmo_mode_ = ui::GizmoMode::translate;
    if (key_pressed(GLFW_KEY_E)) gizmo_mode_ = ui::GizmoMode::rotate;
    if (key_pressed(GLFW_KEY_L)) {
      gizmo_space_ = gizmo_space_ == ui::GizmoSpace::world ? ui::GizmoSpace::local : ui::GizmoSpace::world;
    }
    if (key_pressed(GLFW_KEY_B)) box_armed_ = true;
    // Another tool replaces an armed box, as the Select panel's radio buttons do (its own key
    // over a box gives the tool back, rather than turning it off).
    const auto toggle_tool = [&](Tool tool) {
      tool_ = tool_ == tool && !box_armed_ ? Tool::select : tool;
      box_armed_ = false;
    };
    if (key_pressed(GLFW_KEY_C)) toggle_tool(Tool::brush);
    if (key_pressed(GLFW_KEY_P)) toggle_tool(Tool::paint);
    if (key_pressed(GLFW_KEY_N)) toggle_tool(Tool::ring);
    if (key_pressed(GLFW_KEY_V)) color_view_ = static_cast<ColorView>((static_cast<int>(color_view_) + 1) % kColorViews);
    if (key_pressed(GLFW_KEY_ESCAPE)) {
      if (box_armed_) {
        box_armed_ = false;
      } else {
        tool_ = Tool::select;
      }
    }
    if (key_pressed(GLFW_KEY_A)) {
      if (alt) {
        if (!doc_.selection.empty()) {
          doc_.selection.clear();
          commit("Select none");
        }
      } else if (doc_.selection.count() != doc_.selection.size()) {
        doc_.selection.select_all();
        commit("Select all");
      }
    }
    if (key_pressed(GLFW_KEY_F)) frame_view(true);
    if (key_pressed(GLFW_KEY_HOME)) frame_view(false);
    // The top-row digits too, for keyboards without a numpad (Blender's "emulate numpad").
    if (key_pressed(GLFW_KEY_KP_1) || key_pressed(GLFW_KEY_1))
      ui::set_standard_view(camera_, shift || alt ? ui::StandardView::back : ui::StandardView::front);
    if (key_pressed(GLFW_KEY_KP_3) || key_pressed(GLFW_KEY_3))
      ui::set_standard_view(camera_, shift || alt ? ui::StandardView::left : ui::StandardView::right);
    if (key_pressed(GLFW_KEY_KP_7) || key_pressed(GLFW_KEY_7))
      ui::set_standard_view(camera_, shift || alt ? ui::StandardView::bottom : ui::StandardView::top);
    if (key_pressed(GLFW_KEY_T)) (shift ? show_right_ : show_left_) = !(shift ? show_right_ : show_left_);
    if (key_pressed(GLFW_KEY_F1)) pending_help_ = true;
    if (key_pressed(GLFW_KEY_DELETE) && doc_.active_group >= 0) {
      const std::string name = doc_.session.groups[static_cast<std::size_t>(doc_.active_group)].name;
      ui::delete_group(doc_, doc_.active_group);
      commit("Delete " + name);
    }
    if (key_pressed(GLFW_KEY_H) && doc_.active_group >= 0) {
      auto& g = doc_.session.groups[static_cast<std::size_t>(doc_.active_group)];
      g.visible = !g.visible;
      commit((g.visible ? "Show " : "Hide ") + g.name);
    }
    double& radius = painting_tool() ? paint_footprint().radius : brush_radius_;
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT_BRACKET)) radius = std::max(3.0, radius / 1.15);
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT_BRACKET)) radius = std::min(400.0, radius * 1.15);
  }
}

void EditorApp::set_up_axis(UpAxis up) {
  if (camera_.up_axis == up) return;
  camera_.up_axis = up;
  camera_.yaw_degrees = OrbitCamera::kDefaultYaw;
  camera_.pitch_degrees = OrbitCamera::kDefaultPitch;
  frame_view(false);
  follow_ground_grid();
}

void EditorApp::handle_viewport_input() {
  if (!doc_.rest) return;
  ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d m = mouse();
  const bool over_ui = io.WantCaptureMouse;
  ui::SnapSettings snap = snap_;
  snap.enabled = io.KeyCtrl;

  if (modal_) {
    const ui::GizmoDelta delta = modal_->update(m, snap);
    doc_.session.groups[static_cast<std::size_t>(modal_group_)] = ui::apply_delta(modal_start_group_, delta);
    touch();
    modal_text_ = modal_->describe(delta);
    if (!over_ui && ImGui::IsMouseClicked(0)) finish_modal(true);
    if (ImGui::IsMouseClicked(1)) finish_modal(false);
    return;
  }

  if (drag_ == Drag::none) {
    hovered_part_ = ui::GizmoPart::none;
    if (over_ui) {
      hover_vertex_ = -1;
      hover_hit_ = false;
      return;
    }
    const auto layout = gizmo_layout();
    if (layout && !box_armed_) hovered_part_ = layout->hit_test(m);
    update_hover();

    if (io.MouseWheel != 0.0f) {
      const Eigen::Vector3d anchor =
          hover_hit_ ? hover_point_ : screen_view().unproject_at_depth_of(m, camera_.target);
      ui::zoom_toward(camera_, anchor, io.MouseWheel);
    }

    press_ = last_mouse_ = m;
    press_shift_ = io.KeyShift;
    press_ctrl_ = io.KeyCtrl;
    drag_moved_ = false;
    // A press and a quick move within one frame (a slow frame, or synthetic input): the drag
    // starts where the button went down, not where the cursor has got to.
    const auto start_at_press = [&](int button) {
      double x = 0.0, y = 0.0;
      if (first_press_position(button, x, y)) press_ = last_mouse_ = Eigen::Vector2d(x, y);
    };
    if (ImGui::IsMouseClicked(2)) {
      start_at_press(2);
      drag_ = Drag::pan;
      drag_button_ = 2;
    } else if (ImGui::IsMouseClicked(0)) {
      start_at_press(0);
      drag_button_ = 0;
      if (layout && !box_armed_ && press_ != m) hovered_part_ = layout->hit_test(press_);
      if (box_armed_) {
        drag_ = Drag::box;
      } else if (hovered_part_ != ui::GizmoPart::none) {
        drag_group_ = gizmo_group();
        drag_start_group_ = doc_.session.groups[static_cast<std::size_t>(drag_group_)];
        gizmo_drag_.emplace(hovered_part_, ui::group_gizmo_pose(drag_start_group_, gizmo_space_), screen_view(),
                            press_, gizmo_style_.radius);
        gizmo_delta_ = {};
        drag_ = Drag::gizmo;
      } else if (io.KeyAlt) {
        drag_ = Drag::orbit;
      } else if (painting_tool()) {
        // The brushes paint from wherever the drag starts, as in Blender's paint modes (a stroke
        // begun just off the silhouette had orbited the view); Alt+drag orbits.
        start_paint_stroke(press_);  // rigidity (P) or r (N): the session changes once, on release
      } else if (tool_ == Tool::brush) {
        stroke_start_ = doc_.selection;
        brush_op_ = io.KeyCtrl ? ui::SelectionOp::remove : ui::SelectionOp::add;
        if (!io.KeyCtrl && !io.KeyShift) doc_.selection.clear();  // a plain stroke starts anew
        drag_ = Drag::brush;
        brush_changed_ = false;
        brush_from_ = press_;
      } else {
        drag_ = Drag::click;  // a click selects; moving past the slop turns it into orbit/pan
      }
    }
    if (drag_ != Drag::brush && drag_ != Drag::paint) return;
  }

  // A drag continues wherever the cursor goes (also over panels) until its button is released.
  const Eigen::Vector2d delta = m - last_mouse_;
  if ((m - press_).norm() > kClickSlop) drag_moved_ = true;
  const bool released = ImGui::IsMouseReleased(drag_button_) || !ImGui::IsMouseDown(drag_button_);

  switch (drag_) {
    case Drag::click:
      if (drag_moved_) drag_ = press_shift_ ? Drag::pan : Drag::orbit;
      break;
    case Drag::orbit:
      ui::orbit_by_pixels(camera_, delta);
      break;
    case Drag::pan:
      if (delta.squaredNorm() > 0.0) camera_.pan(delta.x(), delta.y(), window_w_, window_h_);
      break;
    case Drag::gizmo: {
      if (ImGui::IsMouseClicked(1)) {
        cancel_gizmo_drag();
        return;
      }
      const ui::GizmoDelta d = gizmo_drag_->update(m, snap);
      gizmo_delta_ = d;
      doc_.session.groups[static_cast<std::size_t>(drag_group_)] = ui::apply_delta(drag_start_group_, d);
      touch();
      break;
    }
    case Drag::brush: {
      ensure_bvh();
      if (picking_pending()) break;
      if (!visibility_ && visible_only_) visibility_ = std::make_unique<ui::VertexVisibility>(bvh_);
      // The path since the last query, not just where the mouse is now: on a frame of 250 ms (a
      // 692k-vertex mesh) a quick stroke had left separate circles.
      const auto vertices = ui::vertices_in_stroke(positions_, screen_view(), brush_from_, m, brush_radius_,
                                                   visible_only_ ? visibility_.get() : nullptr);
      brush_from_ = m;
      const ui::Selection before = doc_.selection;
      doc_.selection.apply(brush_op_, vertices);
      if (!(doc_.selection == before)) {
        brush_changed_ = true;
        touch();
      }
      break;
    }
    case Drag::paint:
      paint_dabs(m, false);
      break;
    case Drag::box:
    case Drag::none:
      break;
  }
  last_mouse_ = m;

  if (!released) return;
  switch (drag_) {
    case Drag::click:
      if (hover_vertex_ >= 0) {
        const ui::SelectionOp op = press_ctrl_ ? ui::SelectionOp::remove
                                   : press_shift_ ? ui::SelectionOp::add
                                                  : ui::SelectionOp::replace;
        select_vertices(op, {hover_vertex_}, op == ui::SelectionOp::remove ? "Deselect vertex" : "Select vertex");
      } else if (!press_shift_ && !press_ctrl_ && (!doc_.selection.empty() || doc_.active_group >= 0)) {
        // A click on empty space deselects everything, the active handle included (its gizmo hides).
        doc_.selection.clear();
        doc_.active_group = -1;
        commit("Select none");
      }
      break;
    case Drag::gizmo: {
      auto& g = doc_.session.groups[static_cast<std::size_t>(drag_group_)];
      // As for typed values: a drag that throws a vertex a million mesh sizes away (an axis
      // seen end-on, a pivot typed far off) goes back to where it began, said why.
      if (const std::string far = far_target_of(g); !far.empty()) {
        g = drag_start_group_;
        show_notice("Drag refused: it would put " + far);
      }
      if (g.translation != drag_start_group_.translation ||
          g.rotation.coeffs() != drag_start_group_.rotation.coeffs()) {
        const bool rotate = gizmo_drag_->part() >= ui::GizmoPart::ring_x;  // rings and trackball
        commit((rotate ? "Rotate " : "Move ") + g.name);
      } else {
        return_to_current_entry();  // dragged and brought back: nothing happened
      }
      gizmo_drag_.reset();
      break;
    }
    case Drag::box: {
      ensure_bvh();
      box_armed_ = false;
      if (picking_pending()) break;
      if (!visibility_ && visible_only_) visibility_ = std::make_unique<ui::VertexVisibility>(bvh_);
      const auto vertices = ui::vertices_in_box(positions_, screen_view(), press_, m,
                                                visible_only_ ? visibility_.get() : nullptr);
      const ui::SelectionOp op = press_ctrl_ ? ui::SelectionOp::remove
                                 : press_shift_ ? ui::SelectionOp::add
                                                : ui::SelectionOp::replace;
      box_armed_ = false;
      select_vertices(op, vertices, "Box select", true);
      break;
    }
    case Drag::paint:
      drag_ = Drag::none;  // before the commit: the colour view shows the session's field again
      finish_paint_stroke();
      break;
    case Drag::brush:
      if (!drag_moved_ && !press_shift_ && !press_ctrl_ && doc_.selection.empty()) {
        // A plain click that painted nothing (on empty space) does what it does with the other
        // tools: nothing selected, no active handle (its gizmo hides).
        const bool changed = !stroke_start_.empty() || doc_.active_group >= 0;
        doc_.active_group = -1;
        if (changed) commit("Select none");
      } else if (brush_changed_ || !(doc_.selection == stroke_start_)) {
        const ui::SelectionOp op = press_ctrl_ ? ui::SelectionOp::remove
                                   : press_shift_ ? ui::SelectionOp::add
                                                  : ui::SelectionOp::replace;  // a plain stroke starts anew
        commit(selection_label("Brush select", op, stroke_start_.count(), doc_.selection.count()));
      }
      break;
    default:
      break;
  }
  drag_ = Drag::none;
}

std::string EditorApp::solver_status_text(const LiveStats& stats) const {
  // The solver has nothing until the first handle group: say what to do, not "no mesh". Nothing
  // posted for this document: the live session's stats are still the last document's.
  if (doc_.rest && !solver_input_error_.empty())
    return posted_mesh_ ? "showing the groups as they were before the input error" : "not solved: input error";
  if (doc_.rest && (stats.phase == LivePhase::empty || !posted_mesh_)) return "no handles yet";
  return stats.status.empty() ? to_string(stats.phase) : stats.status;
}

void EditorApp::refresh_markers() {
  markers_dirty_ = false;
  std::vector<Marker> markers;
  for (const auto& g : doc_.session.groups) {
    if (!g.visible) continue;
    const MarkerKind kind = g.role == HandleRole::anchor ? MarkerKind::anchor : MarkerKind::movable;
    // The group's swatch colour, as `render --show-handles` draws it: the panel's swatch then
    // finds the group on the mesh.
    const std::array<float, 3> color = {static_cast<float>(g.color.x()), static_cast<float>(g.color.y()),
                                        static_cast<float>(g.color.z())};
    for (int v : g.vertices) markers.push_back({v, kind, color});
  }
  const auto& flags = doc_.selection.flags();
  for (std::size_t v = 0; v < flags.size(); ++v) {
    if (flags[v] != 0) markers.push_back({static_cast<int>(v), MarkerKind::selected, std::nullopt});
  }
  try {
    scene_->set_markers(markers);
  } catch (const std::exception& e) {
    report_error(std::string("Markers: ") + e.what());
  }
}

void EditorApp::draw_gizmo(const ui::GizmoLayout& layout) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ui::GizmoPart active = drag_ == Drag::gizmo && gizmo_drag_ ? gizmo_drag_->part() : hovered_part_;
  const Eigen::Vector2d c = layout.center();
  if (layout.mode() == ui::GizmoMode::translate) {
    for (std::size_t k = 0; k < layout.planes().size(); ++k) {
      const auto& quad = layout.planes()[k];
      if (!quad.visible) continue;
      const bool hot = quad.part == active;
      const int axis = static_cast<int>(k);
      dl->AddQuadFilled(iv(quad.corners[0]), iv(quad.corners[1]), iv(quad.corners[2]), iv(quad.corners[3]),
                        axis_color(axis, hot, hot ? 0.55f : 0.28f));
      dl->AddQuad(iv(quad.corners[0]), iv(quad.corners[1]), iv(quad.corners[2]), iv(quad.corners[3]),
                  axis_color(axis, hot, 0.9f), 1.5f);
    }
    for (std::size_t k = 0; k < layout.axes().size(); ++k) {
      const auto& line = layout.axes()[k];
      if (!line.visible) continue;
      const bool hot = line.part == active;
      const ImU32 color = axis_color(static_cast<int>(k), hot);
      const Eigen::Vector2d d = (line.to - line.from).normalized();
      const Eigen::Vector2d n(-d.y(), d.x());
      const double head = 14.0;
      const Eigen::Vector2d base = line.to - head * d;
      dl->AddLine(iv(line.from), iv(base), color, hot ? 4.5f : 3.0f);
      dl->AddTriangleFilled(iv(line.to), iv(base + 6.0 * n), iv(base - 6.0 * n), color);
      const char* label = k == 0 ? "X" : k == 1 ? "Y" : "Z";
      dl->AddText(iv(line.to + 9.0 * d - Eigen::Vector2d(4, 7)), color, label);
    }
    const bool hot = active == ui::GizmoPart::screen;
    dl->AddCircle(iv(c), static_cast<float>(gizmo_style_.screen_handle), hot ? rgba(1, 0.85f, 0.25f) : rgba(1, 1, 1, 0.9f),
                  24, hot ? 3.0f : 2.0f);
    if (hot) dl->AddCircleFilled(iv(c), static_cast<float>(gizmo_style_.screen_handle) - 2.0f, rgba(1, 0.85f, 0.25f, 0.35f));
  } else {
    const bool ball = active == ui::GizmoPart::trackball;
    dl->AddCircleFilled(iv(c), static_cast<float>(gizmo_style_.radius), rgba(1, 1, 1, ball ? 0.16f : 0.05f), 64);
    for (std::size_t k = 0; k < layout.rings().size(); ++k) {
      const auto& ring = layout.rings()[k];
      const bool hot = ring.part == active;
      const std::size_t n = ring.points.size();
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t j = (i + 1) % n;
        const bool front = ring.front[i] && ring.front[j];
        dl->AddLine(iv(ring.points[i]), iv(ring.points[j]),
                    axis_color(static_cast<int>(k), hot, front ? 1.0f : 0.25f),
                    front ? (hot ? 4.0f : 2.6f) : 1.2f);
      }
    }
    const bool hot = active == ui::GizmoPart::ring_view;
    dl->AddCircle(iv(c), static_cast<float>(gizmo_style_.radius * gizmo_style_.view_ring_scale),
                  hot ? rgba(1, 0.85f, 0.25f) : rgba(0.95f, 0.95f, 0.95f, 0.8f), 72, hot ? 3.5f : 2.0f);
    dl->AddCircleFilled(iv(c), 3.0f, rgba(1, 1, 1, 0.9f));
  }
  if (active != ui::GizmoPart::none && drag_ == Drag::none) {
    // Beside the cursor, as a tooltip is (it names what the cursor is over): below right, or
    // flipped left / up where the right panel or the window's bottom would cut it.
    const char* label = ui::to_string(active);
    const ImVec2 size = ImGui::CalcTextSize(label);
    const Eigen::Vector2d m = mouse();
    const double view_right = window_w_ - (show_right_ ? kRightPanelWidth : 0.0f);
    constexpr double kBeside = 16.0;
    const double x = m.x() + kBeside + size.x <= view_right - 4.0 ? m.x() + kBeside : m.x() - kBeside - size.x;
    const double y = m.y() + kBeside + size.y <= window_h_ - kStatusBarHeight - 2.0 ? m.y() + kBeside : m.y() - kBeside - size.y;
    dl->AddRectFilled(ImVec2(static_cast<float>(x) - 3.0f, static_cast<float>(y) - 1.0f),
                      ImVec2(static_cast<float>(x + size.x) + 3.0f, static_cast<float>(y + size.y) + 1.0f),
                      rgba(0, 0, 0, 0.55f), 3.0f);
    dl->AddText(iv(Eigen::Vector2d(x, y)), rgba(1, 1, 1, 0.95f), label);
  }
}

void EditorApp::draw_ghost_outline() {
  if (!doc_.rest) return;
  if (ghost_mesh_ != doc_.rest) {
    ghost_ = ui::Silhouette(*doc_.rest);
    ghost_mesh_ = doc_.rest;
  }
  const ui::ScreenView view = screen_view();
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImU32 color = rgba(0.15f, 0.35f, 0.75f, 0.55f);
  const auto& V = ghost_.positions();
  for (const auto& e : ghost_.edges(view)) {
    const auto a = view.project(V.row(e[0]).transpose()), b = view.project(V.row(e[1]).transpose());
    if (!a.in_front || !b.in_front) continue;
    dl->AddLine(iv(a.pixel), iv(b.pixel), color, 1.3f);
  }
}

void EditorApp::draw_overlays() {
  if (!doc_.rest) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImGuiIO& io = ImGui::GetIO();
  const Eigen::Vector2d m = mouse();
  if (show_ghost_) draw_ghost_outline();

  // The hovered vertex (click target) as a ring.
  if (hover_vertex_ >= 0 && drag_ == Drag::none && !modal_ && tool_ == Tool::select &&
      hovered_part_ == ui::GizmoPart::none && !io.WantCaptureMouse && !box_armed_) {
    const auto p = screen_view().project(positions_.row(hover_vertex_).transpose());
    if (p.in_front) {
      dl->AddCircle(iv(p.pixel), 7.0f, rgba(1, 1, 1, 0.95f), 20, 2.0f);
      dl->AddCircle(iv(p.pixel), 9.0f, rgba(0.1f, 0.1f, 0.1f, 0.6f), 20, 1.0f);
    }
  }
  if (const auto layout = gizmo_layout()) draw_gizmo(*layout);

  // Over a gizmo the next press drags the gizmo, not the brush: no brush circle there.
  const bool over_gizmo = hovered_part_ != ui::GizmoPart::none && drag_ == Drag::none;
  if (tool_ == Tool::brush && !io.WantCaptureMouse && drag_ != Drag::orbit && drag_ != Drag::pan && !box_armed_ &&
      drag_ != Drag::box && !over_gizmo) {  // B arms a box select: the brush is not what the next drag does
    const ImU32 color = io.KeyCtrl ? rgba(1.0f, 0.45f, 0.40f, 0.95f) : rgba(1, 1, 1, 0.9f);
    dl->AddCircle(iv(m), static_cast<float>(brush_radius_), color, 48, 1.5f);
    dl->AddCircle(iv(m), static_cast<float>(brush_radius_) + 1.0f, rgba(0, 0, 0, 0.35f), 48, 1.0f);
  }
  if (painting_tool() && !io.WantCaptureMouse && drag_ != Drag::orbit && drag_ != Drag::pan && !box_armed_ &&
      drag_ != Drag::box && !over_gizmo) {
    // Outer circle: the radius; inner: where the falloff starts. Blue while Shift lowers.
    const ImU32 color = io.KeyShift ? rgba(0.45f, 0.65f, 1.0f, 0.95f) : rgba(1.0f, 0.55f, 0.45f, 0.95f);
    const ui::BrushFootprint& brush = paint_footprint();
    const auto r = static_cast<float>(brush.radius);
    dl->AddCircle(iv(m), r, color, 48, 1.5f);
    dl->AddCircle(iv(m), r + 1.0f, rgba(0, 0, 0, 0.35f), 48, 1.0f);
    if (tool_ == Tool::ring) {
      // The r a plain stroke paints toward (1 with Shift), beside the cursor.
      char label[16];
      std::snprintf(label, sizeof label, "r %d", io.KeyShift ? 1 : ring_brush_.value);
      dl->AddText(ImVec2(static_cast<float>(m.x()) + r + 6.0f, static_cast<float>(m.y()) - 8.0f), color, label);
    }
    const float inner = r * static_cast<float>(1.0 - brush.falloff);
    if (inner > 2.0f) dl->AddCircle(iv(m), inner, rgba(1, 1, 1, 0.45f), 40, 1.0f);
  }
  if (drag_ == Drag::box) {
    const Eigen::Vector2d lo = press_.cwiseMin(m), hi = press_.cwiseMax(m);
    dl->AddRectFilled(iv(lo), iv(hi), rgba(0.35f, 0.6f, 1.0f, 0.12f));
    dl->AddRect(iv(lo), iv(hi), rgba(0.55f, 0.75f, 1.0f, 0.95f), 0.0f, 0, 1.5f);
  } else if (box_armed_ && !io.WantCaptureMouse) {
    dl->AddLine(ImVec2(static_cast<float>(m.x()), 0), ImVec2(static_cast<float>(m.x()), static_cast<float>(window_h_)),
                rgba(1, 1, 1, 0.35f));
    dl->AddLine(ImVec2(0, static_cast<float>(m.y())), ImVec2(static_cast<float>(window_w_), static_cast<float>(m.y())),
                rgba(1, 1, 1, 0.35f));
  }

  // Modal transform: a dashed line from the pivot to the cursor and the axis constraint.
  if (modal_) {
    const ui::ScreenView view = screen_view();
    const auto& g = doc_.session.groups[static_cast<std::size_t>(modal_group_)];
    const Eigen::Vector3d pivot = g.pivot + g.translation;
    const auto p = view.project(pivot);
    if (modal_->axis() >= 0) {
      const Eigen::Vector3d a = modal_->axis_direction();
      const double far = 1e3 * view.world_per_pixel(pivot);
      const auto from = view.project(modal_start_group_.pivot + modal_start_group_.translation - far * a);
      const auto to = view.project(modal_start_group_.pivot + modal_start_group_.translation + far * a);
      if (from.in_front && to.in_front) dl->AddLine(iv(from.pixel), iv(to.pixel), axis_color(modal_->axis(), false), 1.5f);
    }
    if (p.in_front) {
      const Eigen::Vector2d d = m - p.pixel;
      const int dashes = static_cast<int>(d.norm() / 8.0);
      for (int i = 0; i < dashes; i += 2) {
        dl->AddLine(iv(p.pixel + d * (static_cast<double>(i) / std::max(dashes, 1))),
                    iv(p.pixel + d * (static_cast<double>(i + 1) / std::max(dashes, 1))), rgba(1, 1, 1, 0.8f), 1.0f);
      }
    }
  }

  // HUD: fps and what the tool does, top-left of the 3D view.
  if (show_hud_) {
    const double fps = frames_per_second();
    char text[256];
    const auto stats = live_->stats();
    char rate[32];
    if (fps > 0) {
      std::snprintf(rate, sizeof rate, "%.*f fps", fps < 10.0 ? 1 : 0, fps);  // a slow mesh reads 0.5, not 0
    } else {
      std::snprintf(rate, sizeof rate, "idle");
    }
    std::snprintf(text, sizeof text, "%s   %d vertices   %s", rate, doc_.rest->num_vertices(),
                  solver_status_text(stats).c_str());
    const float x = show_left_ ? kLeftPanelWidth + 12.0f : 12.0f;
    // Wrapped to the 3D view between the panels (a 1024-pixel window leaves it ~400 wide): the
    // lines had run under the right panel, cut off.
    const float view_right = static_cast<float>(window_w_) - (show_right_ ? kRightPanelWidth : 0.0f);
    const float wrap = std::max(view_right - x - 12.0f, 120.0f);
    ImFont* font = ImGui::GetFont();
    const float font_size = ImGui::GetFontSize();
    auto hud_line = [&](float y, ImU32 color, const char* line) {
      dl->AddText(font, font_size, ImVec2(x + 1, y + 1), rgba(0, 0, 0, 0.6f), line, nullptr, wrap);
      dl->AddText(font, font_size, ImVec2(x, y), color, line, nullptr, wrap);
      return y + font->CalcTextSizeA(font_size, FLT_MAX, wrap, line).y;
    };
    const float next_y = hud_line(30.0f, rgba(1, 1, 1, 0.95f), text) + 4.0f;
    char ring_mode[128];
    std::snprintf(ring_mode, sizeof ring_mode,
                  "Ring radius (N): drag raises r to %d, Shift+drag lowers to 1, [ ] radius, Esc done",
                  ring_brush_.value);
    // An armed box takes the next drag whatever the tool: it says so first.
    std::string mode = box_armed_ ? "Box select: drag a rectangle (Shift add, Ctrl remove, Esc cancel)"
                       : tool_ == Tool::brush
                           ? "Brush select (C): drag to paint, Shift add, Ctrl remove, [ ] radius, Alt+drag orbit"
                       : tool_ == Tool::paint
                           ? "Paint rigidity (P): drag = stiffer, Shift+drag = softer, [ ] radius, Esc done"
                       : tool_ == Tool::ring ? ring_mode
                                             : "Click a vertex to select  ·  B box  ·  C brush  ·  Ctrl+G make handle";
    if (modal_) mode = modal_text_;
    if (drag_ == Drag::gizmo && gizmo_drag_) mode = gizmo_drag_text();
    const bool transforming = modal_ || (drag_ == Drag::gizmo && gizmo_drag_);
    hud_line(next_y, transforming ? rgba(1.0f, 0.85f, 0.3f) : rgba(0.92f, 0.94f, 0.97f, 0.9f), mode.c_str());
  }
}

}  // namespace arapedit::editor
