#pragma once
// EditorApp: the interactive editor's state and per-frame logic, driven by run_editor's Dear
// ImGui loop. It owns the document and its undo history, the live solve session (the solver
// runs only there, on its own thread), the renderer, the camera and every piece of
// interaction state — no globals, no function-level statics.
//
// Per frame (UI thread, GL context current, between ImGui::NewFrame and ImGui::Render):
//   update()  take the newest solver frame, build the panels, handle viewport input (unless
//             ImGui wants the mouse/keyboard), draw overlays, post edits to the solver,
//             autosave, write the debug status.
//   render()  draw the scene with the shared renderer (ImGui is drawn on top by the caller).
// Errors from file IO, the session layer or the solver never escape: they become an ImGui
// modal with the message. Files are read on a BackgroundOpen thread: the window keeps drawing
// an "Opening NAME…" modal (Esc cancels) and the result is installed on the UI thread.
// Thread-safety: UI thread only.
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include "apps/editor/background_mesh_task.h"
#include "apps/editor/background_open.h"
#include "apps/editor/scene_renderer.h"
#include "geometry/mesh.h"
#include "live/live_frame.h"
#include "live/live_mailbox.h"
#include "render/camera.h"
#include "session/session.h"
#include "ui/editor_document.h"
#include "solver/energies/ring_radius_estimate.h"
#include "ui/distortion_worker.h"
#include "ui/energy_history.h"
#include "ui/file_browser.h"
#include "ui/gizmo.h"
#include "ui/modal_transform.h"
#include "ui/recent_files.h"
#include "ui/recovery.h"
#include "ui/screen_view.h"
#include "ui/silhouette.h"
#include "ui/stiffness_brush.h"
#include "ui/triangle_bvh.h"
#include "ui/undo_stack.h"

struct GLFWwindow;

namespace arapedit {
class GlFunctions;
class LiveSession;
struct LiveStats;
}  // namespace arapedit

namespace arapedit::editor {

struct EditorOptions {
  std::optional<std::filesystem::path> file;          ///< mesh or session to open
  std::optional<std::filesystem::path> debug_status;  ///< machine-readable status (tests)
  std::optional<std::filesystem::path> state_dir;     ///< recovery + recent files (default XDG)
  std::filesystem::path assets_dir;                   ///< where the demo session may live
  std::chrono::milliseconds autosave_interval{3000};
  bool trace_input = false;  ///< print key events (ARAPEDIT_TRACE_INPUT=1)
  int subdivide = 0;  ///< midpoint-subdivide the opened mesh this many times (scale tests)
  /// Triangle budget while dragging (View > Simplify while dragging); 0 turns it off.
  int drag_triangles = 20000;
};

/// A selection's history label: `what` and what it did ("Box select: 94 vertices" for a
/// replacing one, "+40 (134)" or "−12 (122)" for one that adds or removes).
std::string selection_label(const std::string& what, ui::SelectionOp op, int before, int after);

class EditorApp {
 public:
  /// Side panels' widths (window points), and the smallest window that leaves the 3D view
  /// ~400 points between them (run_editor sets it as the window's size limit).
  static constexpr float kLeftPanelWidth = 306.0f, kRightPanelWidth = 316.0f, kStatusBarHeight = 26.0f;
  static constexpr int kMinWindowWidth = 1024, kMinWindowHeight = 640;

  /// \throw GLError if the renderer cannot be created.
  EditorApp(GLFWwindow* window, const GlFunctions& gl, EditorOptions options);
  ~EditorApp();
  EditorApp(const EditorApp&) = delete;
  EditorApp& operator=(const EditorApp&) = delete;

  void update();
  void render();
  /// The user asked to close the window (title bar, Ctrl+Q): prompts when there are unsaved
  /// changes. The loop ends when quit_confirmed().
  void request_quit();
  /// SIGTERM, SIGINT or SIGHUP: quits without asking, unsaved work kept in the recovery files.
  void quit_on_signal(const char* signal_name);
  void clear_autosave();
  /// The pose on screen is not the rest pose (a save writes it beside the session).
  [[nodiscard]] bool shows_a_pose() const;
  /// The existing files other than the open document's own that save_to(path) would replace.
  [[nodiscard]] std::vector<std::filesystem::path> files_replaced_by_saving(const std::filesystem::path& path) const;
  /// What a file that saving to `saving_to` would replace is to another session beside it ("the
  /// saved pose of a.session.json": a.json and a.session.json write the same a.pose), else empty.
  [[nodiscard]] static std::string role_in_neighbour_session(const std::filesystem::path& file,
                                                             const std::filesystem::path& saving_to);
  /// What `path` is to the open document ("the open session's rest mesh"…) when it is one of
  /// its files (session, rest mesh, pose), else empty: an export or screenshot there would
  /// break the session, so the dialog refuses it (as the command line refuses its inputs).
  [[nodiscard]] std::string own_file_role(const std::filesystem::path& path) const;
  /// Why the file dialog in `mode` will not write `path` (empty: it may).
  [[nodiscard]] std::string refusal_to_write(int mode, const std::filesystem::path& path) const;
  [[nodiscard]] bool quit_confirmed() const { return quit_confirmed_; }
  /// Calls `visit` with each piece of text the UI may draw that comes from the user's files
  /// or typing (names, paths, messages): what the font atlas must cover (UiFont).
  void for_each_shown_text(const std::function<void(std::string_view)>& visit) const;
  /// Paths dropped on the window (GLFW drop callback): the first one is opened.
  void drop_files(const std::vector<std::filesystem::path>& paths);
  /// How often the loop should draw when there is no input: `interactive` while something the
  /// user watches changes (solver frames, a drag, a modal transform) — poll, up to 60 fps;
  /// `background` while only a progress display moves (a file loading, a factorization) —
  /// ~10 fps, so the loader or the factorizer, not llvmpipe, gets the cores; else `idle`.
  enum class FramePace { idle, background, interactive };
  [[nodiscard]] FramePace frame_pace() const;
  /// How long an idle editor may wait for input before its next frame: until something it
  /// shows or does on a timer is due (a notice fading, an autosave), at most 2 s.
  [[nodiscard]] double idle_wait_seconds() const;
  /// Width over height of the 3D view between the side panels, for framing.
  [[nodiscard]] double visible_view_aspect() const;
  /// A session's camera, unless it would show nothing of the mesh (then kept framed, warned).
  void apply_file_camera(const SessionCamera& saved);
  void report_autosave_failure(const std::string& why);
  std::string last_autosave_failure_;  ///< the last one reported (each cause is said once)
  /// A file is being read (or its result waits for the GPU upload of the next frame).
  [[nodiscard]] bool loading() const { return opener_.busy() || pending_install_.has_value(); }
  /// Unsaved changes: the session content (groups, transforms, settings, rest mesh) differs
  /// from the file's, or an edit since the save left equal groups with another pose on screen
  /// (a move and its exact inverse can settle in another of ARAP's minima). Selection and
  /// camera changes are undoable but not "unsaved work".
  [[nodiscard]] bool modified() const;

 private:
  /// An error box to show, with what it may offer beside OK.
  struct ErrorBox {
    std::string message;
    /// A session refused for its changed mesh (same vertex count): "Take the mesh as it is"
    /// opens it again relinked.
    std::optional<std::filesystem::path> relink_session;
    /// A session whose mesh is gone or not the one it was made for: "Locate the mesh..." picks
    /// the file to open it with (mesh_to_locate, where it was or was last looked for, gives the
    /// dialog's first folder and name).
    std::optional<std::filesystem::path> locate_session;
    std::filesystem::path mesh_to_locate;
  };
  // ---- documents (editor_app.cpp) ----
  void open_startup();
  // asks about unsaved changes first
  void open_path(const std::filesystem::path& path, MeshChange mesh_change = MeshChange::refuse);
  /// Starts the background read of `path` (an unsaved document's question already answered).
  /// `located_mesh`: the mesh the user picked for a session whose own is gone or changed.
  void open_now(const std::filesystem::path& path, MeshChange mesh_change = MeshChange::refuse,
                const std::filesystem::path& located_mesh = {});
  /// The file dialog that picks the mesh of `box`'s session.
  void locate_mesh_of(const ErrorBox& box);
  void open_demo();
  void start_open(OpenRequest request);
  void poll_open();  // each frame: takes a finished read, installs it one frame later
  void finish_open(OpenOutcome outcome);
  void cancel_open();
  void install_document(ui::EditorDocument doc, const std::string& label);
  void after_open(const std::optional<std::filesystem::path>& recovery_reference);
  void save(bool save_as);
  void save_to(const std::filesystem::path& path);
  void export_mesh(const std::filesystem::path& path);
  void take_screenshot(const std::filesystem::path& path);
  void restore_recovery();  // reads the recovery session in the background
  void finish_restore(OpenedFile& file);
  void discard_recovery();
  [[nodiscard]] std::string document_title() const;  // the name, then " *" while modified
  [[nodiscard]] std::string document_name() const;   // for sentences ("Save the changes to …?")
  [[nodiscard]] std::string derived_stem() const;    // a subdivided mesh's file stem ("arm-subdivided1"), else "untitled"
  [[nodiscard]] std::string recovery_key() const;
  [[nodiscard]] std::filesystem::path state_dir() const;

  // ---- edits and history ----
  void commit(const std::string& label);
  void touch();  // the working document changed (mid-drag): re-post to the solver
  void undo();
  void redo();
  void jump_to_history(std::size_t index);
  void make_group(HandleRole role);
  /// The selected vertices into (or out of) the active group, as Blender's Assign / Remove of
  /// a vertex group: its name, role, colour and transform stay.
  void add_selection_to_active_group();
  /// Whether the groups may be edited now: a G/R transform is cancelled first, a drag refuses
  /// (said in the status bar, naming `what`).
  bool groups_may_change(const char* what);
  void remove_selection_from_active_group();
  // The world's up axis (a view setting, saved with the session's camera): the view is reframed
  // from the default angles about the new axis.
  void set_up_axis(UpAxis up);
  // A .sel (with its .def) or .dmat file's groups replace the document's (one undo step).
  void import_selection(const std::filesystem::path& path);
  // `counted`: the history label says how the selection changed (a box, not a click).
  void select_vertices(ui::SelectionOp op, const std::vector<int>& vertices, const std::string& label,
                       bool counted = false);
  [[nodiscard]] ui::SelectionOp op_from_modifiers(ui::SelectionOp plain) const;

  // ---- solver ----
  void sync_solver();
  void take_solver_frames();
  void reset_pose();
  void apply_rest_pose();
  /// The solve stopped at the iteration cap: another run of up to the cap from the pose shown.
  void solve_on();
  void show_rest_positions();

  // ---- colour view: distortion (worker thread), painted rigidity and r-ring radius ----
  void update_color_view();
  void start_paint_stroke(const Eigen::Vector2d& at);
  void paint_dabs(const Eigen::Vector2d& to, bool first);
  void finish_paint_stroke();
  void reset_rigidity();
  void reset_ring_radius();
  void estimate_ring_radius();       // starts the estimate on its own thread
  void take_ring_radius_estimate();  // applies a finished estimate (each frame)
  [[nodiscard]] bool rigidity_shown() const;
  [[nodiscard]] std::string stiffness_legend() const;
  [[nodiscard]] bool ring_radius_shown() const;
  [[nodiscard]] bool painting_tool() const { return tool_ == Tool::paint || tool_ == Tool::ring; }
  [[nodiscard]] ui::BrushFootprint& paint_footprint();

  // ---- viewport (editor_viewport.cpp) ----
  void handle_viewport_input();
  void handle_shortcuts();
  void update_hover();
  void start_modal(ui::ModalKind kind);
  void finish_modal(bool confirm);
  // Puts the dragged group back where the gizmo drag found it and ends the drag (Esc, right click).
  void cancel_gizmo_drag();
  // The solver's state for the HUD and the Solver panel.
  [[nodiscard]] std::string solver_status_text(const LiveStats& stats) const;
  void draw_overlays();
  void draw_gizmo(const ui::GizmoLayout& layout);
  void draw_ghost_outline();
  void frame_view(bool selection_only);
  void refresh_markers();
  void ensure_bvh();  // big meshes: starts a background build, picking finds nothing until then
  void take_bvh();    // each frame: installs a finished background build
  void start_bvh_build(std::shared_ptr<const Mesh> mesh);
  void sync_simplified_surface();  // each frame: (re)builds and installs the drag-time triangle list
  [[nodiscard]] bool interacting() const;  // a drag of the camera or of a handle is in progress
  // This frame asks for the simplified surface (the renderer falls back to the full list until it has one).
  [[nodiscard]] bool wants_simplified_surface() const { return simplify_while_dragging_ && interacting(); }
  bool picking_pending();  // the BVH is still being built (says so in the status bar)
  [[nodiscard]] ui::ScreenView screen_view() const;
  [[nodiscard]] std::optional<ui::GizmoLayout> gizmo_layout() const;
  [[nodiscard]] int gizmo_group() const;  // active movable visible group, or −1
  [[nodiscard]] Eigen::Vector2d mouse() const;
  /// Over recent busy frames; 0 when the loop idles (waiting for input).
  [[nodiscard]] double frames_per_second() const;

 public:
  /// Where the last frame's time went (run_editor measures it around each phase), for the
  /// debug status and the HUD: milliseconds.
  void note_frame_phases(double update_ms, double scene_ms, double imgui_ms, double swap_ms);

 private:

  // ---- opening progress (editor_loading.cpp) ----
  void draw_loading_modal();
  void draw_factorizing_strip();
  void add_open_status(nlohmann::json& j) const;

  // ---- panels (editor_panels.cpp) ----
  void draw_menu_bar();
  void draw_left_panel();
  void draw_right_panel();
  void draw_status_bar();
  void draw_groups_section();
  void draw_rigidity_section();
  void draw_ring_radius_section();
  void draw_transform_section();
  void draw_solver_section();
  void draw_view_section();
  void draw_drag_detail_controls();
  [[nodiscard]] std::array<int, 4> scene_visible_region() const;  // see SceneStyle::visible_region
  void draw_history_section();
  void draw_file_dialog();
  void draw_modals();
  void open_file_dialog(int mode);
  void note_widget(const std::string& name);
  void write_debug_status();
  void report_error(const std::string& message);
  void report_error(ErrorBox box);
  /// Queues a recovery write of the document as it is now (session, pose, mesh copy if needed).
  /// \throw as Autosaver::write.
  void queue_recovery_write(std::chrono::steady_clock::time_point now);
  /// queue_recovery_write for the periodic autosave: a failure is reported and the files cleared.
  void write_autosave(std::chrono::steady_clock::time_point now);

  // Window and GL
  GLFWwindow* window_;
  std::string window_title_;  // the document title last given to the window
  const GlFunctions& gl_;
  EditorOptions options_;
  std::unique_ptr<SceneRenderer> scene_;
  SceneStyle scene_style_;
  int window_w_ = 1, window_h_ = 1, framebuffer_w_ = 1, framebuffer_h_ = 1;

  // Document
  ui::EditorDocument doc_;
  std::optional<ui::UndoStack<ui::EditorDocument>> history_;
  std::optional<std::filesystem::path> document_path_;  ///< the session file, when there is one
  std::shared_ptr<const Mesh> mesh_on_disk_;             ///< the rest mesh as stored in mesh_file_
  std::filesystem::path mesh_file_;
  /// A mesh made in memory from a file (opened with --subdivide): where it came from and how,
  /// so its name and recovery file are its own, not the demo's. Empty path otherwise.
  std::filesystem::path derived_from_;
  std::optional<std::filesystem::path> overwrite_asked_;  ///< the save dialog asked to replace this file
  std::string overwrite_names_;  ///< the files that save would replace, as the question names them
  std::string dialog_refusal_;   ///< why the file dialog refused the name chosen (shown under it)
  bool refocus_file_name_ = false;  ///< the name field takes the keys again (Enter answers the question)
  int derived_subdivisions_ = 0;
  Session saved_session_;                    ///< content as last opened or saved
  std::shared_ptr<const Mesh> saved_rest_;
  /// The pose the file on disk stands for: the pose a save wrote (`saved_pose_written_`), else
  /// the one it was opened with when saved converged, else the solve's first answer to it (null
  /// until known). Whether the pose on screen differs is compared once per pose_version_ (a
  /// 700k-vertex pose is 16 MB).
  std::shared_ptr<const Eigen::MatrixX3d> saved_pose_;
  bool saved_pose_written_ = false;
  // Solve on ran past the iteration cap the file stops at: reopening would not show this pose.
  bool solved_past_file_ = false;
  mutable std::uint64_t saved_pose_compared_version_ = ~0ull;
  mutable bool pose_differs_from_saved_ = false;
  /// Targets were posted away from the file's before its answer was known (a move and its exact
  /// inverse during the first solve): the pose on screen no longer comes from the file's, so
  /// it is no reference, and the document reads as modified until a save or an undo back.
  bool answer_left_file_ = false;
  Eigen::MatrixX3d file_targets_;  ///< the targets posted while at the file's own entry
  [[nodiscard]] bool content_modified() const;  ///< groups, settings or rest mesh other than the file's
  [[nodiscard]] bool pose_differs_from_saved() const;
  void set_saved_pose(std::shared_ptr<const Eigen::MatrixX3d> pose, bool written);
  void take_reference_pose();
  bool is_demo_ = false;
  std::uint64_t doc_version_ = 0, synced_version_ = ~0ull;
  std::uint64_t change_count_ = 0;
  std::optional<ui::Autosaver> autosaver_;
  std::optional<ui::RecoveryCandidate> recovery_offer_;
  /// A crash's recovery files were found for this document and neither restored nor discarded
  /// yet (offered, being restored, or a restore cancelled or failed): nothing writes or removes them.
  bool recovery_unresolved_ = false;
  // What the last open or import warned about (unknown session fields, a normalised quaternion,
  // an empty imported group): listed from the status bar until the next open.
  std::vector<std::string> warnings_;
  bool pending_warnings_ = false;  ///< the warnings list was asked for

  // Opening (background read, then install on the UI thread)
  BackgroundOpen opener_;
  std::optional<OpenOutcome> pending_install_;  ///< read; installed next frame (after "uploading")
  bool startup_open_ = false;  ///< the command line's file: the demo opens if it fails
  std::optional<ui::RecoveryCandidate> restoring_;  ///< the recovery being read
  struct OpenRecord {           ///< the last open, for the debug status and the README numbers
    std::string name;
    std::uintmax_t bytes = 0;
    int vertices = 0;
    OpenTimings timings;
    double read_total = 0.0;   ///< start → result handed to the UI thread
    double install = 0.0;      ///< UI thread: document, history, GPU upload, camera
    double upload = 0.0;       ///< of which SceneRenderer::set_mesh
    double first_frame = 0.0;  ///< start → the first frame showing the mesh swapped
    double first_frame_scene_ms = 0.0;  ///< that frame's scene draw
    double picking = 0.0;      ///< the BVH build (background, beside the upload)
    double picking_ready = 0.0;  ///< start → the BVH installed (clicks pick)
    bool waiting_first_frame = false;
  };
  OpenRecord last_open_;
  double install_upload_seconds_ = 0.0;  ///< the last install_document's set_mesh
  std::chrono::steady_clock::time_point open_started_{};

  // Solver
  std::unique_ptr<LiveSession> live_;
  LiveFrame frame_;
  std::shared_ptr<const Mesh> posted_mesh_;
  std::vector<int> posted_indices_;
  Eigen::MatrixX3d posted_targets_;
  Session posted_settings_;  ///< only the solver fields are compared
  std::uint64_t generation_ = 0, accept_from_generation_ = ~0ull;
  /// The generation whose solve starts from a pose put back (opened, restored, undone): while
  /// its solve has gone one iteration at most, that pose stays as shown (take_solver_frames).
  std::uint64_t put_back_generation_ = 0;
  Eigen::MatrixX3d positions_;  ///< the displayed pose, #V×3
  std::shared_ptr<const Mesh> renderer_mesh_;
  ui::EnergyHistory energy_history_;
  double last_energy_ = 0.0;
  int last_iteration_ = 0;
  std::uint64_t pose_version_ = 0;  ///< bumped whenever positions_ changes
  // Undo's poses (EditorDocument::pose): one snapshot per pose, shared by the entries left with
  // it; the pose an undo or redo brought back, for the next post to the solver.
  std::shared_ptr<const Eigen::MatrixX3d> pose_snapshot_;
  std::uint64_t pose_snapshot_version_ = 0;
  /// A pose put back (opened, restored, undone) for the next post to the solver, with what is
  /// known of its solve.
  struct PutBackPose {
    std::shared_ptr<const Eigen::MatrixX3d> positions;
    StartPoseSolve solve;
  };
  PutBackPose start_pose_;
  /// positions_ is the solve's converged answer to generation converged_generation_ while
  /// pose_version_ is still converged_pose_version_ (every other change of the pose bumps it).
  std::uint64_t converged_pose_version_ = ~0ull, converged_generation_ = 0;
  double converged_energy_ = 0.0;
  /// The pose on screen is the converged answer to the document as it is (groups and settings).
  [[nodiscard]] bool shows_converged_answer() const;
  void claim_put_back(const StartPoseSolve& solve);  ///< right after posting a put-back pose
  /// positions_, as they are now, is the converged answer to `generation`.
  void note_converged_pose(std::uint64_t generation, double energy);
  /// A history entry's kept pose with its claim, to put back.
  static PutBackPose kept_pose_of(const ui::EditorDocument& entry);
  /// start_pose_ holds another pose than the one on screen (same targets or not).
  [[nodiscard]] bool puts_back_another_pose() const;
  std::size_t history_scrolled_to_ = 0, history_scrolled_size_ = 0;  // the history list's scroll
  std::uint64_t history_version_ = 0;  ///< doc_version_ when doc_ last equalled the history's current entry
  void mark_changed();  // touch() without keeping the pose (commits and undo keep it themselves)
  void return_to_current_entry();
  std::shared_ptr<const Eigen::MatrixX3d> pose_snapshot();
  void keep_pose_in_history();
  PutBackPose take_start_pose();

  // Colour view
  enum class ColorView { none, distortion, stiffness, ring_radius };
  /// The field the viewport colours by: the chosen one, or the active brush's.
  [[nodiscard]] ColorView shown_color_view() const;
  static constexpr int kColorViews = 4;
  static constexpr const char* kColorViewNames[kColorViews] = {"None", "Distortion", "Rigidity", "Ring radius"};
  ColorView color_view_ = ColorView::none;
  ui::DistortionWorker distortion_;
  std::shared_ptr<const Mesh> distortion_mesh_;
  SolverSettings distortion_settings_;
  std::uint64_t distortion_key_ = 0, distortion_posted_pose_ = ~0ull;
  std::chrono::steady_clock::time_point distortion_posted_at_{};
  double distortion_high_ = 0.0, distortion_max_ = 0.0;
  int ring_radius_colour_top_ = 2;  ///< the ring-radius view's top of scale (r = 1 at the bottom)
  std::string solver_input_error_;  ///< why the document's groups could not be posted, or empty
  bool distortion_valid_ = false;
  bool scalar_uploaded_ = false;       ///< the renderer holds the field for the mode below
  ColorView scalar_mode_ = ColorView::none;
  std::shared_ptr<const Mesh> scalar_mesh_;
  bool stiffness_dirty_ = true;  ///< the painted field (rigidity or r) needs a re-upload

  // Painted rigidity and r-ring radius (a stroke works on its own copy: one re-factorization
  // at its end)
  ui::StiffnessBrush stiffness_brush_;
  std::vector<double> paint_stiffness_;
  ui::RingRadiusBrush ring_brush_;
  std::vector<double> paint_ring_;   ///< the r stroke's real-valued working copy
  bool stroke_paints_ring_ = false;  ///< the kind of the stroke in progress
  float ring_estimate_fraction_ = 0.05f;  ///< "Estimate r": target = this × bounding-box diagonal
  // "Estimate r" off the UI thread (seconds on millions of vertices); the user waits for it, as
  // for picking. A result for a mesh that is no longer open is dropped.
  BackgroundMeshTask<RingRadiusEstimate> ring_estimator_{"the ring-radius estimate", 3};
  Eigen::Vector2d last_dab_ = Eigen::Vector2d::Zero();
  int paint_changed_ = 0;

  // Picking
  BackgroundMeshTask<ui::TriangleBvh> bvh_builder_;
  // Level of detail while dragging: llvmpipe's cost is per triangle, so a big mesh is drawn
  // through a simplified triangle list over the same vertices during a drag (see
  // sync_simplified_surface). `simplified_for_` is the mesh whose list the renderer has or is
  // being built; 0 faces: the mesh is small enough, or the option is off.
  BackgroundMeshTask<Eigen::MatrixX3i> simplifier_;
  std::shared_ptr<const Mesh> simplified_for_;
  int simplified_target_for_ = 0;
  bool simplify_while_dragging_ = true;
  int drag_triangle_budget_ = 20000;
  int drag_triangle_budget_edit_ = 20000;  // the slider's value until it is let go
  ui::TriangleBvh bvh_;
  std::shared_ptr<const Mesh> bvh_mesh_;
  bool bvh_stale_ = true;
  std::unique_ptr<ui::VertexVisibility> visibility_;
  int hover_vertex_ = -1;
  Eigen::Vector3d hover_point_ = Eigen::Vector3d::Zero();
  bool hover_hit_ = false;
  Eigen::Vector2d hover_mouse_ = Eigen::Vector2d::Constant(-1e9);
  std::uint64_t bvh_version_ = 0, hover_bvh_version_ = ~0ull;

  // Camera and view
  OrbitCamera camera_;
  bool show_ghost_ = false;
  ui::Silhouette ghost_;
  std::shared_ptr<const Mesh> ghost_mesh_;
  bool show_hud_ = true;
  bool show_left_ = true, show_right_ = true;

  // Interaction
  enum class Tool { select, brush, paint, ring };
  enum class Drag { none, orbit, pan, gizmo, box, brush, paint, click };
  Tool tool_ = Tool::select;
  bool box_armed_ = false;
  Drag drag_ = Drag::none;
  int drag_button_ = 0;
  bool drag_moved_ = false;
  ui::Selection stroke_start_;
  Eigen::Vector2d press_ = Eigen::Vector2d::Zero(), last_mouse_ = Eigen::Vector2d::Zero();
  bool press_shift_ = false, press_ctrl_ = false;
  std::optional<ui::GizmoDrag> gizmo_drag_;
  ui::GizmoDelta gizmo_delta_;  ///< the drag's transform so far, for the HUD's readout
  [[nodiscard]] std::string gizmo_drag_text() const;
  HandleGroup drag_start_group_;
  int drag_group_ = -1;
  std::optional<ui::ModalTransform> modal_;
  HandleGroup modal_start_group_;
  int modal_group_ = -1;
  /// session_constraints' refusal of `group`'s transform (a vertex a million mesh sizes away),
  /// or empty: typed values and confirmed grabs it names are refused, not kept as an edit that
  /// every solve then rejects. The rest's box is cached for the drags of a number field.
  std::string far_target_of(const HandleGroup& group);
  std::weak_ptr<const Mesh> far_check_rest_;  // weak: a closed mesh is not kept for its box
  BoundingBox far_check_box_;
  bool transform_field_changed_ = false;  ///< the active Transform field changed a value it kept
  /// The group's transform when the active Transform field was activated: a refused value
  /// goes back there, since ImGui applies a typed number at each keystroke ("1e9" passes "1").
  struct GroupTransform {
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  };
  GroupTransform transform_field_start_;
  std::string modal_text_;
  ui::GizmoMode gizmo_mode_ = ui::GizmoMode::translate;
  ui::GizmoSpace gizmo_space_ = ui::GizmoSpace::world;
  ui::GizmoPart hovered_part_ = ui::GizmoPart::none;
  ui::GizmoStyle gizmo_style_;
  ui::SnapSettings snap_;
  bool snap_step_typed_ = false;  // the Grid step field was set: it no longer follows the ground grid
  /// Unless the user typed one: the grid step is the ground grid's spacing under the mesh (open,
  /// a file's camera or View > Z up changing the ground plane).
  void follow_ground_grid();
  double brush_radius_ = 24.0;
  bool visible_only_ = true;
  ui::SelectionOp brush_op_ = ui::SelectionOp::add;
  bool brush_changed_ = false;
  Eigen::Vector2d brush_from_ = Eigen::Vector2d::Zero();  ///< where the brush stroke's last query ended
  bool markers_dirty_ = true;

  // Panels and dialogs
  enum DialogMode {
    kDialogNone = 0,
    kDialogOpen,
    kDialogImportSelection,
    kDialogSaveSession,
    kDialogExport,
    kDialogScreenshot,
    kDialogLocateMesh
  };
  int dialog_mode_ = kDialogNone;
  bool dialog_just_opened_ = false;
  ui::FileBrowser browser_;
  ui::RecentFiles recent_;
  /// The session the Locate-the-mesh dialog picks a mesh for.
  std::filesystem::path locate_session_;
  bool recent_list_open_ = false;  ///< the file dialog's Recent files list is down (debug status)
  std::deque<ErrorBox> errors_;
  // The frame the shown error appeared in: Enter and Esc dismiss it only when pressed later (the
  // Enter that confirmed a failing Save as would otherwise close its error in the same frame).
  int error_shown_frame_ = -1;
  enum class Pending { none, quit, open };
  Pending pending_ = Pending::none;
  std::filesystem::path pending_path_;
  MeshChange pending_mesh_change_ = MeshChange::refuse;
  /// The open document's session was relinked on opening: modified until saved, since the
  /// file on disk still names the old fingerprint.
  bool relinked_unsaved_ = false;
  std::vector<std::string> relink_notes_;  ///< in warnings_ until the save that makes them moot
  bool quit_confirmed_ = false;
  bool save_then_continue_ = false;  ///< a save from the unsaved-changes prompt, then continue
  std::vector<std::string> unread_fields_;  ///< fields of the open session's file this build did not read
  bool asking_unread_fields_ = false;  ///< Ctrl+S waits for a yes: the file has fields a save drops
  bool unread_fields_accepted_ = false;  ///< that yes, for the save it allows
  std::string rename_buffer_;
  std::string rename_source_;  ///< the group name rename_buffer_ was filled from
  int renaming_group_ = -1;
  std::optional<std::filesystem::path> screenshot_request_;
  bool pending_help_ = false;
  /// What the status bar says for a few seconds: outcomes and advice that need no dismissing.
  void show_notice(std::string text) {
    notice_ = std::move(text);
    notice_time_ = std::chrono::steady_clock::now();
  }
  std::string notice_;
  std::chrono::steady_clock::time_point notice_time_{};

  // Timing and status
  std::array<float, 120> frame_ms_{};
  /// Per interval of frame_ms_: the frame before it spent most of it working (drawing, not
  /// waiting for input), so a long one is a slow frame, not an idle wait.
  std::array<bool, 120> frame_busy_{};
  std::array<std::array<float, 4>, 120> phase_ms_{};  ///< update, scene, imgui, swap per frame
  std::size_t phase_index_ = 0;
  std::size_t frame_index_ = 0;
  std::chrono::steady_clock::time_point last_frame_time_{};
  std::uint64_t frames_ = 0;
  std::map<std::string, std::array<float, 4>> widgets_;
  std::string open_modal_;  ///< name of the modal shown this frame (debug status)
  std::chrono::steady_clock::time_point last_status_write_{};
  double status_write_ms_ = 0.0;  ///< the last debug-status write (its probe scans the mesh)
  std::array<double, 13> probe_key_{};  ///< pose and BVH versions, camera, window of the cached probe
  std::shared_ptr<const Mesh> probe_mesh_;
  int probe_vertex_ = -1;
  std::uint64_t saves_ = 0;
};

}  // namespace arapedit::editor
