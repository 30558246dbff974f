// EditorApp: the colour view — the distortion map (computed on ui::DistortionWorker's thread,
// throttled, so dragging stays fluid), the painted-rigidity and r-ring-radius maps and their
// brush. A stroke paints into its own copy of the field; the session (and with it the solver's
// factorization) changes once, when the stroke ends, as one undo step.
#include <algorithm>
#include <utility>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "apps/editor/editor_app.h"
#include "live/live_session.h"
#include "render/scalar_range.h"
#include "solver/energies/ring_radius_estimate.h"

namespace arapedit::editor {
namespace {

// The distortion worker gets at most this many requests per second: the live solver has the
// other core, and a map a tenth of a second old is as informative while dragging.
constexpr auto kDistortionInterval = std::chrono::milliseconds(100);

bool same_cells(const SolverSettings& a, const SolverSettings& b) {
  return a.energy == b.energy && a.weights == b.weights && a.sr_alpha == b.sr_alpha &&
         a.ring_radius == b.ring_radius && a.vertex_ring_radius == b.vertex_ring_radius &&
         a.material_lambda == b.material_lambda && a.vertex_stiffness == b.vertex_stiffness;
}

}  // namespace

EditorApp::ColorView EditorApp::shown_color_view() const {
  // A brush shows the field it paints, whatever the choice (which comes back after).
  if (tool_ == Tool::paint) return ColorView::stiffness;
  if (tool_ == Tool::ring) return ColorView::ring_radius;
  return color_view_;
}

bool EditorApp::rigidity_shown() const { return shown_color_view() == ColorView::stiffness; }

bool EditorApp::ring_radius_shown() const { return shown_color_view() == ColorView::ring_radius; }

ui::BrushFootprint& EditorApp::paint_footprint() {
  return tool_ == Tool::ring ? static_cast<ui::BrushFootprint&>(ring_brush_) : stiffness_brush_;
}

void EditorApp::update_color_view() {
  if (!doc_.rest) return;
  const ColorView mode = shown_color_view();
  if (scalar_mesh_ != renderer_mesh_) {
    scalar_uploaded_ = false;  // set_mesh cleared the renderer's field
    scalar_mesh_ = renderer_mesh_;
    stiffness_dirty_ = true;
    distortion_valid_ = false;
  }
  if (mode != scalar_mode_) {
    scalar_uploaded_ = false;
    stiffness_dirty_ = true;
    scalar_mode_ = mode;
    // The renderer's field is another view's now: evaluate the pose on screen again (it may
    // not have changed since the last post, which then never came back into view).
    distortion_valid_ = false;
    distortion_posted_pose_ = ~0ull;
  }
  scene_style_.color_map = mode == ColorView::stiffness ? ColorMap::diverging : ColorMap::sequential;
  // Distortion shows once its first result is in (the panel says it is being computed): a
  // placeholder field of zeros read as "no distortion" for the seconds a big mesh takes.
  const auto show_field = [&] {
    scene_style_.show_scalar_field = mode != ColorView::none && (mode != ColorView::distortion || distortion_valid_);
  };
  show_field();
  try {
    if (mode == ColorView::none) {
      if (scalar_uploaded_) scene_->clear_scalar_field();
      scalar_uploaded_ = false;
      return;
    }
    if (mode == ColorView::stiffness) {
      if (!stiffness_dirty_ && scalar_uploaded_) return;
      const auto& k = drag_ == Drag::paint ? paint_stiffness_ : doc_.session.solver.vertex_stiffness;
      scene_->set_scalar_field(ui::stiffness_display_values(k, doc_.rest->num_vertices(), stiffness_brush_), 0.0,
                               1.0);
      scalar_uploaded_ = true;
      stiffness_dirty_ = false;
      return;
    }
    if (mode == ColorView::ring_radius) {
      if (!stiffness_dirty_ && scalar_uploaded_) return;
      // r from 1 to the brush's maximum (or the largest r present) on the sequential map.
      const SolverSettings& s = doc_.session.solver;
      const int n = doc_.rest->num_vertices();
      const Eigen::VectorXd r =
          drag_ == Drag::paint && stroke_paints_ring_
              ? ui::ring_radius_display_values(ui::ring_radius_from_working(paint_ring_, -1), s.ring_radius, n)
              : ui::ring_radius_display_values(s.vertex_ring_radius, s.ring_radius, n);
      const double top = std::max<double>(ring_brush_.max_radius, r.size() > 0 ? r.maxCoeff() : 1.0);
      ring_radius_colour_top_ = static_cast<int>(std::max(top, 2.0));
      scene_->set_scalar_field(r, 1.0, std::max(top, 2.0));
      scalar_uploaded_ = true;
      stiffness_dirty_ = false;
      return;
    }
    // Distortion: post the newest pose when it changed and the worker is free, at most
    // every kDistortionInterval; show results as they arrive.
    if (distortion_mesh_ != doc_.rest || !same_cells(distortion_settings_, doc_.session.solver)) {
      distortion_mesh_ = doc_.rest;
      distortion_settings_ = doc_.session.solver;
      ++distortion_key_;
      distortion_posted_pose_ = ~0ull;
    }
    const auto now = std::chrono::steady_clock::now();
    if (distortion_posted_pose_ != pose_version_ && !distortion_.busy() &&
        now - distortion_posted_at_ >= kDistortionInterval && positions_.rows() == doc_.rest->V.rows()) {
      distortion_.post(doc_.rest, doc_.session.solver, distortion_key_, positions_, distortion_key_);
      distortion_posted_pose_ = pose_version_;
      distortion_posted_at_ = now;
    }
    std::optional<ui::DistortionResult> result = distortion_.take();
    if (result && !result->error.empty()) report_error(result->error);
    if (result && result->error.empty() && result->tag == distortion_key_ &&
        result->values.size() == doc_.rest->num_vertices()) {
      distortion_max_ = result->values.size() > 0 ? result->values.maxCoeff() : 0.0;
      distortion_high_ = robust_upper(result->values, 0.98, 1e-6);
      scene_->set_scalar_field(result->values, 0.0, distortion_high_);
      scalar_uploaded_ = true;
      distortion_valid_ = true;
      show_field();
    }
  } catch (const std::exception& e) {
    report_error(std::string("Colour view: ") + e.what());
    color_view_ = ColorView::none;
    if (painting_tool()) tool_ = Tool::select;
  }
}

void EditorApp::start_paint_stroke(const Eigen::Vector2d& at) {
  // The stroke paints a copy; the session changes once, on release (one re-factorization).
  stroke_paints_ring_ = tool_ == Tool::ring;
  paint_changed_ = 0;
  try {
    if (stroke_paints_ring_) {
      const SolverSettings& s = doc_.session.solver;
      paint_ring_ = ui::ring_radius_working(s.vertex_ring_radius, s.ring_radius, doc_.rest->num_vertices());
    } else {
      paint_stiffness_ = doc_.session.solver.vertex_stiffness;
    }
    drag_ = Drag::paint;
    paint_dabs(at, true);
  } catch (const std::exception& e) {
    drag_ = Drag::none;
    report_error(std::string("Paint: ") + e.what());
  }
}

void EditorApp::paint_dabs(const Eigen::Vector2d& to, bool first) {
  ensure_bvh();
  if (picking_pending()) return;
  if (!visibility_ && visible_only_) visibility_ = std::make_unique<ui::VertexVisibility>(bvh_);
  const ui::ScreenView view = screen_view();
  const bool lower = ImGui::GetIO().KeyShift;
  const ui::VertexVisibility* visibility = visible_only_ ? visibility_.get() : nullptr;
  const auto dab = [&](const Eigen::Vector2d& at) {
    paint_changed_ += stroke_paints_ring_
                          ? ui::apply_ring_radius_dab(paint_ring_, positions_, view, at, ring_brush_, lower, visibility)
                          : ui::apply_stiffness_dab(paint_stiffness_, positions_, view, at, stiffness_brush_, lower,
                                                    visibility);
    last_dab_ = at;
    stiffness_dirty_ = true;
  };
  if (first) return dab(to);
  // Dabs a fifth of the radius apart along the mouse path: an even stroke at any mouse speed,
  // and none while the mouse rests (no build-up in place).
  const double radius = stroke_paints_ring_ ? ring_brush_.radius : stiffness_brush_.radius;
  const double spacing = std::max(1.0, 0.2 * radius);
  while ((to - last_dab_).norm() >= spacing) dab(last_dab_ + spacing * (to - last_dab_).normalized());
}

void EditorApp::finish_paint_stroke() {
  if (stroke_paints_ring_) {
    if (paint_changed_ > 0) {
      SolverSettings& s = doc_.session.solver;
      s.vertex_ring_radius = ui::ring_radius_from_working(paint_ring_, s.ring_radius);
      // r only acts in the r-ring energy: painting it selects that energy in the same step.
      const bool switched = s.energy != EnergyVariant::r_ring;
      s.energy = EnergyVariant::r_ring;
      commit(switched ? "Paint ring radius (energy r-ring)" : "Paint ring radius");
    }
    paint_ring_.clear();
    stiffness_dirty_ = true;
    return;
  }
  if (paint_changed_ > 0) {
    // An all-ones field is "unpainted": store it empty, as the session does.
    doc_.session.solver.vertex_stiffness =
        ui::stiffness_is_uniform(paint_stiffness_) ? std::vector<double>{} : paint_stiffness_;
    commit("Paint rigidity");  // one structural change: the solver re-factors once per stroke
  }
  paint_stiffness_.clear();
  stiffness_dirty_ = true;
}

void EditorApp::reset_rigidity() {
  if (doc_.session.solver.vertex_stiffness.empty()) return;
  doc_.session.solver.vertex_stiffness.clear();
  stiffness_dirty_ = true;
  commit("Reset rigidity");
}

void EditorApp::reset_ring_radius() {
  if (doc_.session.solver.vertex_ring_radius.empty()) return;
  doc_.session.solver.vertex_ring_radius.clear();
  stiffness_dirty_ = true;
  commit("Reset ring radius");
}

void EditorApp::estimate_ring_radius() {
  // One for this mesh at a time; one still running for a mesh opened before is superseded.
  if (!doc_.rest || ring_estimator_.building(doc_.rest)) return;
  // Ring by ring per vertex: 0.4 s on the armadillo, tens of seconds on millions of vertices.
  ring_estimator_.start(doc_.rest, [fraction = ring_estimate_fraction_, max_radius = ring_brush_.max_radius](
                                       const Mesh& mesh) { return arapedit::estimate_ring_radius(mesh, fraction, max_radius); });
}

void EditorApp::take_ring_radius_estimate() {
  std::optional<MeshTaskResult<RingRadiusEstimate>> done = ring_estimator_.take();
  if (!done || done->mesh != doc_.rest) return;  // running, idle, or another mesh was opened meanwhile
  if (!done->error.empty()) {
    report_error("Estimate r: " + done->error);
    return;
  }
  try {
    const RingRadiusEstimate& e = done->value;
    if (e.radius.empty()) return;  // a mesh without vertices
    SolverSettings& s = doc_.session.solver;
    std::vector<int> r = e.radius;
    if (ui::ring_radius_painted_count(r, s.ring_radius) == 0) r.clear();  // all at the default: unpainted
    if (r == s.vertex_ring_radius && s.energy == EnergyVariant::r_ring) return;
    s.vertex_ring_radius = std::move(r);
    s.energy = EnergyVariant::r_ring;
    stiffness_dirty_ = true;
    commit("Estimate ring radius");
    char text[160];
    std::snprintf(text, sizeof text, "Estimated r for a %.3g target (%.1f%% of the diagonal), r %d..%d",
                  e.target_length, 100.0 * ring_estimate_fraction_,
                  *std::min_element(e.radius.begin(), e.radius.end()),
                  *std::max_element(e.radius.begin(), e.radius.end()));
    show_notice(text);
  } catch (const std::exception& e) {
    report_error(std::string("Estimate r: ") + e.what());
  }
}

void EditorApp::note_frame_phases(double update_ms, double scene_ms, double imgui_ms, double swap_ms) {
  phase_ms_[phase_index_++ % phase_ms_.size()] = {static_cast<float>(update_ms), static_cast<float>(scene_ms),
                                                  static_cast<float>(imgui_ms), static_cast<float>(swap_ms)};
  if (last_open_.waiting_first_frame) {
    // The frame that installed an opened file has just been swapped: the user sees the mesh.
    last_open_.waiting_first_frame = false;
    last_open_.first_frame = std::chrono::duration<double>(std::chrono::steady_clock::now() - open_started_).count();
    last_open_.first_frame_scene_ms = scene_ms;
  }
}

}  // namespace arapedit::editor
