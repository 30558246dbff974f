#include "apps/editor/background_open.h"

#include <atomic>
#include <mutex>
#include <new>
#include <stop_token>
#include <thread>
#include <utility>

#include "geometry/file_names.h"
#include "geometry/mesh_io.h"
#include "geometry/procedural_shapes.h"
#include "live/thread_priority.h"

namespace arapedit::editor {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// The document for a session's mesh: the session (with its fingerprint, already checked
/// against the mesh by open_session_with_mesh) replaces make_document's, so the mesh is not
/// hashed a second time.
ui::EditorDocument session_document(std::shared_ptr<const Mesh> mesh, const Session& session) {
  ui::EditorDocument doc;
  doc.selection = ui::Selection(mesh->num_vertices());
  doc.rest = std::move(mesh);
  doc.session = session;
  return doc;
}

}  // namespace

bool is_session_path(const std::filesystem::path& path) {
  return lower_case_extension(path) == ".json";
}

const char* phase_name(OpenPhase phase) {
  switch (phase) {
    case OpenPhase::reading: return "reading";
    case OpenPhase::subdividing: return "subdividing";
    case OpenPhase::fingerprinting: return "fingerprinting";
    case OpenPhase::finished: return "finished";
  }
  return "?";
}

std::optional<OpenedFile> read_for_editor(const OpenRequest& request, OpenCallbacks& callbacks) {
  OpenedFile out;
  std::shared_ptr<const Mesh> mesh;
  auto start = Clock::now();
  callbacks.on_phase(OpenPhase::reading, 0, 0, 0);
  std::error_code ec;
  if (request.demo && !(!request.path.empty() && std::filesystem::exists(request.path, ec))) {
    mesh = std::make_shared<const Mesh>(make_cactus(1));
    out.timings.read = seconds_since(start);
    out.doc = ui::make_document(mesh, "cactus.mesh.obj");
  } else if (request.recovery) {
    // The recovery session usually belongs to the open mesh: reuse it rather than re-read it,
    // wherever the mesh file is now (moved since the crash and located, the session still names
    // the old place).
    std::vector<std::string> warnings;
    Session session = read_session(request.path, &warnings);
    std::optional<Eigen::MatrixX3d> pose;
    if (request.reuse_mesh && session.fingerprint == request.reuse_fingerprint) {
      mesh = request.reuse_mesh;
      pose = read_session_pose(request.path, session, mesh->V, warnings);
    } else {
      LoadedSession loaded = open_session_with_mesh(request.path);
      mesh = std::make_shared<const Mesh>(std::move(loaded.mesh));
      session = std::move(loaded.session);
      warnings = std::move(loaded.warnings);
      pose = std::move(loaded.pose);
    }
    if (pose) out.pose = std::make_shared<const Eigen::MatrixX3d>(std::move(*pose));
    out.timings.read = seconds_since(start);
    out.warnings = std::move(warnings);
    out.mesh_file = session.mesh_path;
    out.camera = session.camera;
    out.doc = session_document(mesh, session);
  } else if (request.demo || is_session_path(request.path)) {
    LoadedSession loaded = request.located_mesh.empty() ? open_session_with_mesh(request.path, request.mesh_change)
                                                        : open_session_with_mesh_at(request.path, request.located_mesh);
    out.timings.read = seconds_since(start);
    out.relinked = loaded.relinked;
    out.relink_notes = std::move(loaded.relink_notes);
    mesh = std::make_shared<const Mesh>(std::move(loaded.mesh));
    if (!request.demo) {
      // The demo is a template: its warnings, mesh and session paths are not the user's.
      out.warnings = std::move(loaded.warnings);
      out.mesh_file = loaded.session.mesh_path;
      out.session_file = std::filesystem::absolute(request.path);
      if (loaded.pose) out.pose = std::make_shared<const Eigen::MatrixX3d>(std::move(*loaded.pose));
    }
    out.camera = loaded.session.camera;
    out.doc = session_document(mesh, loaded.session);
    // The demo starts like any new document (the asset keeps the paper's iterations for the CLI).
    if (request.demo) out.doc.session.anderson_history = ui::kNewDocumentAndersonHistory;
  } else {
    MeshReadReport report;
    Mesh m = read_mesh(request.path, &report);
    out.timings.read = seconds_since(start);
    out.warnings = std::move(report.warnings);
    start = Clock::now();
    for (int i = 0; i < request.subdivide; ++i) {
      if (callbacks.should_stop()) return std::nullopt;
      callbacks.on_phase(OpenPhase::subdividing, i + 1, request.subdivide, m.num_vertices());
      m = subdivide_midpoint(m);
    }
    out.timings.subdivide = seconds_since(start);
    if (callbacks.should_stop()) return std::nullopt;
    callbacks.on_phase(OpenPhase::fingerprinting, 0, 0, m.num_vertices());
    start = Clock::now();
    out.mesh_file = std::filesystem::absolute(request.path);
    mesh = std::make_shared<const Mesh>(std::move(m));
    out.doc = ui::make_document(mesh, out.mesh_file);
    out.timings.fingerprint = seconds_since(start);
  }
  if (callbacks.should_stop()) return std::nullopt;
  callbacks.on_phase(OpenPhase::finished, 0, 0, mesh->num_vertices());
  return out;
}

// ---------------------------------------------------------------------------------------------

struct BackgroundOpen::Job : OpenCallbacks {
  OpenRequest request;
  Clock::time_point started = Clock::now();
  std::uintmax_t file_bytes = 0;

  mutable std::mutex mutex;  // guards the fields below
  OpenPhase phase = OpenPhase::reading;
  int step = 0, steps = 0, vertices = 0;
  std::optional<OpenOutcome> outcome;  // set once, when the job ends (not when cancelled)

  std::atomic<bool> finished{false};
  std::stop_token token;
  std::jthread thread;  // last member: joined (after a stop request) before the rest goes

  [[nodiscard]] bool should_stop() const override { return token.stop_requested(); }
  void on_phase(OpenPhase p, int s, int n, int v) override {
    const std::lock_guard lock(mutex);
    phase = p;
    step = s;
    steps = n;
    vertices = v;
  }

  void run(std::stop_token stop) {
    token = std::move(stop);
    // Reading competes with the UI thread and llvmpipe's rasteriser for two cores: a frame that
    // waits is a stutter, a file that loads a little later is not.
    lower_this_thread_priority(3);
    OpenOutcome result;
    result.request = request;
    try {
      result.file = read_for_editor(request, *this);
    } catch (const std::bad_alloc&) {
      result.error = "out of memory (the file is " + std::to_string(file_bytes >> 20) + " MB)";
    } catch (const MeshMismatchError& e) {
      result.error = e.what();
      result.relinkable = e.relinkable() && !request.recovery && !request.demo && request.located_mesh.empty();
      result.mesh_locatable = !request.recovery && !request.demo;
    } catch (const MeshMissingError& e) {
      result.error = e.what();
      result.mesh_locatable = !request.recovery && !request.demo;
      result.mesh_to_locate = e.mesh_path();
    } catch (const std::exception& e) {
      result.error = *e.what() != '\0' ? e.what() : "unknown error";
      // The file picked for a session's mesh would not read: another pick may.
      result.mesh_locatable = !request.located_mesh.empty();
    } catch (...) {
      result.error = "unknown error";
    }
    // A retry of Locate starts where the last pick was, not back in the session's folder.
    if (!request.located_mesh.empty()) result.mesh_to_locate = std::filesystem::absolute(request.located_mesh);
    result.seconds = seconds_since(started);
    {
      const std::lock_guard lock(mutex);
      if (result.file || !result.error.empty()) outcome = std::move(result);
    }
    finished.store(true, std::memory_order_release);
  }
};

BackgroundOpen::~BackgroundOpen() {
  // Every jthread is asked to stop first, then each destructor joins: superseded jobs end at
  // their next phase boundary together rather than one after the other.
  if (current_) current_->thread.request_stop();
  for (auto& job : retired_) job->thread.request_stop();
  current_.reset();
  retired_.clear();
}

void BackgroundOpen::reap() {
  std::erase_if(retired_, [](const std::shared_ptr<Job>& job) {
    return job->finished.load(std::memory_order_acquire);  // the join in ~Job returns at once
  });
}

void BackgroundOpen::start(OpenRequest request) {
  cancel();
  auto job = std::make_shared<Job>();
  job->request = std::move(request);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(job->request.path, ec);
  job->file_bytes = ec ? 0 : bytes;
  Job* raw = job.get();  // the owner outlives the thread: ~Job joins it
  job->thread = std::jthread([raw](std::stop_token stop) { raw->run(std::move(stop)); });
  current_ = std::move(job);
}

void BackgroundOpen::cancel() {
  reap();
  if (!current_) return;
  current_->thread.request_stop();
  retired_.push_back(std::move(current_));
  current_.reset();
}

bool BackgroundOpen::busy() const { return current_ != nullptr; }

OpenProgress BackgroundOpen::progress() const {
  OpenProgress p;
  if (!current_) return p;
  const Job& job = *current_;
  p.busy = true;
  p.request = job.request;
  p.file_bytes = job.file_bytes;
  p.elapsed_seconds = seconds_since(job.started);
  const std::lock_guard lock(job.mutex);
  p.phase = job.phase;
  p.step = job.step;
  p.steps = job.steps;
  p.vertices = job.vertices;
  return p;
}

std::optional<OpenOutcome> BackgroundOpen::take() {
  reap();
  if (!current_ || !current_->finished.load(std::memory_order_acquire)) return std::nullopt;
  std::optional<OpenOutcome> outcome;
  {
    const std::lock_guard lock(current_->mutex);
    outcome = std::move(current_->outcome);
  }
  current_.reset();  // joins a thread that has already returned
  return outcome;
}

}  // namespace arapedit::editor
