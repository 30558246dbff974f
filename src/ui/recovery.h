#pragma once
// Crash-safe work: while a document has unsaved changes the editor writes it every few seconds
// to a recovery file (atomically: a crash mid-write leaves the previous recovery file). After a
// crash or kill -9 the file outlives the process; the next start on the same document finds it
// and offers to restore it. A save or a deliberate "discard" removes it.
//
// Layout: DIR/recovery-<name>-<hash>.session.json, plus DIR/recovery-<name>-<hash>.mesh.obj
// when the rest mesh exists only in memory (the built-in demo, or after "apply as rest pose"),
// and DIR/recovery-<name>-<hash>.pose when the pose on screen is not the rest pose. The mesh
// copy and the pose each have a second slot (.2.mesh.obj, .2.pose): a new one is written to the
// slot the session on disk does not name, then the session, then the stale slot is removed, so
// a write that fails part-way (a full disk) leaves the last session with the files it names.
// DIR is $XDG_STATE_HOME/arapedit, else $HOME/.local/state/arapedit. <hash> identifies the
// document (its session or mesh path, or "demo"), so two documents never share a file.
// Thread-safety: functions are reentrant; an Autosaver is used by one thread.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "geometry/mesh.h"
#include "live/latest_wins_worker.h"
#include "session/session.h"

namespace arapedit::ui {

/// $XDG_STATE_HOME/arapedit or $HOME/.local/state/arapedit; nullopt if neither is set.
std::optional<std::filesystem::path> default_state_directory();

struct RecoveryFiles {
  std::filesystem::path session;  ///< the recovery session JSON
  std::filesystem::path mesh;     ///< the rest mesh copy (used only when the mesh is not on disk)
  std::filesystem::path pose;     ///< the pose on screen (session_pose.h), when not the rest pose
  std::filesystem::path lock;     ///< held by the editor that has the document open (Autosaver)
  std::filesystem::path mesh_spare, pose_spare;  ///< the second slots of mesh and pose

  /// The mesh copy's or the pose's file in slot 0 or 1.
  [[nodiscard]] const std::filesystem::path& mesh_slot(int slot) const { return slot == 0 ? mesh : mesh_spare; }
  [[nodiscard]] const std::filesystem::path& pose_slot(int slot) const { return slot == 0 ? pose : pose_spare; }
  /// `path` is one of the mesh copy's slots (a restored session's mesh is the recovery copy).
  [[nodiscard]] bool is_mesh_copy(const std::filesystem::path& path) const;
};

/// The recovery files for a document identified by `document_key` (e.g. the absolute session
/// path) inside `directory`. `display_name` becomes part of the file name (sanitised).
RecoveryFiles recovery_files_for(const std::filesystem::path& directory,
                                 const std::string& document_key,
                                 const std::string& display_name);

/// A recovery file that should be offered: it exists and is newer than `document` (when the
/// document file exists). Returns its modification time as text for the prompt.
struct RecoveryCandidate {
  RecoveryFiles files;
  std::string modified_at;  ///< local time, "2026-12-14 01:35:41"
};
std::optional<RecoveryCandidate> find_recovery(const RecoveryFiles& files,
                                               const std::optional<std::filesystem::path>& document);

/// Removes the recovery files (session, both slots of mesh and pose); missing files are fine.
/// Never throws.
void remove_recovery(const RecoveryFiles& files) noexcept;

/// Decides when to autosave and writes the files.
class Autosaver {
 public:
  using Clock = std::chrono::steady_clock;
  /// Takes the document's recovery lock (an flock on a ".lock" file beside the recovery
  /// files, released when this object goes or the process dies): two editors on one document
  /// must not write, offer or delete each other's recovery files.
  Autosaver(RecoveryFiles files, std::chrono::milliseconds interval);
  ~Autosaver();
  Autosaver(const Autosaver&) = delete;
  Autosaver& operator=(const Autosaver&) = delete;

  /// Another running editor holds this document's recovery lock: this one neither writes nor
  /// removes the recovery files (due and pose_due are false, clear leaves the files), and its
  /// caller should not offer them for restoring.
  [[nodiscard]] bool locked_by_another_editor() const { return locked_elsewhere_; }

  /// True when `change_count` differs from the last saved one and the interval has passed
  /// since the last write (or since the first unsaved change).
  [[nodiscard]] bool due(std::uint64_t change_count, Clock::time_point now) const;
  /// True when the work is written already but `pose` — a snapshot of the pose on screen, a new
  /// object whenever the pose changed — is not the one written with it, and the interval has
  /// passed since: a write that came mid-solve is followed by one of the settled pose. Also when
  /// the same pose is now known to be converged (`pose_converged`) and was written without the
  /// claim (a pose put back, written before the worker confirmed it): a restore shows it as it is.
  [[nodiscard]] bool pose_due(const std::shared_ptr<const Eigen::MatrixX3d>& pose, Clock::time_point now,
                              bool pose_converged = false) const;
  /// Queues a write of the session (and, with `copy_mesh`, of the `rest` mesh once per mesh
  /// object, when it is not on disk: then the session's mesh path points at the copy), with
  /// `pose` beside it unless it is the rest pose (or null), which the session then names: a
  /// restore continues from
  /// the pose on screen rather than solving from rest. The files are written on a helper
  /// thread (a 2.7M-vertex pose is 66 MB, its mesh copy 261 MB: the frame does not wait for
  /// them); a newer write replaces one not started; the pose file is rewritten only for
  /// another snapshot object than the one it holds. Failures come back through take_error.
  /// Does nothing while another editor holds the lock (locked_by_another_editor).
  /// `pose_converged`: `pose` is the solve's converged answer to `session` (SessionPose::converged),
  /// with `pose_energy`.
  void write(const Session& session, const std::shared_ptr<const Mesh>& rest, bool copy_mesh,
             const std::shared_ptr<const Eigen::MatrixX3d>& pose, std::uint64_t change_count, Clock::time_point now,
             bool pose_converged = false, double pose_energy = std::numeric_limits<double>::quiet_NaN());
  /// Why the last write failed, once (the caller reports it and clears). Also brings failing()
  /// up to date with the newest finished write.
  [[nodiscard]] std::optional<std::string> take_error();
  /// Why the newest write taken by take_error failed, until one succeeds: the status bar must
  /// not say "autosaved" over a failing autosave (a state folder that is a file, a full disk).
  [[nodiscard]] const std::optional<std::string>& failing() const { return failing_; }
  /// A write that failed before it was queued (the caller's own step threw): failing() says so.
  void note_failure(std::string why) { failing_ = std::move(why); }
  /// Blocks until no write is queued or running (tests; clear and the destructor do it too).
  bool wait_written(std::chrono::milliseconds timeout);
  /// The document was saved or discarded: drops a queued write, waits for a running one, then
  /// deletes the files and forgets the change count.
  void clear(std::uint64_t change_count) noexcept;
  /// Treats `change_count` as saved without touching the files (a document was just opened).
  void forget(std::uint64_t change_count) noexcept;
  /// Records that `change_count` exists, to time the first write from the first change.
  void note_change(std::uint64_t change_count, Clock::time_point now);

  [[nodiscard]] const RecoveryFiles& files() const { return files_; }
  /// Writes queued so far (each change's, and the settled pose's), whatever became of them.
  [[nodiscard]] int queued_writes() const { return writes_; }
  /// Writes that reached the disk whole.
  [[nodiscard]] int completed_writes() const { return completed_writes_.load(std::memory_order_relaxed); }

 private:
  struct WriteJob {
    Session session;                               // mesh path set; pose named by the helper
    std::shared_ptr<const Mesh> rest;
    bool copy_mesh = false;                        // the rest mesh is not on disk
    std::shared_ptr<const Eigen::MatrixX3d> pose;  // null or the rest pose: no pose file
    bool pose_converged = false;
    double pose_energy = 0.0;
  };
  struct WriteOutcome {
    std::string error;  // empty: written
  };
  WriteOutcome run_write(WriteJob& job);  // on the helper

  RecoveryFiles files_;
  std::chrono::milliseconds interval_;
  std::uint64_t saved_count_ = 0;
  std::uint64_t seen_count_ = 0;
  Clock::time_point first_change_{};
  Clock::time_point last_write_{};
  std::shared_ptr<const Eigen::MatrixX3d> written_pose_;  // the snapshot the last write had
  bool written_converged_ = false;                        // and its claim
  int writes_ = 0;
  std::atomic<int> completed_writes_{0};  // counted on the helper
  std::optional<std::string> failing_;
  bool holds_work_ = false;  // the files hold this document's work (written, not cleared since)
  int lock_fd_ = -1;
  bool locked_elsewhere_ = false;
  // The helper's own state (touched only by run_write, or while the helper is idle): what each
  // slot's file holds and which slot the session on disk names (-1: none), so a write replaced
  // before it started is made up by the next and a new file never replaces a named one.
  void learn_named_slots();
  int write_mesh_slot(const std::shared_ptr<const Mesh>& rest);
  int write_pose_slot(const std::shared_ptr<const Eigen::MatrixX3d>& pose);
  void remove_stale_slots(int mesh_slot, int pose_slot);
  bool slots_known_ = false;
  int named_mesh_slot_ = -1, named_pose_slot_ = -1;
  std::weak_ptr<const Mesh> mesh_in_slot_[2];
  std::shared_ptr<const Eigen::MatrixX3d> pose_in_slot_[2];
  std::uint64_t pose_hash_in_slot_[2] = {0, 0};
  // Last: its destructor joins the helper before the state above goes.
  LatestWinsWorker<WriteJob, WriteOutcome> writer_;
};

}  // namespace arapedit::ui
