#pragma once
// BackgroundOpen: opens a mesh or session file on its own thread, so the editor keeps drawing
// (and answers Esc and the close button) while a 261 MB, 2.7M-vertex file loads. The job does
// everything that needs no GL context: read_mesh / open_session_with_mesh, --subdivide and the
// document (its fingerprint hashes the mesh). The UI thread polls progress() each frame and
// take()s the result to install it (GL uploads stay on the UI thread; the picking BVH is built
// by a BackgroundMeshTask meanwhile).
//
// One job runs at a time: start() supersedes a running job and cancel() drops it; the readers
// cannot be interrupted mid-file, so a dropped job finishes its current phase on its thread,
// skips the others and its result is never delivered. The destructor asks every job to stop
// and joins it (at most the rest of one phase).
//
// Errors: a failed job delivers OpenOutcome::error (the exception's what(): the IOError /
// InvalidInputError message naming the file and line); nothing is thrown to the UI thread.
// Thread-safety: every member function on one (the UI) thread; the job runs on its own thread.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "session/session.h"
#include "ui/editor_document.h"

namespace arapedit::editor {

/// What to open. A ".json" path is a session (its mesh is read from the session's mesh_path);
/// any other path is a mesh file, midpoint-subdivided `subdivide` times. `demo` opens the
/// cactus demo instead: `path` (the demo session in the assets folder) when it exists, else
/// the procedural cactus.
struct OpenRequest {
  std::filesystem::path path;
  int subdivide = 0;
  bool demo = false;
  /// A recovery session (restoring autosaved work): when its fingerprint is `reuse_fingerprint`,
  /// `reuse_mesh` (the open document's rest mesh) is used and no mesh is read (the file the
  /// recovery names need not be there any more).
  bool recovery = false;
  std::shared_ptr<const Mesh> reuse_mesh;
  MeshFingerprint reuse_fingerprint;
  /// A session whose mesh changed since the save (same vertex count): take_as_is relinks it.
  MeshChange mesh_change = MeshChange::refuse;
  /// The mesh the user located for the session, read in place of the one it names
  /// (open_session_with_mesh_at); empty for the session's own.
  std::filesystem::path located_mesh;
};

/// True for the paths opened as sessions (".json", any case).
[[nodiscard]] bool is_session_path(const std::filesystem::path& path);

/// Where a job is. Phases run in this order; some are skipped (subdividing without
/// --subdivide).
enum class OpenPhase { reading, subdividing, fingerprinting, finished };
[[nodiscard]] const char* phase_name(OpenPhase phase);

/// Wall-clock seconds of each phase of a finished job.
struct OpenTimings {
  double read = 0.0;         ///< read_mesh / open_session_with_mesh (parse + fingerprint check)
  double subdivide = 0.0;    ///< all --subdivide steps
  double fingerprint = 0.0;  ///< the document for the mesh (fingerprint hash)
};

/// A file read and prepared for the editor: everything open_now needs, no GL work done yet.
struct OpenedFile {
  ui::EditorDocument doc;               ///< rest mesh, session (groups, settings), selection
  std::optional<SessionCamera> camera;  ///< a session's saved view
  std::vector<std::string> warnings;    ///< of the session and the mesh reader
  std::filesystem::path mesh_file;      ///< absolute path of the mesh on disk (empty for a demo)
  std::optional<std::filesystem::path> session_file;  ///< absolute, when a session was opened
  /// The pose the session was saved with (#V×3): the live solve starts from it, as it looked.
  std::shared_ptr<const Eigen::MatrixX3d> pose;
  OpenTimings timings;
  bool relinked = false;  ///< opened with another mesh file than the session names (or its changed mesh taken as it is)
  std::vector<std::string> relink_notes;  ///< what that relink did (LoadedSession::relink_notes)
};

/// A finished job: `file` set on success, `error` set (non-empty) on failure.
struct OpenOutcome {
  OpenRequest request;
  std::optional<OpenedFile> file;
  std::string error;
  bool relinkable = false;  ///< the error is a session's changed mesh that take_as_is would open
  /// The error is a session's mesh gone or not the one it was made for: locating it may open it.
  bool mesh_locatable = false;
  /// Where the dialog that locates the mesh starts: the file last picked for it, else the one
  /// the session names when it is gone (empty otherwise).
  std::filesystem::path mesh_to_locate;
  double seconds = 0.0;  ///< since start()
};

/// The running job, for the overlay and the debug status.
struct OpenProgress {
  bool busy = false;
  OpenRequest request;
  std::uintmax_t file_bytes = 0;  ///< size of the file named by the request (0 if unknown)
  OpenPhase phase = OpenPhase::reading;
  int step = 0, steps = 0;  ///< subdividing: the step (1-based) of `steps`
  int vertices = 0;         ///< of the mesh read so far (0 while reading)
  double elapsed_seconds = 0.0;
};

/// The job itself, without a thread: reads and prepares `request`. `should_stop` is asked
/// between phases (return true to give up: the function then returns nullopt); `on_phase`
/// is told each phase as it begins. \throw IOError, InvalidInputError from the readers.
struct OpenCallbacks {
  virtual ~OpenCallbacks() = default;
  [[nodiscard]] virtual bool should_stop() const { return false; }
  virtual void on_phase(OpenPhase /*phase*/, int /*step*/, int /*steps*/, int /*vertices*/) {}
};
std::optional<OpenedFile> read_for_editor(const OpenRequest& request, OpenCallbacks& callbacks);

class BackgroundOpen {
 public:
  BackgroundOpen() = default;
  ~BackgroundOpen();
  BackgroundOpen(const BackgroundOpen&) = delete;
  BackgroundOpen& operator=(const BackgroundOpen&) = delete;

  /// Starts reading `request` on a new thread; a job still running is superseded.
  void start(OpenRequest request);
  /// Drops the running job (its result will not be delivered). No-op when idle.
  void cancel();
  /// True from start() until the job's outcome has been taken (or it was cancelled).
  [[nodiscard]] bool busy() const;
  [[nodiscard]] OpenProgress progress() const;
  /// The finished job's outcome, once; nullopt while it runs or when idle.
  std::optional<OpenOutcome> take();

 private:
  struct Job;
  void reap();  // joins superseded jobs that have finished

  std::shared_ptr<Job> current_;
  std::vector<std::shared_ptr<Job>> retired_;
};

}  // namespace arapedit::editor
