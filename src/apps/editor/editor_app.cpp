// EditorApp: documents (open, save, export, recovery), edits and history, and the link to the
// live solve session. Panels are in editor_panels.cpp, viewport input and overlays in
// editor_viewport.cpp.
#include "apps/editor/editor_app.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <utility>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "geometry/errors.h"
#include "geometry/file_names.h"
#include "geometry/mesh_io.h"
#include "geometry/number_parsing.h"
#include "geometry/mesh_normals.h"
#include "geometry/procedural_shapes.h"
#include "live/live_session.h"
#include "render/ground_grid.h"
#include "render/png_io.h"
#include "session/session_pose.h"
#include "ui/camera_controller.h"
#include "ui/selection_import.h"

namespace arapedit::editor {

namespace {

/// Where a save to `session_path` writes the rest mesh when it exists only in memory.
std::filesystem::path mesh_copy_path_for(const std::filesystem::path& session_path) {
  return session_path.parent_path() / (session_stem(session_path) + ".mesh.obj");
}

}  // namespace

std::string selection_label(const std::string& what, ui::SelectionOp op, int before, int after) {
  const auto vertices = [](int n) { return std::to_string(n) + (n == 1 ? " vertex" : " vertices"); };
  if (op == ui::SelectionOp::replace || before == 0) return what + ": " + vertices(after);
  if (after == before) return what + ": no change";
  const int change = after - before;
  return what + ": " + (change > 0 ? "+" : "\u2212") + std::to_string(std::abs(change)) + " (" + std::to_string(after) + ")";
}

namespace {

bool same_solver_settings(const Session& a, const Session& b) {
  return a.solver == b.solver && a.max_iterations == b.max_iterations && a.tolerance == b.tolerance &&
         a.anderson_history == b.anderson_history;
}

// What a session file says of its saved pose's solve.
StartPoseSolve saved_pose_solve(const Session& session) {
  // A file's claim without an energy has nothing to be checked by (deform and render solve on too).
  return session.pose ? StartPoseSolve{session.pose->converged && std::isfinite(session.pose->energy), session.pose->energy}
                      : StartPoseSolve{};
}

void drop_kept_pose(ui::EditorDocument& state) {
  state.pose.reset();
  state.pose_converged = false;
}

bool same_groups(const std::vector<HandleGroup>& a, const std::vector<HandleGroup>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const HandleGroup &x = a[i], &y = b[i];
    if (x.name != y.name || x.role != y.role || x.visible != y.visible || x.translation != y.translation ||
        x.rotation.coeffs() != y.rotation.coeffs() || x.pivot != y.pivot || x.color != y.color ||
        x.vertices != y.vertices) {
      return false;
    }
  }
  return true;
}

// The solver threads yield to the UI thread and to llvmpipe's rasteriser threads: measured on
// the armadillo under Xvfb (2 cores), nice +10 gave the most frames per second and the solver
// still ran about 30 iterations per second in the gaps of the frame pipeline.
LiveSessionOptions live_session_options() {
  LiveSessionOptions options;
  options.solver_thread_nice = 10;
  return options;
}

}  // namespace

bool EditorApp::content_modified() const {
  return doc_.rest != saved_rest_ || !same_solver_settings(doc_.session, saved_session_) ||
         !same_groups(doc_.session.groups, saved_session_.groups);
}

bool EditorApp::modified() const {
  if (!doc_.rest) return false;
  if (content_modified() || relinked_unsaved_) return true;
  // The same groups with another pose: after an edit (a move and its exact inverse), or after a
  // save the solve went on from (reopening would solve from the pose written, elsewhere).
  return (saved_pose_written_ || solved_past_file_ || (history_ && history_->modified())) && pose_differs_from_saved();
}

void EditorApp::take_reference_pose() {
  // The solve's first answer to the file as opened is what reopening it shows again.
  if (!saved_pose_ && !answer_left_file_ && doc_.rest && !content_modified()) set_saved_pose(pose_snapshot(), false);
}

bool EditorApp::pose_differs_from_saved() const {
  // Edited before the file's own answer was known (a selection during the first solve, or a
  // solve that fails): nothing to tell the pose by, and the groups are the file's; unless
  // targets moved away meanwhile, and the pose on screen was solved from theirs.
  if (!saved_pose_) return answer_left_file_;
  if (saved_pose_compared_version_ != pose_version_) {
    saved_pose_compared_version_ = pose_version_;
    pose_differs_from_saved_ = positions_.rows() != saved_pose_->rows() || positions_ != *saved_pose_;
  }
  return pose_differs_from_saved_;
}

void EditorApp::set_saved_pose(std::shared_ptr<const Eigen::MatrixX3d> pose, bool written) {
  saved_pose_ = std::move(pose);
  saved_pose_written_ = written;
  if (saved_pose_) answer_left_file_ = false;
  saved_pose_compared_version_ = ~0ull;
}

EditorApp::EditorApp(GLFWwindow* window, const GlFunctions& gl, EditorOptions options)
    : window_(window),
      gl_(gl),
      options_(std::move(options)),
      // Picking waits for its BVH: just below the UI thread (see BackgroundOpen). The drag-time
      // surface is a nicety: below the solver's threads (nice +10), which the user waits for.
      bvh_builder_("the picking structure", 3),
      simplifier_("the simplified surface", 19) {
  scene_ = std::make_unique<SceneRenderer>(gl_);
  simplify_while_dragging_ = options_.drag_triangles > 0;
  if (simplify_while_dragging_) drag_triangle_budget_ = drag_triangle_budget_edit_ = options_.drag_triangles;
  live_ = std::make_unique<LiveSession>(live_session_options());
  recent_.load(state_dir() / "recent.txt");
  last_frame_time_ = std::chrono::steady_clock::now();
  open_startup();
}

EditorApp::~EditorApp() {
  // Stop the worker before the document it reads goes away.
  if (live_) live_->stop();
}

std::filesystem::path EditorApp::state_dir() const {
  if (options_.state_dir) return *options_.state_dir;
  if (auto dir = ui::default_state_directory()) return *dir;
  return std::filesystem::temp_directory_path() / "arapedit";
}

void EditorApp::report_error(const std::string& message) { report_error(ErrorBox{message, {}, {}, {}}); }

void EditorApp::report_error(ErrorBox box) {
  std::fprintf(stderr, "arapedit: %s\n", box.message.c_str());
  errors_.push_back(std::move(box));
}

// ---------------------------------------------------------------------------------------------
// Opening

void EditorApp::open_startup() {
  if (options_.file) {
    startup_open_ = true;  // if it fails, poll_open opens the demo
    open_now(*options_.file);
    return;
  }
  open_demo();
}

void EditorApp::open_demo() {
  OpenRequest request;
  request.demo = true;
  if (!options_.assets_dir.empty()) request.path = options_.assets_dir / "cactus.session.json";
  start_open(std::move(request));
}

void EditorApp::open_path(const std::filesystem::path& path, MeshChange mesh_change) {
  if (ui::is_selection_path(path)) {
    import_selection(path);  // an edit of this document, not another file to open
    return;
  }
  if (lower_case_extension(path) == ".txt") {
    report_error(path.string() + ": a constraints file (a target per vertex) is read by `arapedit deform "
                 "--constraints`; the editor imports handle selections: .sel (with its .def) and .dmat "
                 "(File > Import selection).");
    return;
  }
  if (modified()) {
    pending_ = Pending::open;
    pending_path_ = path;
    pending_mesh_change_ = mesh_change;
    return;
  }
  open_now(path, mesh_change);
}

void EditorApp::open_now(const std::filesystem::path& path, MeshChange mesh_change,
                         const std::filesystem::path& located_mesh) {
  OpenRequest request;
  request.path = path;
  request.subdivide = options_.subdivide;
  request.mesh_change = mesh_change;
  request.located_mesh = located_mesh;
  start_open(std::move(request));
}

void EditorApp::locate_mesh_of(const ErrorBox& box) {
  locate_session_ = *box.locate_session;
  open_file_dialog(kDialogLocateMesh);
  // Where the mesh was, if that folder is still there (the file renamed), else the session's:
  // a mesh usually sits beside its session. The name it had stays in the name field, so that
  // going to the folder a copy moved to is all it takes.
  std::error_code ec;
  const std::filesystem::path was = box.mesh_to_locate;
  const bool folder_there = !was.empty() && std::filesystem::is_directory(was.parent_path(), ec);
  browser_.navigate(folder_there ? was.parent_path() : std::filesystem::absolute(locate_session_).parent_path());
  browser_.file_name = was.filename().string();
}

void EditorApp::start_open(OpenRequest request) {
  // A newer open supersedes a running one (e.g. a file dropped while another loads).
  if (opener_.busy()) startup_open_ = false;
  if (!request.recovery) restoring_.reset();
  pending_install_.reset();
  open_started_ = std::chrono::steady_clock::now();
  opener_.start(std::move(request));
}

void EditorApp::cancel_open() {
  opener_.cancel();
  pending_install_.reset();
  restoring_.reset();  // the recovery file stays: the next start offers it again
  if (!doc_.rest) {
    startup_open_ = false;
    open_demo();  // nothing to go back to: the editor's empty state is the demo
  }
}

void EditorApp::poll_open() {
  if (pending_install_) {
    // The last frame showed "uploading": the GL work happens in this one.
    OpenOutcome outcome = std::move(*pending_install_);
    pending_install_.reset();
    finish_open(std::move(outcome));
    return;
  }
  std::optional<OpenOutcome> outcome = opener_.take();
  if (!outcome) return;
  if (!outcome->error.empty()) {
    if (outcome->request.recovery) {
      report_error("Could not restore the recovery file " + outcome->request.path.string() + ":\n" + outcome->error);
      restoring_.reset();
    } else if (outcome->request.demo) {
      report_error("Could not create the demo cactus: " + outcome->error);
    } else {
      // A changed mesh of the same vertex count: the error box offers to take it as it is; a
      // session's mesh gone or changed: to locate it.
      report_error(ErrorBox{"Could not open " + outcome->request.path.string() + ":\n" + outcome->error,
                            outcome->relinkable ? std::optional(outcome->request.path) : std::nullopt,
                            outcome->mesh_locatable ? std::optional(outcome->request.path) : std::nullopt,
                            outcome->mesh_to_locate});
      // A file gone since it was listed leaves the recent list (the menu had kept offering it).
      std::error_code ec;
      if (!std::filesystem::exists(outcome->request.path, ec) && !ec) {
        recent_.remove(outcome->request.path);
        try {
          recent_.save(state_dir() / "recent.txt");
        } catch (const std::exception&) {
          // A convenience, as when a file is added.
        }
      }
    }
    // Nothing to go back to (a failed first open, or a failed retry of one): the demo.
    if (!doc_.rest && !outcome->request.demo) open_demo();
    startup_open_ = false;
    return;
  }
  pending_install_ = std::move(outcome);
}

void EditorApp::finish_open(OpenOutcome outcome) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  startup_open_ = false;
  OpenedFile& file = *outcome.file;
  const OpenRequest& request = outcome.request;
  if (request.recovery) {
    if (!restoring_) return;  // superseded by another open meanwhile
    try {
      finish_restore(file);
    } catch (const std::exception& e) {
      report_error("Could not restore the recovery file " + request.path.string() + ":\n" + e.what());
    }
    return;
  }
  OpenRecord record;
  record.name = request.demo ? std::string("cactus demo") : request.path.filename().string();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(request.path, ec);
  record.bytes = ec ? 0 : bytes;
  record.vertices = file.doc.rest->num_vertices();
  record.timings = file.timings;
  record.read_total = outcome.seconds;
  try {
    if (request.demo) {
      // The demo is a template: saving asks for a new place and writes the mesh next to it.
      document_path_.reset();
      mesh_on_disk_.reset();
      mesh_file_.clear();
      derived_from_.clear();
      is_demo_ = true;
      warnings_.clear();
    } else {
      if (modified()) clear_autosave();
      document_path_ = file.session_file;
      mesh_on_disk_ = request.subdivide > 0 && !file.session_file ? nullptr : file.doc.rest;
      mesh_file_ = mesh_on_disk_ ? file.mesh_file : std::filesystem::path();
      derived_from_ = mesh_on_disk_ ? std::filesystem::path() : std::filesystem::absolute(file.mesh_file);
      derived_subdivisions_ = request.subdivide;
      is_demo_ = false;
      warnings_ = file.warnings;
      warnings_.insert(warnings_.begin(), file.relink_notes.begin(), file.relink_notes.end());
    }
    // The picking BVH is built beside the upload and the first frame, not before them.
    start_bvh_build(file.doc.rest);
    // The file's unread fields belong to the file, not to the document's states: kept beside
    // them (undo cannot bring them back, a restore keeps them), gone once a save rewrote it.
    std::vector<std::string> unread = std::exchange(file.doc.session.unread_fields, {});
    install_document(std::move(file.doc),
                     request.demo ? std::string("Open demo cactus") : "Open " + request.path.filename().string());
    unread_fields_ = std::move(unread);
    relinked_unsaved_ = file.relinked;
    relink_notes_ = file.relink_notes;
    record.upload = install_upload_seconds_;
    // The first solve starts from the pose the session was saved with, else from rest, as in a
    // fresh editor: never from the previous document's pose, which the live session would keep
    // for a mesh of the same topology. Undo back to this entry comes back to it too.
    // (The rest pose by the aliasing constructor: it shares the immutable mesh, no copy.)
    const bool saved_pose = file.pose && file.pose->rows() == doc_.rest->V.rows();
    start_pose_.positions = saved_pose ? file.pose : std::shared_ptr<const Eigen::MatrixX3d>(doc_.rest, &doc_.rest->V);
    start_pose_.solve = saved_pose ? saved_pose_solve(doc_.session) : StartPoseSolve{};
    // A pose saved converged is shown as it is; otherwise the first answer the solve gives is.
    set_saved_pose(start_pose_.solve.converged ? start_pose_.positions : nullptr, false);
    {
      ui::EditorDocument opened = doc_;
      opened.pose = start_pose_.positions;
      opened.pose_converged = start_pose_.solve.converged;
      opened.pose_energy = start_pose_.solve.energy;
      history_->amend(std::move(opened));
      history_->mark_saved();  // the entry still is the file as opened
    }
    if (file.camera) apply_file_camera(*file.camera);
    if (!request.demo) {
      recent_.add(request.path);
      try {
        recent_.save(state_dir() / "recent.txt");
      } catch (const std::exception&) {
        // The recent list is a convenience; a read-only state folder must not block opening.
      }
      after_open(file.session_file ? file.session_file : std::optional<std::filesystem::path>(file.mesh_file));
      if (!warnings_.empty()) {
        show_notice("Opened with " + std::to_string(warnings_.size()) +
                    (warnings_.size() == 1 ? " warning" : " warnings") + ": " + warnings_.front());
      }
      browser_.navigate(std::filesystem::absolute(request.path).parent_path());
    } else {
      after_open(std::nullopt);
    }
  } catch (const std::exception& e) {
    report_error((request.demo ? std::string("Could not create the demo cactus: ")
                               : "Could not open " + request.path.string() + ":\n") +
                 e.what());
  }
  record.install = std::chrono::duration<double>(Clock::now() - start).count();
  record.waiting_first_frame = scene_->has_mesh();
  last_open_ = record;
  std::fprintf(stderr, "arapedit: opened %s: %d vertices, read %.2f s (parse %.2f, subdivide %.2f, fingerprint %.2f), "
               "install %.2f s (upload %.2f)\n",
               record.name.c_str(), record.vertices, record.read_total, record.timings.read, record.timings.subdivide,
               record.timings.fingerprint, record.install, record.upload);
}

void EditorApp::install_document(ui::EditorDocument doc, const std::string& label) {
  doc_ = std::move(doc);
  unread_fields_.clear();
  asking_unread_fields_ = false;
  unread_fields_accepted_ = false;
  if (history_) {
    history_->reset(doc_, label);
  } else {
    history_.emplace(doc_, label, 200);
  }
  saved_session_ = doc_.session;
  saved_rest_ = doc_.rest;
  answer_left_file_ = false;
  solved_past_file_ = false;
  file_targets_.resize(0, 3);
  positions_ = doc_.rest->V;
  ++pose_version_;
  const auto upload_start = std::chrono::steady_clock::now();
  scene_->set_mesh(*doc_.rest);
  install_upload_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - upload_start).count();
  renderer_mesh_ = doc_.rest;
  bvh_stale_ = true;
  visibility_.reset();
  hover_vertex_ = -1;
  drag_ = Drag::none;
  gizmo_drag_.reset();
  modal_.reset();
  energy_history_.clear();
  last_energy_ = 0.0;
  last_iteration_ = 0;
  posted_mesh_.reset();
  solver_input_error_.clear();  // a new document's fault is said again
  posted_indices_.clear();
  accept_from_generation_ = ~0ull;
  // The up axis stays as the user set it (View > Z up) unless the session's camera says otherwise.
  camera_ = OrbitCamera::framing(bounding_box_of_faces(doc_.rest->V, doc_.rest->F), visible_view_aspect(), camera_.up_axis,
                                 OrbitCamera::kDefaultYaw, OrbitCamera::kDefaultPitch, 0.7);
  snap_step_typed_ = false;  // a new mesh: its own grid
  follow_ground_grid();
  start_pose_ = {};
  mark_changed();
  history_version_ = doc_version_;
}

void EditorApp::apply_file_camera(const SessionCamera& saved) {
  OrbitCamera candidate = camera_;
  ui::apply_session_camera(saved, candidate);
  // A camera a million mesh sizes off (a hand-edited or damaged file) would show an empty view:
  // its up axis and field of view are kept, the view frames the mesh (as `render` does).
  const BoundingBox box = bounding_box_of_faces(positions_, doc_.rest->F);
  if (const std::string problem = camera_reach_problem(candidate, box); !problem.empty()) {
    warnings_.push_back("camera: " + problem + "; the view frames the mesh instead");
    candidate.frame(box, visible_view_aspect(), 0.7);
  }
  camera_ = candidate;
  follow_ground_grid();  // the file's up axis may put the ground on another plane
}

void EditorApp::follow_ground_grid() {
  // Ctrl-snapping moves by the ground grid's lines: a fixed 0.1 was half of a 0.18-wide horse
  // and nothing on a 900-wide one.
  if (snap_step_typed_ || !doc_.rest) return;
  snap_.translate_step = ground_grid_spacing(bounding_box_of_faces(doc_.rest->V, doc_.rest->F), camera_.up_axis);
}

void EditorApp::after_open(const std::optional<std::filesystem::path>& recovery_reference) {
  last_autosave_failure_.clear();  // a new document's autosave failures are said again
  const std::string name = document_path_     ? session_stem(*document_path_)
                           : is_demo_           ? std::string("cactus-demo")
                           : !mesh_file_.empty() ? mesh_file_.stem().string()
                                                : derived_stem();
  const ui::RecoveryFiles files = ui::recovery_files_for(state_dir() / "recovery", recovery_key(), name);
  autosaver_.reset();  // the previous document's lock first: it may be this one's
  recovery_unresolved_ = false;
  autosaver_.emplace(files, options_.autosave_interval);
  autosaver_->forget(change_count_);
  if (autosaver_->locked_by_another_editor()) {
    // Its recovery file is that editor's live work, not a crash's: neither offered nor touched.
    recovery_offer_.reset();
    warnings_.push_back("Another arapedit window has " + document_name() +
                        " open: this window does not autosave it (its recovery file is the other window's)");
    show_notice(warnings_.back());
    return;
  }
  // A recovery file newer than the document is work a crash interrupted: offer it.
  recovery_offer_ = ui::find_recovery(files, recovery_reference);
  recovery_unresolved_ = recovery_offer_.has_value();
}

std::string EditorApp::recovery_key() const {
  if (document_path_) return "session:" + std::filesystem::absolute(*document_path_).lexically_normal().string();
  if (!is_demo_ && !mesh_file_.empty()) {
    return "mesh:" + std::filesystem::absolute(mesh_file_).lexically_normal().string();
  }
  if (!is_demo_ && !derived_from_.empty())
    return "subdivided:" + std::to_string(derived_subdivisions_) + ":" + derived_from_.lexically_normal().string();
  return "demo";
}

std::string EditorApp::derived_stem() const {
  return derived_from_.empty() ? std::string("untitled")
                               : derived_from_.stem().string() + "-subdivided" + std::to_string(derived_subdivisions_);
}

std::string EditorApp::document_name() const {
  return document_path_ ? document_path_->filename().string()
         : is_demo_    ? std::string("cactus demo (untitled)")
         : !mesh_file_.empty() ? mesh_file_.filename().string() + " (no session yet)"
         : !derived_from_.empty()
             ? derived_from_.filename().string() + " subdivided " + std::to_string(derived_subdivisions_) +
                   (derived_subdivisions_ == 1 ? " time" : " times") + " (no session yet)"
             : std::string("untitled");
}

std::string EditorApp::document_title() const { return document_name() + (modified() ? " *" : ""); }

// ---------------------------------------------------------------------------------------------
// Saving and exporting

void EditorApp::save(bool save_as) {
  if (!save_as && document_path_) {
    // The file holds fields this build does not read: replacing it drops them, so ask first
    // (draw_modals: Save anyway, Save as, Cancel).
    if (!unread_fields_.empty() && !std::exchange(unread_fields_accepted_, false)) {
      asking_unread_fields_ = true;
      return;
    }
    save_to(*document_path_);
    return;
  }
  open_file_dialog(kDialogSaveSession);
}

bool EditorApp::shows_a_pose() const {
  return doc_.rest && is_saved_pose(positions_, doc_.rest->V);
}

std::vector<std::filesystem::path> EditorApp::files_replaced_by_saving(const std::filesystem::path& path_in) const {
  // What save_to writes: the session, the mesh beside it when the rest mesh is only in memory,
  // the pose beside it when posed. The open document's own files are not "another file".
  const std::filesystem::path path = std::filesystem::absolute(path_in);
  std::vector<std::filesystem::path> written{path};
  if (!(mesh_on_disk_ && mesh_on_disk_ == doc_.rest))
    written.push_back(mesh_copy_path_for(path));
  if (shows_a_pose()) written.push_back(pose_path_for(path));
  std::vector<std::filesystem::path> replaced;
  std::error_code ec;
  // Saved as another file, the open session's file stays on disk naming its pose and mesh: a.json
  // and a.session.json write the same a.pose (and a.mesh.obj), which are then another session's.
  const bool elsewhere = document_path_ && !std::filesystem::equivalent(path, *document_path_, ec);
  for (const auto& file : written) {
    if (!std::filesystem::exists(file, ec)) continue;
    // The open session's own file counts as another's while it holds fields a save drops.
    const std::string role = own_file_role(file);
    const bool dropping = !unread_fields_.empty() && document_path_ &&
                          std::filesystem::equivalent(file, *document_path_, ec);
    const bool left_behind = elsewhere && ((doc_.session.pose && std::filesystem::equivalent(file, doc_.session.pose->path, ec)) ||
                                           std::filesystem::equivalent(file, doc_.session.mesh_path, ec));
    if (role.empty() || dropping || left_behind) replaced.push_back(file);
  }
  return replaced;
}

std::string EditorApp::role_in_neighbour_session(const std::filesystem::path& file,
                                                  const std::filesystem::path& saving_to) {
  // The sessions whose pose and mesh copy take the same names as this save's.
  const std::filesystem::path folder = std::filesystem::absolute(saving_to).parent_path();
  const std::string stem = session_stem(saving_to);
  std::error_code ec;
  for (const std::string suffix : {".session.json", ".json"}) {
    const std::filesystem::path other = folder / (stem + suffix);
    if (std::filesystem::equivalent(other, saving_to, ec) || !std::filesystem::is_regular_file(other, ec)) continue;
    try {
      const Session neighbour = read_session(other);
      if (neighbour.pose && std::filesystem::equivalent(neighbour.pose->path, file, ec))
        return "the saved pose of " + other.filename().string();
      if (std::filesystem::equivalent(neighbour.mesh_path, file, ec)) return "the rest mesh of " + other.filename().string();
    } catch (const std::exception&) {
      // Not a session we can read: nothing to say about it.
    }
  }
  return {};
}

std::string EditorApp::own_file_role(const std::filesystem::path& path) const {
  const std::string document = document_path_ ? "the open session" : "the open document";
  std::vector<std::pair<std::filesystem::path, std::string>> own;
  if (document_path_) own.emplace_back(*document_path_, document);
  if (!mesh_file_.empty()) own.emplace_back(mesh_file_, document + "'s rest mesh");
  if (!doc_.session.mesh_path.empty()) own.emplace_back(doc_.session.mesh_path, document + "'s rest mesh");
  if (doc_.session.pose) own.emplace_back(doc_.session.pose->path, document + "'s saved pose");
  for (const auto& [file, role] : own) {
    std::error_code ec;
    if (std::filesystem::equivalent(path, file, ec)) return role;
  }
  return {};
}

std::string EditorApp::refusal_to_write(int mode, const std::filesystem::path& path) const {
  const std::string ext = lower_case_extension(path), name = path.filename().string();
  if (mode == kDialogSaveSession)  // what else a save replaces, the overwrite question names
    return ext == ".json" ? std::string() : name + ": a session is a .json file (e.g. pose.session.json)";
  if (mode == kDialogScreenshot && ext != ".png") return name + ": a screenshot is a PNG image (e.g. shot.png)";
  if (mode == kDialogExport && ext != ".obj" && ext != ".off" && ext != ".ply")
    return name + ": the deformed mesh is exported as .obj, .off or .ply";
  if (const std::string role = own_file_role(path); !role.empty())
    return name + " is " + role + ": writing over it would lose it (name another file)";
  return {};
}

void EditorApp::save_to(const std::filesystem::path& path_in) {
  if (!doc_.rest) return;  // nothing opened yet (the first file is still loading)
  try {
    const std::filesystem::path path = std::filesystem::absolute(path_in);
    Session session = doc_.session;
    session.camera = ui::to_session_camera(camera_);
    session.pose.reset();
    check_session_savable(path, session);  // before the mesh or pose beside it is written
    std::optional<std::filesystem::path> mesh_written;
    if (!(mesh_on_disk_ && mesh_on_disk_ == doc_.rest)) {
      // The rest mesh exists only in memory (demo, subdivided, or a new rest pose): store it
      // beside the session so the file is self-contained.
      const std::filesystem::path mesh_path = mesh_copy_path_for(path);
      write_mesh(mesh_path, *doc_.rest);
      mesh_on_disk_ = doc_.rest;
      mesh_file_ = mesh_path;
      mesh_written = mesh_path;
    }
    session.mesh_path = std::filesystem::absolute(mesh_file_);
    // The pose on screen beside it, so reopening shows it again rather than a solve from rest,
    // which may settle in another of ARAP's minima. Written first: a crash before the session's
    // rename leaves the old session, which then finds another save's pose and solves from rest.
    session.pose.reset();
    if (shows_a_pose()) {
      const std::filesystem::path pose_path = pose_path_for(path);
      write_pose_file(pose_path, positions_);
      session.pose = SessionPose{pose_path, pose_hash(positions_), shows_converged_answer(), converged_energy_};
    }
    save_session(path, session);
    unread_fields_.clear();  // the file written holds none (and Save as moved to another file)
    last_autosave_failure_.clear();  // saved: a later autosave failure is news again
    doc_.session.pose = session.pose;
    doc_.session.mesh_path = session.mesh_path;
    ui::EditorDocument saved = doc_;
    saved.pose = history_->current().pose;  // saving is not leaving the state
    history_->amend(std::move(saved));
    history_->mark_saved();
    saved_session_ = doc_.session;
    saved_rest_ = doc_.rest;
    relinked_unsaved_ = false;  // the file now names the mesh as it is: its notes are done
    for (const std::string& note : std::exchange(relink_notes_, {}))
      warnings_.erase(std::remove(warnings_.begin(), warnings_.end(), note), warnings_.end());
    set_saved_pose(pose_snapshot(), true);  // what was on screen (the rest pose when no pose was written)
    if (autosaver_) autosaver_->clear(change_count_);
    const bool renamed = !document_path_ || *document_path_ != path;
    document_path_ = path;
    is_demo_ = false;
    if (renamed) after_open(path);
    recent_.add(path);
    try {
      recent_.save(state_dir() / "recent.txt");
    } catch (const std::exception&) {
    }
    ++saves_;
    // Say so when the rest mesh went into a file of its own: the user did not name that one.
    show_notice("Saved " + path.string() +
                (mesh_written ? " and its rest mesh " + mesh_written->filename().string() : std::string()));
    if (save_then_continue_) {
      save_then_continue_ = false;
      if (pending_ == Pending::quit) {
        quit_confirmed_ = true;
      } else if (pending_ == Pending::open) {
        pending_ = Pending::none;
        open_now(pending_path_, pending_mesh_change_);
      }
      pending_ = Pending::none;
    }
  } catch (const std::exception& e) {
    save_then_continue_ = false;
    report_error("Could not save " + path_in.string() + ":\n" + e.what());
  }
}

void EditorApp::export_mesh(const std::filesystem::path& path) {
  if (!doc_.rest) return;
  if (const std::string refusal = refusal_to_write(kDialogExport, path); !refusal.empty()) {
    report_error("Could not export " + path.string() + ":\n" + refusal);
    return;
  }
  try {
    Mesh out = *doc_.rest;
    out.V = positions_;
    // File normals describe the rest shape: recomputed for the pose, in the file's structure;
    // UVs and colours carry over unchanged.
    recompute_normals(out);
    write_mesh(path, out);
    std::string exported = "Exported the deformed mesh to " + path.string();
    for (const std::string& lost : what_write_mesh_drops(path, out)) exported += "\n(without the " + lost + ")";
    show_notice(std::move(exported));
  } catch (const std::exception& e) {
    report_error("Could not export " + path.string() + ":\n" + e.what());
  }
}

void EditorApp::take_screenshot(const std::filesystem::path& path) {
  if (const std::string refusal = refusal_to_write(kDialogScreenshot, path); !refusal.empty()) {
    report_error("Could not save the screenshot " + path.string() + ":\n" + refusal);
    return;
  }
  screenshot_request_ = path;
}

// ---------------------------------------------------------------------------------------------
// Recovery

void EditorApp::restore_recovery() {
  if (!recovery_offer_) return;
  restoring_ = *recovery_offer_;
  recovery_offer_.reset();
  // Read on the loader's thread too: a recovery session of a big mesh names a 261 MB file
  // (reused without reading when it is the open document's mesh).
  OpenRequest request;
  request.path = restoring_->files.session;
  request.recovery = true;
  request.reuse_mesh = doc_.rest;
  request.reuse_fingerprint = doc_.session.fingerprint;
  start_open(std::move(request));
}

void EditorApp::finish_restore(OpenedFile& file) {
  const ui::RecoveryCandidate candidate = *restoring_;
  restoring_.reset();
  recovery_unresolved_ = false;  // restored: the files are this session's autosave from here on
  const bool mesh_is_copy = candidate.files.is_mesh_copy(file.doc.session.mesh_path);
  ui::EditorDocument doc = std::move(file.doc);
  const bool new_mesh = doc.rest != doc_.rest;
  // The recovery copy of an in-memory mesh is temporary: keep the document's own mesh path (a
  // save writes the mesh beside the session when it is not on disk). So does the open mesh
  // reused: the recovery may name where it was before it moved.
  if (mesh_is_copy || !new_mesh) doc.session.mesh_path = doc_.session.mesh_path;
  if (doc_version_ == history_version_) keep_pose_in_history();  // before the pose is replaced
  history_version_ = ~0ull;  // commit below must not keep the recovered mesh's rest shape
  doc_ = std::move(doc);
  if (new_mesh) {
    positions_ = doc_.rest->V;
    ++pose_version_;
    scene_->set_mesh(*doc_.rest);
    renderer_mesh_ = doc_.rest;
    bvh_stale_ = true;
  }
  warnings_ = file.warnings;  // e.g. a damaged recovery pose: the restore solves from rest
  if (file.camera) apply_file_camera(*file.camera);  // may add its own
  commit("Restore recovered work");
  // The solve continues from the pose the recovered work showed (a solve from elsewhere may
  // settle in another of ARAP's minima).
  if (file.pose && file.pose->rows() == doc_.rest->V.rows()) {
    start_pose_.positions = file.pose;
    start_pose_.solve = saved_pose_solve(doc_.session);
  }
  std::string restored = "Restored unsaved work from " + candidate.modified_at;
  if (!warnings_.empty()) {
    restored += ", with " + std::to_string(warnings_.size()) + (warnings_.size() == 1 ? " warning" : " warnings") +
               ": " + warnings_.front();
  }
  show_notice(std::move(restored));
}

void EditorApp::discard_recovery() {
  if (!recovery_offer_) return;
  ui::remove_recovery(recovery_offer_->files);
  recovery_offer_.reset();
  recovery_unresolved_ = false;
}

// ---------------------------------------------------------------------------------------------
// Edits and history

void EditorApp::touch() {
  // The first change since the current history entry: the pose on screen is that entry's
  // (a drag, say, moves the targets for frames before it is committed).
  if (doc_version_ == history_version_) keep_pose_in_history();
  mark_changed();
}

void EditorApp::return_to_current_entry() {
  // An uncommitted change taken back (Esc during a drag): the document is the history's current
  // entry again, and so is the pose the entry kept, not wherever the drag's solve had got to.
  if (history_ && same_groups(doc_.session.groups, history_->current().session.groups)) {
    start_pose_ = kept_pose_of(history_->current());
    mark_changed();
    history_version_ = doc_version_;
  } else {
    touch();
  }
}

void EditorApp::mark_changed() {
  ++doc_version_;
  markers_dirty_ = true;
  stiffness_dirty_ = true;  // undo, redo and open may change the painted rigidity
}

std::string EditorApp::far_target_of(const HandleGroup& group) {
  if (!doc_.rest) return {};
  if (far_check_rest_.lock() != doc_.rest) {
    far_check_box_ = bounding_box(doc_.rest->V);
    far_check_rest_ = doc_.rest;
  }
  return far_target_of_group(group, doc_.rest->V, far_check_box_);
}

void EditorApp::commit(const std::string& label) {
  if (doc_version_ == history_version_) keep_pose_in_history();  // an edit committed at once
  ui::EditorDocument entry = doc_;
  drop_kept_pose(entry);  // not known until the user leaves the new state
  history_->push(label, std::move(entry));
  ++change_count_;
  mark_changed();
  history_version_ = doc_version_;
}

std::shared_ptr<const Eigen::MatrixX3d> EditorApp::pose_snapshot() {
  if (!pose_snapshot_ || pose_snapshot_version_ != pose_version_) {
    pose_snapshot_ = std::make_shared<const Eigen::MatrixX3d>(positions_);
    pose_snapshot_version_ = pose_version_;
  }
  return pose_snapshot_;  // shared by every entry left with the same pose (selections, renames)
}

void EditorApp::keep_pose_in_history() {
  if (!history_ || !doc_.rest || positions_.rows() != doc_.rest->V.rows()) return;
  {
    ui::EditorDocument& left = history_->current_for_annotation();
    left.pose = pose_snapshot();
    left.pose_converged = shows_converged_answer();
    left.pose_energy = left.pose_converged ? converged_energy_ : std::numeric_limits<double>::quiet_NaN();
  }
  // A budget for the kept poses (the 2.7M-vertex armadillo's is 66 MB): those farthest from the
  // current entry go first, and undoing to those solves from the pose on screen, as before.
  constexpr std::size_t kPoseBudgetBytes = std::size_t{256} << 20;
  std::vector<const Eigen::MatrixX3d*> kept;  // distinct poses, nearest the current entry first
  std::vector<ui::EditorDocument*> states;
  history_->for_each_state([&](ui::EditorDocument& state) { states.push_back(&state); });
  // Nearest first, in either direction: the entries an undo or a redo reaches next keep theirs.
  std::vector<std::size_t> by_distance(states.size());
  std::iota(by_distance.begin(), by_distance.end(), std::size_t{0});
  const auto current = static_cast<long long>(history_->index());
  std::stable_sort(by_distance.begin(), by_distance.end(), [&](std::size_t a, std::size_t b) {
    return std::llabs(static_cast<long long>(a) - current) < std::llabs(static_cast<long long>(b) - current);
  });
  std::size_t bytes = 0;
  for (const std::size_t i : by_distance) {
    ui::EditorDocument& state = *states[i];
    if (!state.pose) continue;
    if (std::find(kept.begin(), kept.end(), state.pose.get()) != kept.end()) continue;
    const std::size_t size = static_cast<std::size_t>(state.pose->size()) * sizeof(double);
    if (bytes + size > kPoseBudgetBytes && !kept.empty()) {
      drop_kept_pose(state);
      continue;
    }
    bytes += size;
    kept.push_back(state.pose.get());
  }
  // Entries farther than a dropped one may still share a kept pose: drop those whose pose went.
  for (ui::EditorDocument* state : states)
    if (state->pose && std::find(kept.begin(), kept.end(), state->pose.get()) == kept.end()) drop_kept_pose(*state);
}

void EditorApp::undo() {
  if (!history_ || !history_->can_undo() || drag_ != Drag::none || modal_) return;
  jump_to_history(history_->index() - 1);
}

void EditorApp::redo() {
  if (!history_ || !history_->can_redo() || drag_ != Drag::none || modal_) return;
  jump_to_history(history_->index() + 1);
}

void EditorApp::jump_to_history(std::size_t index) {
  if (!history_ || index >= history_->size() || drag_ != Drag::none || modal_) return;
  if (doc_version_ == history_version_) keep_pose_in_history();  // redo comes back to this pose
  doc_ = history_->jump_to(index);
  start_pose_ = kept_pose_of(doc_);  // the next post to the solver starts from it
  drop_kept_pose(doc_);
  if (doc_.rest != renderer_mesh_) {
    positions_ = doc_.rest->V;
    ++pose_version_;
    scene_->set_mesh(*doc_.rest);
    renderer_mesh_ = doc_.rest;
    bvh_stale_ = true;
  }
  ++change_count_;
  mark_changed();
  history_version_ = doc_version_;
}

ui::SelectionOp EditorApp::op_from_modifiers(ui::SelectionOp plain) const {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.KeyCtrl) return ui::SelectionOp::remove;
  if (io.KeyShift) return ui::SelectionOp::add;
  return plain;
}

void EditorApp::select_vertices(ui::SelectionOp op, const std::vector<int>& vertices, const std::string& label,
                                bool counted) {
  const ui::Selection before = doc_.selection;
  const int active_before = doc_.active_group;
  doc_.selection.apply(op, vertices);
  if (vertices.size() == 1 && op != ui::SelectionOp::remove) {
    const int g = ui::group_of_vertex(doc_, vertices.front());
    if (g >= 0) doc_.active_group = g;  // clicking a handle's vertex picks that handle
  }
  if (doc_.selection == before && doc_.active_group == active_before) return;
  commit(counted ? selection_label(label, op, before.count(), doc_.selection.count()) : label);
}

void EditorApp::make_group(HandleRole role) {
  if (!groups_may_change(role == HandleRole::anchor ? "New anchor group" : "New movable group")) return;
  if (doc_.rest && doc_.selection.empty()) {
    // Nothing went wrong: the next step is to select (as G with no active group says).
    show_notice(std::string("Select vertices first (click, C brush, B box), then Ctrl+") +
                (role == HandleRole::anchor ? "Shift+G makes an anchor group" : "G makes a movable group"));
    return;
  }
  try {
    if (role == HandleRole::anchor && doc_.rest && positions_.rows() == doc_.rest->V.rows()) {
      // Vertices the pose has moved go back to rest once anchored: tell the user why they jump.
      const double tolerance = 1e-9 * std::max(bounding_box(doc_.rest->V).diagonal(), 1e-300);
      const auto& flags = doc_.selection.flags();
      for (std::size_t v = 0; v < flags.size(); ++v)
        if (flags[v] != 0 &&
            (positions_.row(static_cast<Eigen::Index>(v)) - doc_.rest->V.row(static_cast<Eigen::Index>(v))).norm() >
                tolerance) {
          show_notice("Anchors hold their vertices at rest: the posed ones just anchored went back (Ctrl+Z undoes)");
          break;
        }
    }
    // A vertex is in one group at most: say which groups the new one takes vertices from.
    std::string taken_from;
    for (const ui::GroupTakenFrom& t : ui::groups_taken_by_selection(doc_)) {
      taken_from += (taken_from.empty() ? "" : ", ") + std::to_string(t.vertices) + " from '" +
                    doc_.session.groups[static_cast<std::size_t>(t.group)].name + "'" +
                    (t.emptied ? " (all: it is removed)" : "");
    }
    ui::add_group_from_selection(doc_, role, "", positions_);
    if (!taken_from.empty()) {
      show_notice("The new group took " + taken_from + " (a vertex is in one group at most; Ctrl+Z undoes)");
    }
    doc_.selection.clear();  // the group's colour shows instead of the selection's
    commit(role == HandleRole::anchor ? "New anchor group" : "New movable group");
  } catch (const InvalidInputError& e) {
    report_error(e.what());
  }
}

bool EditorApp::groups_may_change(const char* what) {
  // A G/R transform rewrites its group by index from a snapshot every frame, and a drag holds
  // one: an edit of the groups under them would be undone by the next frame, or shift the
  // index past the end. A transform is cancelled (as a click elsewhere would); a drag refuses.
  if (modal_) finish_modal(false);
  if (drag_ != Drag::none) {
    show_notice(std::string(what) + ": not while dragging");
    return false;
  }
  return true;
}

void EditorApp::add_selection_to_active_group() {
  if (doc_.active_group < 0 || !groups_may_change("Add selected")) return;
  try {
    const int target = doc_.active_group;
    std::string taken_from;
    for (const ui::GroupTakenFrom& t : ui::groups_taken_by_selection(doc_)) {
      if (t.group == target) continue;
      taken_from += (taken_from.empty() ? "" : ", ") + std::to_string(t.vertices) + " from '" +
                    doc_.session.groups[static_cast<std::size_t>(t.group)].name + "'" +
                    (t.emptied ? " (all: it is removed)" : "");
    }
    const ui::GroupMembershipChange change = ui::add_selection_to_group(doc_, target);
    const std::string& name = doc_.session.groups[static_cast<std::size_t>(change.group)].name;
    const bool anchor = doc_.session.groups[static_cast<std::size_t>(change.group)].role == HandleRole::anchor;
    show_notice("Added " + count_text(change.vertices, "vertex", "vertices") + " to '" + name + "'" +
                (taken_from.empty() ? "" : ", taking " + taken_from + " (a vertex is in one group at most)") +
                (anchor ? "; an anchor holds them at rest" : ""));
    commit("Add to " + name);
  } catch (const InvalidInputError& e) {
    show_notice(std::string(e.what()));
  }
}

void EditorApp::remove_selection_from_active_group() {
  if (doc_.active_group < 0 || !groups_may_change("Remove selected")) return;
  try {
    const ui::GroupMembershipChange change = ui::remove_selection_from_group(doc_, doc_.active_group);
    const std::string& name = doc_.session.groups[static_cast<std::size_t>(change.group)].name;
    show_notice("Removed " + count_text(change.vertices, "vertex", "vertices") + " from '" + name + "': free now");
    commit("Remove from " + name);
  } catch (const InvalidInputError& e) {
    show_notice(std::string(e.what()));
  }
}

void EditorApp::import_selection(const std::filesystem::path& path) {
  if (!doc_.rest) {
    report_error("Open a mesh before importing the selection " + path.string() + ".");
    return;
  }
  // The groups are about to change under whatever holds one of them (a G/R transform, a drag),
  // or to be replaced with the document (an open in progress): not now.
  if (modal_) finish_modal(false);
  if (drag_ != Drag::none || loading() || pending_ != Pending::none) {
    report_error("Could not import " + path.string() + " now: finish the drag or the open first.");
    return;
  }
  try {
    ui::ImportedSelection imported = ui::read_selection_for(doc_, path);
    if (imported.groups.empty()) {
      // Replacing the groups with none would only delete the user's.
      std::string why = imported.warnings.empty() ? std::string() : ":\n" + imported.warnings.front();
      report_error("Could not import " + path.string() + ": it selects no vertices" + why);
      return;
    }
    // A transform every solve would refuse (a .def throwing the handle a million mesh sizes
    // away) is refused here, naming its file, as `session import` refuses it.
    for (const HandleGroup& g : imported.groups)
      if (const std::string far = far_target_of(g); !far.empty()) {
        report_error("Could not import " + (imported.def_file ? *imported.def_file : path).string() + ": group '" +
                     g.name + "' would put " + far);
        return;
      }
    const std::size_t replaced = doc_.session.groups.size(), count = imported.groups.size();
    ui::replace_groups(doc_, std::move(imported.groups));
    commit("Import " + path.filename().string());
    show_notice("Imported " + std::to_string(count) + (count == 1 ? " group" : " groups") + " from " +
                path.filename().string() + (imported.def_file ? " and " + imported.def_file->filename().string() : "") +
                (replaced > 0 ? ", replacing " + std::to_string(replaced) + " (Ctrl+Z undoes)" : "") +
                (lower_case_extension(path) == ".sel" && !imported.def_file
                     ? "; no " + path.stem().string() + ".def beside it: the handle stays at rest"
                     : ""));
    warnings_ = std::move(imported.warnings);  // what the last open or import warned about
  } catch (const std::exception& e) {
    report_error("Could not import " + path.string() + ":\n" + e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// Solver

void EditorApp::show_rest_positions() {
  if (!doc_.rest) return;
  if (positions_.rows() != doc_.rest->V.rows() || positions_ != doc_.rest->V) {
    positions_ = doc_.rest->V;
    ++pose_version_;
    scene_->update_positions(positions_);
    bvh_stale_ = true;
  }
}

EditorApp::PutBackPose EditorApp::take_start_pose() {
  PutBackPose pose = std::exchange(start_pose_, {});
  if (!pose.positions || !doc_.rest || pose.positions->rows() != doc_.rest->V.rows()) return {};
  positions_ = *pose.positions;  // shown at once; the solve from it converges in a step or two
  ++pose_version_;
  scene_->update_positions(positions_);
  bvh_stale_ = true;
  return pose;
}

void EditorApp::claim_put_back(const StartPoseSolve& solve) {
  // The pose just put back keeps its claim at once, before the worker's frame confirms it: an
  // undo or a save in between would otherwise keep it as unconverged (the worker declines only
  // a claim about other targets, and then solves, replacing the pose).
  if (solve.converged) note_converged_pose(generation_, solve.energy);
}

void EditorApp::note_converged_pose(std::uint64_t generation, double energy) {
  converged_pose_version_ = pose_version_;
  converged_generation_ = generation;
  converged_energy_ = energy;
  if (generation == generation_) take_reference_pose();
}

EditorApp::PutBackPose EditorApp::kept_pose_of(const ui::EditorDocument& entry) {
  return {entry.pose, {entry.pose_converged, entry.pose_energy}};
}

bool EditorApp::puts_back_another_pose() const {
  const std::shared_ptr<const Eigen::MatrixX3d>& pose = start_pose_.positions;
  if (!pose || !doc_.rest || pose->rows() != doc_.rest->V.rows()) return false;
  // The snapshot of the pose on screen is shared by the entries left with it: no comparison.
  if (pose == pose_snapshot_ && pose_snapshot_version_ == pose_version_) return false;
  return positions_.rows() != pose->rows() || positions_ != *pose;
}

bool EditorApp::shows_converged_answer() const {
  return converged_pose_version_ == pose_version_ && converged_generation_ == generation_ &&
         accept_from_generation_ != ~0ull && synced_version_ == doc_version_ && solver_input_error_.empty();
}

void EditorApp::sync_solver() {
  if (!doc_.rest || synced_version_ == doc_version_) return;
  synced_version_ = doc_version_;
  // Back at the file's own entry (an undo): its pose is put back and solved from again.
  const bool at_file_entry = !history_ || !history_->modified();
  if (at_file_entry) answer_left_file_ = false;
  try {
    const Constraints c = session_constraints(doc_.session, doc_.rest->V);
    solver_input_error_.clear();
    if (c.indices.empty()) {
      // Without handles ARAP's answer is the rest pose: no solve needed.
      start_pose_ = {};
      accept_from_generation_ = ~0ull;
      posted_mesh_.reset();
      posted_indices_.clear();
      show_rest_positions();
      take_reference_pose();  // the rest pose is the answer
      return;
    }
    const bool structural = posted_mesh_ != doc_.rest || c.indices != posted_indices_ ||
                            !same_solver_settings(posted_settings_, doc_.session);
    if (structural) {
      StructuralChange change;
      change.mesh = doc_.rest;
      change.constrained = c.indices;
      change.settings = doc_.session.solver;
      change.options = session_solve_options(doc_.session);
      change.targets = c.targets;
      change.generation = ++generation_;
      PutBackPose start = take_start_pose();
      change.start_pose = std::move(start.positions);
      change.start_pose_solve = start.solve;
      put_back_generation_ = change.start_pose ? generation_ : 0;
      claim_put_back(start.solve);
      live_->post_structure(std::move(change));
      accept_from_generation_ = generation_;
      posted_mesh_ = doc_.rest;
      posted_indices_ = c.indices;
      posted_settings_ = doc_.session;
      posted_settings_.groups.clear();
      posted_targets_ = c.targets;
    } else if (c.targets.rows() != posted_targets_.rows() || c.targets != posted_targets_ ||
               puts_back_another_pose()) {
      // Also for the same targets when the pose put back is another than the one on screen: a
      // history click or a restore onto equal groups whose entry kept another of ARAP's minima.
      PutBackPose start = take_start_pose();
      const bool put_back = start.positions != nullptr;
      live_->post_targets(c.targets, ++generation_, std::move(start.positions), start.solve);
      // Frames of the solve this interrupts would cover the pose just put back.
      if (put_back) accept_from_generation_ = generation_;
      put_back_generation_ = put_back ? generation_ : 0;
      if (put_back) claim_put_back(start.solve);
      posted_targets_ = c.targets;
    }
    start_pose_ = {};  // an undo that moved no target and kept this very pose leaves the solver alone
    // Only targets other than the file's count: a selection's undo re-posts the same ones.
    if (at_file_entry)
      file_targets_ = c.targets;
    else if (!saved_pose_ && (c.targets.rows() != file_targets_.rows() || c.targets != file_targets_))
      answer_left_file_ = true;
  } catch (const std::exception& e) {
    start_pose_ = {};
    // Said once, when the fault appears: every later edit (a drag, each frame) finds it again,
    // with other numbers, until the groups are mended; the solver panel shows the newest.
    const std::string message = std::string("Solver input: ") + e.what();
    if (solver_input_error_.empty()) report_error(message);
    solver_input_error_ = message;
  }
}

void EditorApp::take_solver_frames() {
  while (auto error = live_->take_error()) report_error("Solver: " + *error);
  if (!live_->try_take_frame(frame_)) return;
  if (accept_from_generation_ == ~0ull || frame_.mesh != doc_.rest ||
      frame_.generation < accept_from_generation_ || frame_.positions.rows() != doc_.rest->V.rows()) {
    return;  // a pose for an older mesh or constrained set
  }
  // A pose put back was saved converged: when one iteration from it ends the solve, it stays
  // exactly as it was, so reopening, restoring or undoing shows (and saves again) the very pose
  // saved, not one a step further on (~1e-4 relative per reopen). A solve that goes on shows
  // its frames from the second iteration; one answered without iterating (rigid targets: the
  // motion, found at once) shows its answer.
  const bool put_back = frame_.generation == put_back_generation_;
  // An iteration cap of 1 ends the solve at its first frame: shown, or the solver's iterate never is.
  const bool capped_here = !frame_.converged && frame_.iteration >= posted_settings_.max_iterations;
  if (put_back && frame_.iteration <= 1 && !(frame_.converged && frame_.iteration == 0) && !capped_here) {
    if (!frame_.converged) return;
    put_back_generation_ = 0;
    note_converged_pose(frame_.generation, frame_.energy);  // the pose put back, confirmed by one iteration
    if (std::isfinite(frame_.energy)) {
      last_iteration_ = frame_.iteration;
      last_energy_ = frame_.energy;
      energy_history_.add(frame_.generation, frame_.iteration, frame_.energy);
    }
    return;
  }
  positions_ = frame_.positions;
  ++pose_version_;
  if (frame_.converged && !frame_.preview) note_converged_pose(frame_.generation, frame_.energy);
  const auto floats = static_cast<std::size_t>(3 * positions_.rows());
  if (frame_.vertices.size() == floats && frame_.normals.size() == floats) {
    scene_->update_packed(frame_.vertices, frame_.normals);  // the worker packed both already
  } else {
    scene_->update_positions(positions_);
  }
  bvh_stale_ = true;
  // Energy versus iteration of the current solve: the frame carries every iteration's energy,
  // so the iterations between the frames the UI took are filled in too.
  const int known = std::min(static_cast<int>(frame_.energy_history.size()), frame_.iteration);
  for (int k = energy_history_.recorded_through(frame_.generation); k < known; ++k)
    energy_history_.add(frame_.generation, k + 1, frame_.energy_history[static_cast<std::size_t>(k)]);
  energy_history_.add(frame_.generation, frame_.iteration, frame_.energy);
  if (std::isfinite(frame_.energy)) {
    last_iteration_ = frame_.iteration;
    last_energy_ = frame_.energy;
  } else {  // a first global step's pose comes before its energy: show the newest evaluated one
    const LiveStats stats = live_->stats();
    last_iteration_ = stats.iteration;
    last_energy_ = stats.energy;
  }
}

void EditorApp::reset_pose() {
  for (std::size_t g = 0; g < doc_.session.groups.size(); ++g) {
    ui::reset_group_transform(doc_, static_cast<int>(g));
  }
  commit("Reset pose");
}

void EditorApp::solve_on() {
  if (!live_ || !posted_mesh_ || posted_mesh_ != doc_.rest) return;
  // The same targets from the pose the capped solve left: the worker continues from it (and
  // from its rotations), so this is the solve the cap had cut short, not a new start.
  live_->post_targets(posted_targets_, ++generation_);
  solved_past_file_ = true;  // the pose it reaches is one to save (or to be asked about)
}

void EditorApp::apply_rest_pose() {
  try {
    // The entry left keeps the pose and its claim as they are now, before the pose becomes the
    // new rest (commit would take it afterwards, as a pose of unknown standing).
    if (doc_version_ == history_version_) keep_pose_in_history();
    ui::apply_as_rest_pose(doc_, positions_);
    follow_ground_grid();  // the grid follows the new rest shape
    history_version_ = ~0ull;
    scene_->set_mesh(*doc_.rest);
    renderer_mesh_ = doc_.rest;
    positions_ = doc_.rest->V;
    ++pose_version_;
    bvh_stale_ = true;
    commit("Apply as rest pose");
  } catch (const std::exception& e) {
    report_error(e.what());
  }
}

// ---------------------------------------------------------------------------------------------
// Frame

double EditorApp::frames_per_second() const {
  // The newest run of frames only, back to about a second: an interval longer than 200 ms in
  // which the frame before it did not work is a wait for input, and the frames before it are
  // another episode (after a drag, the HUD must read idle, not the drag's rate for ever). A
  // working frame counts at any length: a 690k-vertex mesh's 2 s frames must read as 0.5 fps.
  constexpr float kWindowMs = 1000.0f, kIdleWaitMs = 200.0f;
  constexpr int kFewestFrames = 3;
  float total = 0.0f;
  int count = 0;
  const std::size_t recorded = std::min(frame_index_, frame_ms_.size());
  for (std::size_t back = 1; back <= recorded; ++back) {
    const std::size_t i = (frame_index_ - back) % frame_ms_.size();
    const float ms = frame_ms_[i];
    if (!(ms < kIdleWaitMs || frame_busy_[i])) break;
    total += ms;
    ++count;
    if (total >= kWindowMs && count >= kFewestFrames) break;
  }
  return count >= kFewestFrames && total > 0.0f ? 1000.0 * count / total : 0.0;
}

EditorApp::FramePace EditorApp::frame_pace() const {
  const LivePhase phase = live_->stats().phase;
  if (phase == LivePhase::solving || drag_ != Drag::none || modal_.has_value() || screenshot_request_.has_value() ||
      synced_version_ != doc_version_ || pending_install_.has_value() || ring_estimator_.busy()) {
    return FramePace::interactive;
  }
  // A free-running loop redrawing an unchanged scene took the cores from the factorizer
  // (nice +10): 0.15 s alone on the armadillo took 0.7-1.0 s in the editor.
  if (phase == LivePhase::factorizing || loading()) return FramePace::background;
  return FramePace::idle;
}

double EditorApp::idle_wait_seconds() const {
  // Four redraws a second of an unchanged armadillo had cost 19% of a core (llvmpipe).
  constexpr double kLongest = 2.0, kShort = 0.25;
  // The e2e tests read the status file, and helper threads hand their results over in update().
  if (options_.debug_status || distortion_.busy() || bvh_builder_.busy() || simplifier_.busy()) return kShort;
  // A frame the worker published after the phase this frame read (its last one comes just
  // before "converged"), and the distortion map that follows it, are due now, not in 2 s.
  if (live_->stats().frames_published > frame_.sequence || color_view_ != ColorView::none) return kShort;
  double wait = kLongest;
  const std::chrono::duration<double> notice_left =
      std::chrono::seconds(6) - (std::chrono::steady_clock::now() - notice_time_);
  if (!notice_.empty() && notice_left.count() > 0.0) wait = std::min(wait, notice_left.count() + 0.05);
  if (autosaver_ && modified()) wait = std::min(wait, 1.0);  // an autosave is at most this late
  return std::max(wait, 0.05);
}

void EditorApp::clear_autosave() {
  // A crash's recovery files not yet restored or discarded (the offer declined by quitting, a
  // restore cancelled or failed) are that session's work: kept for the next start.
  if (autosaver_ && !recovery_unresolved_) autosaver_->clear(change_count_);
}

void EditorApp::queue_recovery_write(std::chrono::steady_clock::time_point now) {
  Session session = doc_.session;
  session.camera = ui::to_session_camera(camera_);
  const bool on_disk = mesh_on_disk_ && mesh_on_disk_ == doc_.rest;
  if (on_disk) session.mesh_path = mesh_file_;
  autosaver_->write(session, doc_.rest, !on_disk, pose_snapshot(), change_count_, now, shows_converged_answer(),
                    converged_energy_);
}

void EditorApp::write_autosave(std::chrono::steady_clock::time_point now) {
  try {
    queue_recovery_write(now);
  } catch (const std::exception& e) {
    // Not cleared: the last recovery written stays on disk, and the next change tries again.
    report_autosave_failure(e.what());
    autosaver_->forget(change_count_);
    autosaver_->note_failure(e.what());
  }
}

void EditorApp::report_autosave_failure(const std::string& why) {
  // Said once per cause: a pose still moving would bring the same refusal every few seconds.
  if (why == last_autosave_failure_) return;
  last_autosave_failure_ = why;
  report_error("Autosave failed: " + why);
}

void EditorApp::quit_on_signal(const char* signal_name) {
  // Ended from outside (a logout, `kill`): nobody can answer a question. Unsaved work goes into
  // the recovery files, written now and waited for; with none, they and the lock are removed.
  // Files another window holds, or a crash's not yet answered, are left alone.
  std::string kept;
  if (autosaver_ && doc_.rest && !recovery_unresolved_ && !autosaver_->locked_by_another_editor()) {
    if (modified()) {
      try {
        queue_recovery_write(std::chrono::steady_clock::now());
        const bool written = autosaver_->wait_written(std::chrono::seconds(30));
        const std::optional<std::string> failed = autosaver_->take_error();
        kept = failed ? "; the unsaved work could not be kept: " + *failed
                      : written ? "; the unsaved work is kept for recovery (" + autosaver_->files().session.string() + ")"
                                : "; the recovery write did not finish in 30 s";
      } catch (const std::exception& e) {
        kept = std::string("; the unsaved work could not be kept: ") + e.what();  // the older recovery files stay
      }
    } else {
      clear_autosave();
    }
  }
  std::fprintf(stderr, "arapedit: %s: quitting%s\n", signal_name, kept.c_str());
  quit_confirmed_ = true;
}

void EditorApp::request_quit() {
  if (modified()) {
    pending_ = Pending::quit;
    return;
  }
  clear_autosave();
  quit_confirmed_ = true;
}

void EditorApp::drop_files(const std::vector<std::filesystem::path>& paths) {
  if (!paths.empty()) open_path(paths.front());
}

void EditorApp::update() {
  const auto now = std::chrono::steady_clock::now();
  {
    const float interval = std::chrono::duration<float, std::milli>(now - last_frame_time_).count();
    const auto& last = phase_ms_[(phase_index_ + phase_ms_.size() - 1) % phase_ms_.size()];
    const float work = last[0] + last[1] + last[2] + last[3];
    frame_busy_[frame_index_ % frame_ms_.size()] = phase_index_ > 0 && work >= 0.5f * interval;
    frame_ms_[frame_index_++ % frame_ms_.size()] = interval;
  }
  last_frame_time_ = now;
  ++frames_;
  widgets_.clear();
  open_modal_.clear();

  glfwGetWindowSize(window_, &window_w_, &window_h_);
  glfwGetFramebufferSize(window_, &framebuffer_w_, &framebuffer_h_);
  window_w_ = std::max(window_w_, 1);
  window_h_ = std::max(window_h_, 1);
  scene_style_.pixel_ratio = static_cast<float>(framebuffer_w_) / static_cast<float>(window_w_);

  poll_open();
  take_bvh();
  sync_simplified_surface();
  take_solver_frames();
  if (!saved_pose_ && live_) {
    // A first solve stopped by the iteration cap answers the file too (reopening stops there again).
    const LiveStats stats = live_->stats();
    if (stats.phase == LivePhase::capped && stats.generation == generation_ && stats.frames_published == frame_.sequence &&
        frame_.generation == generation_)
      take_reference_pose();
  }

  draw_menu_bar();
  if (show_left_) draw_left_panel();
  if (show_right_) draw_right_panel();
  draw_status_bar();
  if (loading()) {
    // The document behind the modal is about to be replaced: no edits, no dialogs meanwhile
    // (Esc cancels the open; closing the window still works).
    draw_loading_modal();
    if (ImGui::IsKeyPressed(GLFW_KEY_Q, false) && ImGui::GetIO().KeyCtrl) request_quit();
  } else {
    draw_file_dialog();
    draw_modals();
    handle_shortcuts();
    handle_viewport_input();
  }
  draw_overlays();
  draw_factorizing_strip();
  if (markers_dirty_) refresh_markers();

  sync_solver();
  update_color_view();
  take_ring_radius_estimate();

  // Autosave while there are unsaved changes (not while a recovery offer is pending: the
  // file on disk is what the user is being asked about).
  if (autosaver_ && history_ && !recovery_unresolved_) {
    // The files are written on the autosaver's helper: a failure comes back a frame or more later.
    if (const std::optional<std::string> failed = autosaver_->take_error()) {
      // Not cleared: the last recovery written stays on disk (a crash can still restore it);
      // the write is counted as done, so the next change, not the next frame, tries again.
      report_autosave_failure(*failed);
    }
    if (modified()) {
      autosaver_->note_change(change_count_, now);
      // Besides each change: the pose once the solve has settled, when the last write came
      // while it was still moving (a restore then continues from what was on screen), or its
      // claim once the pose is known converged.
      bool due = autosaver_->due(change_count_, now);
      if (!due && autosaver_->queued_writes() > 0) {
        const LiveStats stats = live_->stats();
        const bool settled = (stats.phase == LivePhase::converged || stats.phase == LivePhase::capped) &&
                             stats.generation == generation_;
        due = settled && autosaver_->pose_due(pose_snapshot(), now, shows_converged_answer());
      }
      if (due) write_autosave(now);
    }
  }

  if (options_.debug_status) write_debug_status();
  if (options_.trace_input) {
    const auto spent = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - now).count();
    std::fprintf(stderr, "arapedit: frame %llu update %.1f ms\n", static_cast<unsigned long long>(frames_), spent);
  }
}

void EditorApp::render() {
  if (screenshot_request_ && scene_->has_mesh()) {
    const std::filesystem::path path = *screenshot_request_;
    screenshot_request_.reset();
    try {
      write_png(path, scene_->render_image(camera_, framebuffer_w_, framebuffer_h_, scene_style_));
      show_notice("Screenshot saved to " + path.string());
    } catch (const std::exception& e) {
      report_error("Could not save the screenshot " + path.string() + ":\n" + e.what());
    }
  }
  try {
    if (scene_->has_mesh()) {
      SceneStyle style = scene_style_;
      style.simplified_surface = wants_simplified_surface();
      style.visible_region = scene_visible_region();
      scene_->draw(camera_, framebuffer_w_, framebuffer_h_, style);
    } else {
      scene_->clear(framebuffer_w_, framebuffer_h_);
    }
  } catch (const std::exception& e) {
    report_error(std::string("Rendering failed: ") + e.what());
    scene_->clear(framebuffer_w_, framebuffer_h_);
  }
}

}  // namespace arapedit::editor
